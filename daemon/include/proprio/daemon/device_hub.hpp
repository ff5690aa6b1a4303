// propriod's device layer, the same for real and fake devices: a hotplug thread owns the
// drivers::HotplugManager (enumeration, udev add/remove, start-up, backoff, flap hold) and
// decides which session runs; one reader thread per role (head, left, right) pumps that
// session (blocking reads with a timeout) into its DevicePipeline and Mailbox, and rings
// the solver's doorbell.
//
// Hand-off of a session between the two threads is lock-free: the hotplug thread publishes
// an offer (a generation number; the session pointer and pipeline settings written before
// it) and revokes it before the manager may destroy the session; the reader announces the
// offer it holds and re-checks it (Dekker-style, seq_cst), so a revocation waits at most one
// read timeout and a session is never used after it is freed. A reader whose session ended
// (unplug, error, stall) publishes "disconnected" at once and lets go; the hotplug thread
// then lets the manager schedule the retry (HotplugManager::reap).
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "proprio/daemon/config.hpp"
#include "proprio/daemon/device_pipeline.hpp"
#include "proprio/daemon/device_state.hpp"
#include "proprio/daemon/doorbell.hpp"
#include "proprio/daemon/mailbox.hpp"
#include "proprio/daemon/tracked_sample.hpp"
#include "proprio/drivers/hotplug.hpp"
#include "proprio/fusion/bias_store.hpp"

namespace proprio::daemon {

inline constexpr std::size_t kRoleCount = 3;  // head, left hand, right hand = shm device slots

// One line per device slot for `proprio devices` (thread-safe snapshot).
struct DeviceInfo {
  int slot = 0;                 // the hotplug manager's stable slot number
  std::string name;             // parser name, e.g. "index-hmd"
  std::string product;
  std::string serial;
  std::string path;             // /dev/hidrawN or fake:<role>
  std::string role;             // "head", "left hand", "right hand" or "none"
  std::string state;            // absent, waiting, running
  std::uint64_t reports = 0;    // input reports read by the current session
  std::uint64_t rejected = 0;   // reports its parser rejected
  double rate_hz = 0.0;         // reports per second over the last second
  std::uint64_t connects = 0;   // successful starts so far
  std::string last_error;       // why the last start or stream failed (empty: none)
};

struct DeviceHubOptions {
  drivers::HotplugManager::TransportFactory factory;  // hidapi, or the fake devices
  bool real_devices = true;   // enumerate hidraw and follow the udev monitor
  DeviceFilter filter;        // [devices] use/ignore, applied to every device added
  bool fake = false;          // pipelines flag their devices PROPRIO_SHM_DEV_FAKE
  int read_timeout_ms = 10;   // a reader's blocking read; bounds a revocation
  drivers::HotplugOptions hotplug{};
  // Pipeline settings for a device (IMU mounting, magnetometer use); empty: from the table.
  std::function<DevicePipelineConfig(const drivers::DeviceIdentity&)> pipeline_config;
  const fusion::BiasStore* biases = nullptr;  // restored per serial when a device appears
  std::function<void(std::string_view)> log;  // one line per event (stderr in propriod)
  bool realtime = false;      // SCHED_FIFO on the reader threads (when permitted)
  int realtime_priority = 10;
};

class DeviceHub {
 public:
  DeviceHub(DeviceHubOptions options, Doorbell& doorbell);
  ~DeviceHub();
  DeviceHub(const DeviceHub&) = delete;
  DeviceHub& operator=(const DeviceHub&) = delete;

  // Real devices: opens the udev monitor, enumerates what is present and starts it (on the
  // calling thread, so READY can follow). Then starts the reader and hotplug threads.
  // `warning` gets one line when udev is unusable (propriod keeps running without hotplug).
  void start(std::string& warning);
  void stop();  // joins every thread; idempotent

  // Any thread: an add/remove for the hotplug thread (fake devices; tests).
  void post_add(const drivers::DeviceIdentity& identity, std::string key);
  void post_remove(std::string path);
  // Any thread (SIGHUP): a new [devices] filter. Devices it now excludes are closed (their
  // roles degrade like an unplug); devices it now accepts are enumerated again and opened.
  void set_filter(DeviceFilter filter);

  // Solver side, lock-free.
  [[nodiscard]] const Mailbox<DeviceState>& state(std::size_t role) const noexcept;
  [[nodiscard]] Mailbox<TrackedSample>& tracking(std::size_t role) noexcept;
  // Bumped whenever a role gets another device (the ring's topology names them).
  [[nodiscard]] std::uint64_t topology_version() const noexcept { return topology_version_.load(); }
  // The device in each role (empty name: none yet). Takes a mutex: not for every tick.
  [[nodiscard]] std::array<drivers::DeviceIdentity, kRoleCount> identities() const;

  [[nodiscard]] std::vector<DeviceInfo> devices() const;
  [[nodiscard]] std::size_t running() const noexcept { return running_.load(); }
  [[nodiscard]] std::size_t biases_restored() const noexcept { return biases_restored_.load(); }
  // After stop(): the gyro bias each device's filter learned, by serial.
  void collect_biases(fusion::BiasStore& store) const;

 private:
  struct Reader;
  struct Posted {
    bool add = true;
    drivers::DeviceIdentity identity;
    std::string key;  // add only
  };

  void reader_loop(Reader& r);
  void hotplug_loop();
  void apply_posted(std::int64_t now_ns);
  void handle_udev(const drivers::HotplugEvent& event, std::int64_t now_ns);
  void revoke(Reader& r);
  void revoke_slots(const std::function<bool(const drivers::DeviceSlot&)>& affected);
  void sync(std::int64_t now_ns);
  void apply_filter(DeviceFilter filter, std::int64_t now_ns);
  int assign_role(const drivers::DeviceSlot& slot);
  bool filtered(const drivers::DeviceIdentity& identity, const std::string& key);
  void update_snapshot(std::int64_t now_ns);
  void wake() noexcept;
  void log(const std::string& line) const;

  DeviceHubOptions options_;
  Doorbell& doorbell_;
  std::unique_ptr<drivers::HotplugManager> manager_;  // hotplug thread only (after start)
  struct Monitor;
  std::unique_ptr<Monitor> monitor_;
  std::array<std::unique_ptr<Reader>, kRoleCount> readers_;
  std::vector<int> role_of_slot_;          // manager slot index -> role (-1: none)
  std::vector<std::string> ignored_keys_;  // filtered devices, said once each
  std::uint64_t next_offer_ = 0;
  int wake_fd_ = -1;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> topology_version_{0};
  std::atomic<std::size_t> running_{0};
  std::atomic<std::size_t> biases_restored_{0};
  mutable std::mutex mutex_;  // guards posted_, snapshot_, identities_ (never on the hot path)
  std::vector<Posted> posted_;
  std::optional<DeviceFilter> new_filter_;
  std::vector<Posted> filtered_posts_;  // adds the filter refused (fake devices), for a new filter
  std::vector<DeviceInfo> snapshot_;
  std::vector<int> snapshot_reader_;  // reader of each snapshot row (-1: none)
  std::array<drivers::DeviceIdentity, kRoleCount> identities_{};
  std::thread hotplug_thread_;
  bool started_ = false;
  std::int64_t last_rate_ns_ = 0;
  std::array<std::uint64_t, kRoleCount> last_reports_{};
  std::array<double, kRoleCount> rates_{};
};

}  // namespace proprio::daemon
