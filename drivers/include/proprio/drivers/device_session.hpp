// One open device, transport-agnostic: start-up sequence -> read loop -> keep-alive ->
// disconnect. Everything a device needs beyond bytes (its protocol table, its parser) is
// looked up by parser name, or injected, so tests drive it through a fake transport.
//
// Background steps (ControlStep::background): start() skips them and reaches running without
// them; pump() then plays them, at most one request per call and before its read, so reports
// keep flowing while a slow device answers. A request that fails (a stall) is tried again
// after a pause that doubles from background_retry_initial_ms up to background_retry_max_ms;
// the whole fetch ends after background_budget_ms. When every background step has answered,
// the replies (with the start-up ones) go to ImuParser::reconfigure. Running out of time, or a
// config the parser refuses, is one line through SessionDeps::log; the stream goes on with
// the parser's start-up configuration either way.
//
// Threading: one thread owns a session (start/pump/stats). pump() does no allocation once
// any background fetch has ended: the report buffer and the parsed-report scratch are members.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "proprio/drivers/parser_factory.hpp"
#include "proprio/drivers/protocol.hpp"
#include "proprio/drivers/transport.hpp"

namespace proprio::drivers {

enum class SessionState : std::uint8_t {
  idle,          // constructed, start() not called yet
  running,       // started; pump() reads reports
  failed,        // start-up or the stream failed; reason() says why; start() may be retried
  disconnected,  // the transport reported the device gone; wait for hotplug
};

const char* to_string(SessionState state) noexcept;

struct SessionOptions {
  int step_attempts = 3;            // tries per start-up step: devices stall feature reports
                                    // while busy (the Index capture stalls 0x10 once; the
                                    // kernel retries the DS4 0x02 read for the same reason)
  std::uint32_t retry_wait_ms = 20; // pause between tries of one step
  std::int64_t stall_timeout_ns = 2'000'000'000;  // running but no report this long -> failed
  int max_consecutive_io_errors = 10;             // then -> failed (the manager restarts it)
  // Background steps. libsurvive re-asks a stalled feature read every 1 ms, up to 50 times
  // (cntools/libsurvive src/driver_vive.c, hid_get_feature_report_timeout); at that pace the
  // Watchman captures stalled ~8 times per config chunk and 8 to 264 times per step, well
  // under a second in all. Pausing 1, 2, 4, 8, 8 ... ms keeps a chunk within ~2x of that
  // pace while a receiver that never answers costs one request per 8 ms; 10 s is the bound.
  std::uint32_t background_retry_initial_ms = 1;  // pause after the first stall of a request
  std::uint32_t background_retry_max_ms = 8;      // the doubling stops here
  std::uint32_t background_budget_ms = 10'000;    // from start(); then the fetch is given up
};

// What a session needs besides the transport; defaults are the real ones.
struct SessionDeps {
  using ParserMaker = std::function<std::unique_ptr<ImuParser>(std::string_view name, const ParserConfig&,
                                                               std::string& error)>;
  const DeviceProtocol* protocol = nullptr;       // nullptr: find_protocol(identity().name)
  ParserMaker make_parser;                        // empty: drivers::make_parser
  std::function<void(std::uint32_t ms)> sleep_ms;  // empty: nanosleep
  std::function<std::int64_t()> now_ns;            // empty: monotonic_now_ns (bounds reply waits)
  // One line per event a caller should see but that does not stop the session (a background
  // fetch that gave up or was refused), called on the thread that pumps. Empty: not logged.
  std::function<void(std::string_view line)> log;
};

// Where a session's background steps are.
enum class BackgroundState : std::uint8_t {
  none,      // the protocol has none
  running,   // some are still to be answered
  applied,   // every one answered; the parser took the replies (logged)
  refused,   // every one answered; the parser refused the replies (logged)
  gave_up,   // out of time, or a repeated read that never ended (logged)
};

const char* to_string(BackgroundState state) noexcept;

struct SessionStats {
  std::uint64_t starts = 0;             // successful start-ups
  std::uint64_t start_failures = 0;
  std::uint64_t step_retries = 0;       // start-up steps that needed more than one try
  std::uint64_t reports = 0;            // input reports read
  std::uint64_t rejected = 0;           // input reports the parser rejected
  std::uint64_t samples = 0;            // IMU samples delivered
  std::uint64_t timeouts = 0;           // reads that returned nothing
  std::uint64_t io_errors = 0;
  std::uint64_t keepalives = 0;         // keep-alive sequences sent
  std::uint64_t keepalive_failures = 0;
  std::uint64_t background_requests = 0;  // background requests sent, stalled ones included
  std::uint64_t background_stalls = 0;    // of those, the ones the device did not answer
  std::int64_t last_report_ns = 0;      // host time of the last report (0: none yet)
};

// Receives what a session decodes, on the thread that calls pump(). Must not block.
class SampleSink {
 public:
  virtual ~SampleSink() = default;
  virtual void on_report(const DeviceIdentity& device, const ParsedReport& report,
                         std::int64_t host_time_ns) noexcept = 0;
};

class DeviceSession {
 public:
  static constexpr std::size_t kMaxReportBytes = 4096;  // hidraw's HID_MAX_BUFFER_SIZE

