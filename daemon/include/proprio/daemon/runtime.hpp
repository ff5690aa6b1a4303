// The daemon's pipeline: device reader threads (transport -> DevicePipeline -> mailbox),
// a tracking feed, and the solver loop (mailboxes -> BodySolver -> shm frame) at a fixed
// rate. Real-time mode runs the threads; deterministic mode steps the same objects in
// motion time on one thread, as fast as possible, for replays that must be reproducible.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "proprio/daemon/shm_writer.hpp"
#include "proprio/ik/body_io.hpp"

namespace proprio::daemon {

struct RuntimeOptions {
  // Fake devices (the only source this build can drive without hardware).
  std::string scenario = "demo";  // built-in scenario, when replay_path is empty
  std::string replay_path;        // BVH clip to replay (2 s T-pose prepended)
  std::uint64_t seed = 1;
  bool deterministic = false;     // motion-time stepping, as fast as possible, then exit
  double speed = 1.0;             // real-time factor of the fake motion
  bool left_psmove = true;        // left hand as PS Move ZCM1 (else a second Index controller)
  float user_height_m = 1.75f;

  double rate_hz = 500.0;         // solver/publish rate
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
struct RuntimeHooks {
  std::function<void()> on_ready;                       // ring live, devices open
  std::function<void()> on_tick;                        // ~10 Hz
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
  };
  [[nodiscard]] Status status() const noexcept;

 private:
  Runtime() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace proprio::daemon
