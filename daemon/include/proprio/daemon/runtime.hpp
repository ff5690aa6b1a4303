// The daemon's pipeline: the device layer (DeviceHub: hotplug thread + one reader thread
// per role, transport -> DevicePipeline -> mailbox -> doorbell), a tracking feed (fake
// devices), and the solver loop (mailboxes -> neck/arm models -> BodySolver -> shm frame),
// woken by the doorbell but publishing once per period of a fixed grid. Real devices and
// fake ones take the same path through the hotplug manager; deterministic mode steps fake
// sessions in motion time on one thread, as fast as possible, for reproducible replays.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "proprio/daemon/config.hpp"
#include "proprio/daemon/device_hub.hpp"
#include "proprio/daemon/shm_writer.hpp"
#include "proprio/drivers/fake/button_script.hpp"
#include "proprio/ik/body_io.hpp"

namespace proprio::daemon {

struct RuntimeOptions {
  // false: real devices (hidraw via the udev enumeration and monitor, filtered by `devices`).
  bool fake = true;
  DeviceFilter devices;
  bool realtime = false;          // SCHED_FIFO for the solver and reader threads, when permitted
  int realtime_priority = 10;

  // Fake devices (also what tests and the benchmark drive).
  std::string scenario = "demo";  // built-in scenario, when replay_path is empty
  std::string replay_path;        // BVH clip to replay (2 s T-pose prepended)
  std::uint64_t seed = 1;
  bool deterministic = false;     // motion-time stepping, as fast as possible, then exit
  double speed = 1.0;             // real-time factor of the fake motion
  bool left_psmove = true;        // left hand as PS Move ZCM1 (else a second Index controller)
  bool fake_spare_left = false;   // plus an unplugged left controller of the other model ("spare")
  float user_height_m = 1.75f;     // also sizes the neck/arm models of untracked devices
  double fake_controller_rate_hz = 0.0;  // Index controllers' IMU rate (0: captured ~249 Hz)
  bool fake_controller_batched = false;  // a report every 2-3 samples, as the 1 kHz HMD (else 1 per sample)
  // Buttons the fake head, left and right devices press, in motion time and each device's
  // own bit layout (tests: a PS Move's Move button to teleport).
  std::array<drivers::fake::ButtonScript, 3> fake_buttons{};

  double rate_hz = 500.0;         // solver/publish rate
  // Fraction of each period, before its due time, in which fresh device data publishes at
  // once (0: strictly periodic; 1: any time after the previous due time). 1 by measurement
  // (proprio_bench_daemon, docs/performance.md): lower latency and CPU than 0.5, and with
  // devices that report every 2-3 ms a half-period window is often empty (p99 ~2 ms).
  double solver_window = 1.0;
  double run_seconds = 0.0;       // stop after this long (0: until stopped)
  ShmWriterOptions shm{};

  // Gyro biases per device serial are restored from and saved to <state_dir>/gyro-bias.txt
  // (empty: not kept).
  std::string state_dir;

  // Every solved frame, written in-process (nothing can be lost): "joints-csv" is the
  // format of bvh_eval.py score.
  std::string record_path;
  std::string record_format = "joints-csv";
};

// Periodic callbacks from the solver loop (watchdog pings, status lines).
class SolverCommands;

struct RuntimeHooks {
  std::function<void()> on_ready;                       // ring live, devices open
  std::function<void()> on_tick;                        // ~10 Hz
  // Control commands and `proprio record`, run on the solver thread each tick (commands.hpp).
  SolverCommands* commands = nullptr;
  // Deterministic replay without record_path: wait this long for `proprio record` to attach
  // before the clip starts (0: start at once).
  double wait_for_recorder_s = 0.0;
};

class Runtime {
 public:
  static std::unique_ptr<Runtime> create(const RuntimeOptions& options, std::string& error);
  ~Runtime();

  // Runs until `stop` becomes true, run_seconds elapse, or (deterministic) the motion ends.
  // Device failures do not end it (they show as flags in the ring); returns 0.
  int run(const std::atomic<bool>& stop, const RuntimeHooks& hooks);

  [[nodiscard]] std::uint64_t frames_published() const noexcept;
  // Devices whose gyro bias was restored from the state directory at start.
  [[nodiscard]] std::size_t biases_restored() const noexcept;

  // A snapshot for the control socket, safe to take from any thread.
  struct Status {
    std::uint64_t frames = 0;
    std::uint64_t generation = 0;
    float height_m = 0.0f;
    float arm_span_m = 0.0f;
    std::uint32_t posture = 0;
    std::array<std::uint32_t, 3> device_status{};  // PROPRIO_SHM_DEV_* of head, left, right
    std::array<std::array<float, 3>, 3> gyro_bias_radps{};  // each device's current estimate
    std::uint32_t frame_flags = 0;                 // PROPRIO_SHM_FRAME_* of the last frame
    // Report read -> frame visible in the ring, over every frame published so far.
    std::int64_t latency_p50_ns = 0;
    std::int64_t latency_p99_ns = 0;
    std::uint64_t latency_frames = 0;
    std::size_t devices_running = 0;
    std::uint64_t frames_on_doorbell = 0;  // published as soon as fresh data arrived
    std::uint64_t frames_on_due = 0;       // published at the due time, nothing new in the window
    double rate_hz = 0.0;                  // the solver's rate now (SIGHUP may change it)
  };
  [[nodiscard]] Status status() const noexcept;

  // Every device slot (name, serial, path, role, state, reports, rate, last error); safe
  // from any thread. Deterministic runs list the three fake devices.
  [[nodiscard]] std::vector<DeviceInfo> devices() const;

  // SIGHUP: a new solver rate (<= 0: keep) and device filter, applied while running; the
  // ring stays. No-op in deterministic runs.
  void reconfigure(double rate_hz, const DeviceFilter& devices);

  // Fake mode only: pull out or plug back "head", "left", "right" (or "spare", with
  // fake_spare_left) like a cable.
  bool set_fake_plugged(std::string_view device, bool plugged, std::string& error);

 private:
  Runtime() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace proprio::daemon
