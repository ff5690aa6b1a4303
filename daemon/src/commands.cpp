#include "proprio/daemon/commands.hpp"

#include <chrono>
#include <thread>

#include "proprio/core/clock.hpp"
#include "proprio/daemon/frame_builder.hpp"
#include "proprio/ik/skeleton.hpp"

namespace proprio::daemon {

std::optional<std::uint32_t> CommandChannel::submit(Command command) noexcept {
  command.id = next_id_++;
  if (next_id_ == 0) next_id_ = 1;
  if (!in_.push(command)) return std::nullopt;
  return command.id;
}

void CommandChannel::collect() {
  CommandReply r;
  while (out_.pop(r)) {
    if (abandoned_.erase(r.id) != 0) continue;  // its caller gave up: nobody will take it
    arrived_[r.id] = r;
  }
}

std::optional<CommandReply> CommandChannel::take(std::uint32_t id) {
  collect();
  const auto it = arrived_.find(id);
  if (it == arrived_.end()) return std::nullopt;
  const CommandReply found = it->second;
  arrived_.erase(it);
  return found;
}

std::size_t CommandChannel::parked() {
  collect();
  return arrived_.size();
}

std::optional<CommandReply> CommandChannel::call(const Command& command, int timeout_ms) {
  const auto id = submit(command);
  if (!id) return std::nullopt;
  const std::int64_t deadline_ns = monotonic_now_ns() + static_cast<std::int64_t>(timeout_ms) * kNsPerMs;
  for (;;) {
    // The doorbell's count before looking: a reply pushed after the look changes it, so the
    // wait returns at once instead of missing it.
    const std::uint32_t seen = replied_.seq();
    if (auto r = take(*id)) return r;
    if (!replied_.wait(seen, deadline_ns)) break;  // the deadline, and no reply since the look
  }
  if (auto r = take(*id)) return r;
  abandoned_.insert(*id);
  return std::nullopt;
}

namespace {

void describe(const ik::BodySolver& solver, CommandReply& r) noexcept {
  r.profile = solver.profile();
  r.height_m = solver.dimensions().height_m;
  r.arm_span_m = ik::WristSpan(solver.dimensions());
}

std::array<glm::vec3, ik::kBoneCount> rest_positions(const ik::BodySolver& solver) noexcept {
  const auto rest = rest_pose_model(solver.dimensions());
  std::array<glm::vec3, ik::kBoneCount> out{};
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = rest[i].position_m;
  return out;
}

}  // namespace

void SolverCommands::drain(ik::BodySolver& solver, std::array<DeviceState, 3>* states,
                           const std::array<bool, 3>* have_state, std::int64_t t_ns) noexcept {
  Command c;
  while (channel_.pop(c)) {
    CommandReply r;
    r.id = c.id;
    r.type = c.type;
    r.ok = true;
    switch (c.type) {
      case CommandType::get_profile: break;
      case CommandType::set_profile: solver.SetProfile(c.profile, t_ns); break;
      case CommandType::recenter:
        if (states != nullptr && have_state != nullptr && (*have_state)[0]) {
          recenter_.set_from_head((*states)[0].T_world_device);  // raw pose: not yet recentered
          solver.Reset();  // heading, posture and feet restart in the new frame
          r.yaw_rad = recenter_.yaw_rad();
          r.origin_m = recenter_.origin_m();
        } else {
          r.ok = false;  // no headset pose yet
        }
        break;
      case CommandType::attach_recorder:
        recorder_ = c.recorder;  // begin() comes with the first frame, with the body as it is then
        begun_ = false;
        sequence_ = 0;
        first_t_ns_ = 0;
        attached_.store(recorder_ != nullptr);
        break;
      case CommandType::detach_recorder:
        recorder_ = nullptr;
        attached_.store(false);
        break;
    }
    if (!c.wants_reply) continue;
    describe(solver, r);
    channel_.reply(r);
  }
}

void SolverCommands::before_solve(ik::BodySolver& solver, std::array<DeviceState, 3>& states,
                                  const std::array<bool, 3>& have_state, std::int64_t t_ns) noexcept {
  drain(solver, &states, &have_state, t_ns);
  if (!recenter_.active()) return;
  for (std::size_t i = 0; i < states.size(); ++i) {
    if (have_state[i]) recenter_.apply(states[i]);
  }
}

void SolverCommands::after_solve(const ik::BodySolver& solver, const ik::BodyOutput& body, std::int64_t t_ns) noexcept {
  const ik::CalibrationEvent& ev = solver.diagnostics().calibration;
  if (ev.calibrated) {
    CalibrationNews news;
    news.count = ++tposes_;
    news.height_m = ev.height_m;
    news.wrist_span_m = ev.wrist_span_m;
    news.model_height_m = solver.dimensions().height_m;
    news.model_arm_span_m = ik::WristSpan(solver.dimensions());
    calibrations.store(news);
  }
  solver_ = &solver;
  if (recorder_ == nullptr || options_.keyed_by_clip) return;
  if (sequence_ == 0) first_t_ns_ = t_ns;
  push(sequence_, static_cast<double>(t_ns - first_t_ns_) * 1e-9, body, solver.diagnostics());
  ++sequence_;
}

void SolverCommands::on_clip_frame(std::int64_t frame, double time_s, const ik::BodyOutput& body,
                                   const ik::BodyDiagnostics& diag) noexcept {
  if (recorder_ != nullptr && solver_ != nullptr && options_.keyed_by_clip) push(frame, time_s, body, diag);
}

void SolverCommands::push(std::int64_t key, double time_s, const ik::BodyOutput& body,
                          const ik::BodyDiagnostics& diag) noexcept {
  if (!begun_) {
    // The BVH header takes the body of the first recorded frame (a replay calibrates on the
    // T-pose before the clip's first frame).
    recorder_->begin(rest_positions(*solver_), options_.frame_time_s, !options_.deterministic && !options_.keyed_by_clip);
    begun_ = true;
  }
  frame_.key = key;
  frame_.time_s = time_s;
  frame_.body = body;
  frame_.diag = diag;
  recorder_->push(frame_, options_.deterministic);
}

bool SolverCommands::wait_for_recorder(ik::BodySolver& solver, std::int64_t timeout_ns,
                                       const std::atomic<bool>& stop) noexcept {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::nanoseconds(timeout_ns);
  while (recorder_ == nullptr && !stop.load() && std::chrono::steady_clock::now() < deadline) {
    drain(solver, nullptr, nullptr, 0);
    if (recorder_ == nullptr) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return recorder_ != nullptr;
}

}  // namespace proprio::daemon
