// Turns add/remove events into running DeviceSessions. A device keeps its slot (and with
// it its role) across replugs: the slot is keyed by stable_key() (serial, else physical
// path), not by /dev/hidrawN. Failing starts are retried with exponential backoff; a
// device that keeps dropping off the bus (flapping) is held back before the next open.
//
// Single-threaded: the daemon calls handle()/tick()/pump() from one thread; the transport
// factory decides real (hidapi) or fake transports, so tests inject their own.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "proprio/drivers/device_session.hpp"
#include "proprio/drivers/enumerate.hpp"

namespace proprio::drivers {

struct HotplugOptions {
  std::int64_t backoff_initial_ns = 500'000'000;    // first retry after a failed start
  std::int64_t backoff_max_ns = 30'000'000'000;     // doubling stops here
  std::int64_t flap_window_ns = 10'000'000'000;     // removals counted over this window
  int flap_removals = 3;                            // this many in the window = flapping
  std::int64_t flap_hold_ns = 5'000'000'000;        // then wait this long after the re-add
};

enum class SlotState : std::uint8_t {
  absent,    // unplugged; the slot remembers identity and role for a replug
  waiting,   // plugged in, next open/start at next_attempt_ns (backoff or flap hold)
  running,   // session streaming
};

const char* to_string(SlotState state) noexcept;

struct DeviceSlot {
  int index = 0;               // stable slot number, as shown to users and in the frame
  std::string key;             // stable_key() of the device
  DeviceIdentity identity;     // last seen identity (path changes across replugs)
  DeviceRole role = DeviceRole::unknown;
  SlotState state = SlotState::absent;
  std::unique_ptr<DeviceSession> session;  // non-null only while running
  int failed_attempts = 0;     // consecutive failed starts (reset by a good start)
  std::int64_t next_attempt_ns = 0;
  std::string last_error;      // one line, why the last start/stream failed
  std::deque<std::int64_t> removals_ns;  // recent unplug times, for flap detection
  std::uint64_t connects = 0;  // successful starts over the slot's life
  int control_interface = -1;  // sibling interface that takes the requests (-1: none)
  HidrawInfo node;             // the data node as udev described it (to find the sibling)
  std::string control_path;    // the sibling's node while a session uses it
};

class HotplugManager {
 public:
  using TransportFactory =
      std::function<std::unique_ptr<HidTransport>(const DeviceIdentity& identity, std::string& error)>;
  using Log = std::function<void(std::string_view line)>;

  // `session_deps` is copied into every session (tests inject protocol/parser/sleep there);
  // without a log of their own the sessions log through `log`, on the thread that pumps them.
  HotplugManager(TransportFactory factory, SessionDeps session_deps = {}, HotplugOptions options = {},
                 SessionOptions session_options = {}, Log log = {});

  // Real hidraw nodes: classified against the device table; nodes proprio does not stream
  // from are only remembered (one may be another device's control interface).
  void handle(const HotplugEvent& event, std::int64_t now_ns);
  // Any device by identity (fake devices use this); `key` as stable_key() would give.
  void add(const DeviceIdentity& identity, const std::string& key, std::int64_t now_ns);
  void remove_path(const std::string& path, std::int64_t now_ns);

  // Opens/starts every waiting slot whose time has come.
  void tick(std::int64_t now_ns);
  // One read per running session (each waits at most timeout_ms; pass 0 to poll), then
  // handles sessions that failed or disconnected while reading.
  void pump(std::int64_t now_ns, int timeout_ms, SampleSink& sink);
  // For callers whose own threads pump the running sessions (propriod's reader per device):
  // handles a session of `slot_index` that failed or disconnected as pump() would. The
  // thread that read it must have let go of it first.
  void reap(int slot_index, std::int64_t now_ns);

  // User/config choice of role; survives replugs.
  bool assign_role(int slot_index, DeviceRole role) noexcept;

  [[nodiscard]] const std::vector<std::unique_ptr<DeviceSlot>>& slots() const noexcept { return slots_; }
  [[nodiscard]] const DeviceSlot* find_slot(std::string_view key) const noexcept;
  [[nodiscard]] std::size_t running_count() const noexcept;

 private:
  DeviceSlot& slot_for(const std::string& key, const DeviceIdentity& identity);
  void try_start(DeviceSlot& slot, std::int64_t now_ns);
  void schedule_retry(DeviceSlot& slot, std::int64_t now_ns, std::string why);
  void on_gone(DeviceSlot& slot, std::int64_t now_ns);
  void log(const std::string& line) const;
  void add_impl(const DeviceIdentity& identity, const std::string& key, std::int64_t now_ns,
                const HidrawInfo* node, int control_interface);
  std::unique_ptr<HidTransport> open_control(DeviceSlot& slot, std::int64_t now_ns);

  TransportFactory factory_;
  SessionDeps session_deps_;
  HotplugOptions options_;
  SessionOptions session_options_;
  Log log_;
  std::vector<std::unique_ptr<DeviceSlot>> slots_;
  std::vector<HidrawInfo> nodes_;  // every present hidraw node seen by handle(), any function
};

// The real transport factory: HidapiTransport::open on identity.path.
HotplugManager::TransportFactory hidapi_transport_factory();

// Feeds every hidraw node present now into the manager as add events (start-up, before
// the udev monitor takes over). False with a one-line reason when udev is unusable.
bool add_present_devices(HotplugManager& manager, std::int64_t now_ns, std::string& error);

}  // namespace proprio::drivers
