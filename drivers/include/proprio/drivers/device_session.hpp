// One open device, transport-agnostic: start-up sequence -> read loop -> keep-alive ->
// disconnect. Everything a device needs beyond bytes (its protocol table, its parser) is
// looked up by parser name, or injected, so tests drive it through a fake transport.
//
// Threading: one thread owns a session (start/pump/stats). pump() does no allocation:
// the report buffer and the parsed-report scratch are members.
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
};

// What a session needs besides the transport; defaults are the real ones.
struct SessionDeps {
  using ParserMaker = std::function<std::unique_ptr<ImuParser>(std::string_view name, const ParserConfig&,
                                                               std::string& error)>;
  const DeviceProtocol* protocol = nullptr;       // nullptr: find_protocol(identity().name)
  ParserMaker make_parser;                        // empty: drivers::make_parser
  std::function<void(std::uint32_t ms)> sleep_ms;  // empty: nanosleep
  std::function<std::int64_t()> now_ns;            // empty: monotonic_now_ns (bounds reply waits)
};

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
  [[nodiscard]] const ParseStats* parser_stats() const noexcept;
  [[nodiscard]] const DeviceIdentity& identity() const noexcept { return transport_->identity(); }

 private:
  IoResult attempt(const ControlStep& step, std::vector<std::uint8_t>& reply);
  bool run_step(const ControlStep& step, std::size_t index, std::size_t count, std::string_view phase,
                ParserConfig* config);
  bool send_keepalive(std::int64_t now_ns) noexcept;
  void collect_replies(std::uint32_t ms, std::uint8_t reply_id, ParserConfig& config);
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
  int consecutive_io_errors_ = 0;
  std::array<std::uint8_t, kMaxReportBytes> buffer_{};
  ParsedReport parsed_{};
};

}  // namespace proprio::drivers
