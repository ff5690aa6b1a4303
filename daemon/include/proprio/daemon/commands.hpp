// Commands from the control socket into the solver thread. Handlers run on the control
// server's thread, the solver on its own: a bounded lock-free queue each way (SPSC, fixed
// capacity, no allocation or locks on the solver side), drained once per solver tick.
// Handlers block for their reply with a deadline (CommandChannel::call: a futex on the reply
// doorbell, which the solver rings without ever blocking) or poll it (take).
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <set>

#include <boost/lockfree/spsc_queue.hpp>
#include <glm/vec3.hpp>

#include "proprio/daemon/device_state.hpp"
#include "proprio/daemon/doorbell.hpp"
#include "proprio/daemon/mailbox.hpp"
#include "proprio/daemon/recenter.hpp"
#include "proprio/daemon/recorder.hpp"
#include "proprio/ik/body_solver.hpp"

namespace proprio::daemon {

enum class CommandType : std::uint8_t { get_profile, set_profile, recenter, attach_recorder, detach_recorder };

struct Command {
  CommandType type = CommandType::get_profile;
  std::uint32_t id = 0;
  ik::BodyProfile profile{};     // set_profile
  Recorder* recorder = nullptr;  // attach_recorder (owned by the control side, kept alive until detached)
  // false: nobody waits for the outcome (the start-up profile), so the solver sends no reply
  // that would sit in the queue or the control side's map for ever.
  bool wants_reply = true;
};

struct CommandReply {
  std::uint32_t id = 0;
  CommandType type = CommandType::get_profile;
  bool ok = false;
  ik::BodyProfile profile{};  // after the command
  float height_m = 0.0f;      // the solver's body now
  float arm_span_m = 0.0f;
  float yaw_rad = 0.0f;       // recenter: the heading that became forward
  glm::vec3 origin_m{0.0f};   // recenter: the old floor point that became the origin
};

class CommandChannel {
 public:
  // Control side (one thread). nullopt when the queue is full.
  std::optional<std::uint32_t> submit(Command command) noexcept;
  // The reply to `id` if it has arrived (non-blocking).
  std::optional<CommandReply> take(std::uint32_t id);
  // Submits and blocks until the reply arrives or timeout_ms passes (no polling: the thread
  // sleeps on the reply doorbell). A reply that comes after the timeout is dropped on arrival.
  std::optional<CommandReply> call(const Command& command, int timeout_ms);
  // Replies that arrived and were not taken yet (a recording's attach/detach between its
  // polls). A reply nobody will take would stay here: tests check there is none.
  [[nodiscard]] std::size_t parked();

  // Solver side (one thread). Never blocks, never allocates: a full reply queue drops the
  // reply (its caller times out); the doorbell makes a system call only while a caller waits.
  bool pop(Command& command) noexcept { return in_.pop(command); }
  void reply(const CommandReply& reply) noexcept {
    out_.push(reply);
    replied_.ring();
  }

 private:
  void collect();  // moves arrived replies into arrived_, dropping those of abandoned calls

  boost::lockfree::spsc_queue<Command, boost::lockfree::capacity<16>> in_;
  boost::lockfree::spsc_queue<CommandReply, boost::lockfree::capacity<16>> out_;
  Doorbell replied_;  // rung after every reply
  std::uint32_t next_id_ = 1;
  std::map<std::uint32_t, CommandReply> arrived_;
  std::set<std::uint32_t> abandoned_;  // calls that timed out: their late replies are dropped
};

// Calibrations the solver made (T-pose or set profile), for `calibrate tpose` to wait on.
struct CalibrationNews {
  std::uint64_t count = 0;  // T-poses accepted so far
  float height_m = 0.0f;
  float wrist_span_m = 0.0f;  // measured
  float model_height_m = 0.0f;  // the body the solver now uses (manual values win)
  float model_arm_span_m = 0.0f;
};

// The solver thread's side of the commands: one object the runtime calls at fixed points of
// its tick. Everything here runs on the solver thread unless marked otherwise.
class SolverCommands {
 public:
  struct Options {
    bool keyed_by_clip = false;  // replay: record one row per clip frame (on_clip_frame)
    bool deterministic = false;  // the recorder never drops: the solver waits for space
    double frame_time_s = 0.002;  // time between recorded frames (clip or solver period)
  };
  SolverCommands() = default;
  explicit SolverCommands(const Options& options) : options_(options) {}
  // The runtime's say (before its loop starts): replay or not, deterministic, frame time.
  void configure(const Options& options) noexcept { options_ = options; }

  [[nodiscard]] CommandChannel& channel() noexcept { return channel_; }  // control side uses it

  // Start of a tick, after the newest device states were loaded: runs queued commands, then
  // applies the recenter transform to every state (raw poses in, recentered out).
  void before_solve(ik::BodySolver& solver, std::array<DeviceState, 3>& states,
                    const std::array<bool, 3>& have_state, std::int64_t t_ns) noexcept;
  // After BodySolver::Run: calibration news; real-time recording of every solved frame.
  void after_solve(const ik::BodySolver& solver, const ik::BodyOutput& body, std::int64_t t_ns) noexcept;
  // Replays: the frame solved exactly at clip frame `frame` (the row `bvh_eval.py score` keys).
  void on_clip_frame(std::int64_t frame, double time_s, const ik::BodyOutput& body,
                     const ik::BodyDiagnostics& diag) noexcept;
  // Deterministic replays without --record: run commands until a recorder attaches, `stop`
  // turns true or timeout_ns passes. True when a recorder is attached.
  bool wait_for_recorder(ik::BodySolver& solver, std::int64_t timeout_ns, const std::atomic<bool>& stop) noexcept;

  // Any thread.
  Mailbox<CalibrationNews> calibrations;
  [[nodiscard]] bool recorder_attached() const noexcept { return attached_.load(); }
  [[nodiscard]] const Options& options() const noexcept { return options_; }

 private:
  void drain(ik::BodySolver& solver, std::array<DeviceState, 3>* states, const std::array<bool, 3>* have_state,
             std::int64_t t_ns) noexcept;
  void push(std::int64_t key, double time_s, const ik::BodyOutput& body, const ik::BodyDiagnostics& diag) noexcept;

  Options options_;
  CommandChannel channel_;
  Recenter recenter_;
  Recorder* recorder_ = nullptr;
  bool begun_ = false;  // recorder_->begin() called (at the first recorded frame after attach)
  const ik::BodySolver* solver_ = nullptr;  // the runtime's, seen in after_solve
  std::atomic<bool> attached_{false};
  std::uint64_t tposes_ = 0;
  std::int64_t sequence_ = 0;
  std::int64_t first_t_ns_ = 0;
  RecordedFrame frame_{};  // scratch copy pushed to the recorder
};

}  // namespace proprio::daemon