  explicit DeviceSession(std::unique_ptr<HidTransport> transport, SessionDeps deps = {},
                         SessionOptions options = {});
  // `control` (may be null) receives the start-up and keep-alive requests when the device
  // takes them on another interface (PS VR control, Hydra commands); reports are read
  // from `transport`.
  DeviceSession(std::unique_ptr<HidTransport> transport, std::unique_ptr<HidTransport> control, SessionDeps deps,
                SessionOptions options);

  // Plays the start-up sequence, collects the feature reports it reads into the parser
  // config, builds the parser. False (state failed, reason() says why in one line) on
  // any failure; true and state running otherwise. May be called again after a failure.
  bool start(std::int64_t now_ns);

  // Waits up to timeout_ms for one report, parses it, hands samples to `sink`, and sends
  // the keep-alive when due. Returns the state afterwards.
  SessionState pump(std::int64_t now_ns, int timeout_ms, SampleSink& sink) noexcept;

  [[nodiscard]] SessionState state() const noexcept { return state_; }
  [[nodiscard]] const std::string& reason() const noexcept { return reason_; }
  [[nodiscard]] const SessionStats& stats() const noexcept { return stats_; }
  [[nodiscard]] BackgroundState background() const noexcept { return background_.state; }
  [[nodiscard]] const ParseStats* parser_stats() const noexcept;
  [[nodiscard]] const DeviceIdentity& identity() const noexcept { return transport_->identity(); }

 private:
  IoResult attempt(const ControlStep& step, std::vector<std::uint8_t>& reply);
  bool run_step(const ControlStep& step, std::size_t index, std::size_t count, std::string_view phase,
                ParserConfig* config);
  bool send_keepalive(std::int64_t now_ns) noexcept;
  void collect_replies(std::uint32_t ms, std::uint8_t reply_id, ParserConfig& config);
  IoResult request_once(const ControlStep& step, std::vector<std::uint8_t>& reply);
  bool background_step(std::int64_t now_ns);
  void next_background_step(std::int64_t now_ns, std::size_t from);
  void give_up_background(std::int64_t now_ns, const std::string& why);
  std::string step_name(std::size_t index) const;
  void log(const std::string& line) const noexcept;
  void fail(SessionState state, std::string reason) noexcept;
  void sleep(std::uint32_t ms);

  HidTransport& requests() noexcept { return control_ ? *control_ : *transport_; }

  std::unique_ptr<HidTransport> transport_;
  std::unique_ptr<HidTransport> control_;
  SessionDeps deps_;
  SessionOptions options_;
  const DeviceProtocol* protocol_ = nullptr;
  std::unique_ptr<ImuParser> parser_;
  SessionState state_ = SessionState::idle;
  std::string reason_;
  SessionStats stats_;
  std::int64_t next_keepalive_ns_ = 0;
  // The start-up replies, then the background ones, for the parser's late reconfigure().
  ParserConfig config_;
  struct Background {
    BackgroundState state = BackgroundState::none;
    std::size_t step = 0;          // index in protocol_->startup of the step being played
    std::size_t replies = 0;       // replies of that step so far (repeated reads)
    std::size_t kept_reports = 0;  // config_.feature_reports before that step
    std::uint32_t pause_ms = 0;    // wait after the next stall
    std::int64_t next_ns = 0;      // next request due
    std::int64_t started_ns = 0;
    std::int64_t deadline_ns = 0;
    std::size_t startup_reports = 0;  // config_.feature_reports read by start()
    std::uint64_t stalls = 0;  // stalls of the step being played
    std::vector<std::uint8_t> reply;
  } background_;
  int consecutive_io_errors_ = 0;
  std::array<std::uint8_t, kMaxReportBytes> buffer_{};
  ParsedReport parsed_{};
};

}  // namespace proprio::drivers
