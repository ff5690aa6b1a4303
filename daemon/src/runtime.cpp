#include "proprio/daemon/runtime.hpp"

#include <pthread.h>
#include <sys/stat.h>
#include <unistd.h>
#include <time.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <thread>

#include "proprio/core/clock.hpp"
#include "proprio/daemon/device_pipeline.hpp"
#include "proprio/daemon/frame_builder.hpp"
#include "proprio/daemon/mailbox.hpp"
#include "proprio/drivers/device_session.hpp"
#include "proprio/drivers/fake/bvh_motion.hpp"
#include "proprio/drivers/fake/fake_rig.hpp"
#include "proprio/drivers/fake/scenarios.hpp"
#include "proprio/fusion/bias_store.hpp"
#include "proprio/ik/body_solver.hpp"
#include "proprio/ik/io/sparse_csv.hpp"

namespace proprio::daemon {

namespace {

using drivers::DeviceRole;
namespace fake = drivers::fake;

constexpr std::array<DeviceRole, 3> kRoles{DeviceRole::head, DeviceRole::left_hand, DeviceRole::right_hand};
constexpr std::size_t kPendingSamples = 64;

struct TrackedSample {
  Pose T_world_device{};
  std::int64_t t_ns = 0;
  std::int64_t source_frame = -1;
};

// Receives what a session decodes. Samples newer than the horizon wait in a small ring so
// a deterministic replay never lets the solver see the future.
class PipelineSink final : public drivers::SampleSink {
 public:
  PipelineSink(DevicePipeline& pipeline, const fake::FakeHidTransport* fake, bool motion_clock)
      : pipeline_(pipeline), fake_(fake), motion_clock_(motion_clock) {}

  void on_report(const drivers::DeviceIdentity&, const drivers::ParsedReport& report,
                 std::int64_t host_time_ns) noexcept override {
    // In a deterministic replay the report's arrival is its motion time, not the wall clock.
    const std::int64_t arrival = motion_clock_ && fake_ ? fake_->last_report().t_ns : host_time_ns;
    if (report.input.valid) pipeline_.set_input(report.input);
    for (std::size_t i = 0; i < report.count; ++i) {
      const drivers::ImuSample& s = report.samples[i];
      const std::int64_t host = pipeline_.host_time(s, arrival);
      if (host <= horizon_ns_ && count_ == 0) {
        pipeline_.push_sample(s, host);
      } else if (count_ < kPendingSamples) {
        pending_[(head_ + count_++) % kPendingSamples] = {s, host};
      }
    }
  }

  void advance(std::int64_t horizon_ns) noexcept {
    horizon_ns_ = horizon_ns;
    while (count_ > 0 && pending_[head_].host_ns <= horizon_ns) {
      pipeline_.push_sample(pending_[head_].sample, pending_[head_].host_ns);
      head_ = (head_ + 1) % kPendingSamples;
      --count_;
    }
  }

 private:
  struct Pending {
    drivers::ImuSample sample;
    std::int64_t host_ns;
  };
  DevicePipeline& pipeline_;
  const fake::FakeHidTransport* fake_;
  bool motion_clock_;
  std::int64_t horizon_ns_ = INT64_MAX;
  std::array<Pending, kPendingSamples> pending_{};
  std::size_t head_ = 0;
  std::size_t count_ = 0;
};

struct DeviceSlot {
  drivers::DeviceIdentity identity;
  fake::FakeHidTransport* fake = nullptr;  // owned by the session
  std::unique_ptr<drivers::DeviceSession> session;
  std::unique_ptr<DevicePipeline> pipeline;
  std::unique_ptr<PipelineSink> sink;
  Mailbox<DeviceState> state;
  Mailbox<TrackedSample> tracking;
  std::thread thread;
};

void sleep_until_ns(std::int64_t t_ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t_ns / kNsPerSecond);
  ts.tv_nsec = static_cast<long>(t_ns % kNsPerSecond);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

ik::TrackedPose tracked(const DeviceState* s) {
  ik::TrackedPose t;
  if (!s) return t;
  t.pose = s->T_world_device;
  t.valid = (s->status & PROPRIO_SHM_DEV_CONNECTED) && (s->samples > 0 || (s->status & PROPRIO_SHM_DEV_POSITION_TRACKED));
  t.position_inferred = (s->status & PROPRIO_SHM_DEV_POSITION_TRACKED) == 0;
  return t;
}

ik::ControllerInput controller_input(const DeviceState* s) {
  ik::ControllerInput c;
  if (!s || !s->input.valid) return c;
  c.thumbstick = {s->input.axes[0], s->input.axes[1]};
  c.trigger = s->input.axes[2];
  return c;
}

}  // namespace

struct Runtime::Impl {
  RuntimeOptions options;
  std::unique_ptr<fake::FakeRig> rig;
  const fake::BvhMotionSource* clip = nullptr;  // when replaying
  std::int64_t clip_start_ns = 0;               // motion time of clip frame 0
  std::array<DeviceSlot, 3> devices;
  std::unique_ptr<ShmWriter> writer;
  ik::BodySolver solver;
  ik::BodyOutput body{};
  std::array<DeviceState, 3> states{};
  std::array<bool, 3> have_state{};
  std::uint32_t last_calibration_generation = UINT32_MAX;
  proprio_shm_topology topology{};
  proprio_shm_frame frame{};
  std::FILE* record = nullptr;
  std::int64_t last_recorded_frame = -1;
  std::atomic<bool> threads_stop{false};
  fusion::BiasStore biases;
  std::string bias_path;
  std::size_t biases_restored = 0;
  Mailbox<Runtime::Status> status;
  std::thread tracking_thread;

  explicit Impl(const ik::BodySolverConfig& cfg) : solver(cfg) {}

  void publish_topology() {
    TopologyInput in;
    in.body = &solver.dimensions();
    in.calibration = body.calibration;
    for (std::size_t i = 0; i < devices.size(); ++i) in.devices[i] = &devices[i].identity;
    in.fake = true;
    build_topology(in, topology);
    writer->set_topology(topology);
  }

  // One solver tick at host time t_ns: newest device states -> body -> shm (+ recording).
  void solve_and_publish(std::int64_t t_ns, std::int64_t publish_ns) {
    ik::BodyInput in;
    std::int64_t newest = 0;
    std::int64_t source_frame = -1;
    for (std::size_t i = 0; i < devices.size(); ++i) {
      if (devices[i].state.load(states[i])) have_state[i] = true;
      if (have_state[i]) {
        newest = std::max(newest, states[i].sample_time_ns);
        source_frame = std::max(source_frame, states[i].source_frame);
      }
    }
    const auto state = [&](std::size_t i) { return have_state[i] ? &states[i] : nullptr; };
    in.t_ns = t_ns;
    in.head = tracked(state(0));
    in.left_hand = tracked(state(1));
    in.right_hand = tracked(state(2));
    in.left_input = controller_input(state(1));
    in.right_input = controller_input(state(2));
    if (!solver.Validate(in)) {
      writer->heartbeat(publish_ns);  // alive, but nothing to publish until the head appears
      return;
    }
    solver.Run(in, body);
    if (solver.profile().generation != last_calibration_generation) {
      last_calibration_generation = solver.profile().generation;
      publish_topology();
      if (body.calibration.calibrated_at_ns != 0) {
        std::fprintf(stderr, "propriod: body calibrated: height %.2f m, arm span %.2f m\n",
                     static_cast<double>(body.calibration.height_m),
                     static_cast<double>(body.calibration.arm_span_m));
      }
    }
    FrameInput fi;
    fi.body = &body;
    for (std::size_t i = 0; i < devices.size(); ++i) fi.devices[i] = state(i);
    fi.sample_time_ns = newest;
    fi.publish_time_ns = publish_ns;
    fi.frame_flags = PROPRIO_SHM_FRAME_FAKE_DEVICES;
    if (!in.left_hand.valid || in.left_hand.position_inferred) fi.frame_flags |= PROPRIO_SHM_FRAME_LEFT_DEGRADED;
    if (!in.right_hand.valid || in.right_hand.position_inferred) fi.frame_flags |= PROPRIO_SHM_FRAME_RIGHT_DEGRADED;
    fi.source_frame = source_frame;
    build_frame(fi, frame);
    writer->publish(frame);
    writer->heartbeat(publish_ns);
    Runtime::Status st;
    st.frames = writer->frames_published();
    st.generation = writer->generation();
    st.height_m = body.calibration.height_m;
    st.arm_span_m = body.calibration.arm_span_m;
    st.posture = static_cast<std::uint32_t>(body.posture);
    for (std::size_t i = 0; i < st.device_status.size(); ++i) st.device_status[i] = frame.devices[i].status;
    status.store(st);
  }

  void record_row(std::int64_t clip_frame, double time_s) {
    if (!record || clip_frame <= last_recorded_frame) return;
    ik::io::WriteJointRow(record, static_cast<int>(clip_frame), time_s, body, solver.diagnostics());
    last_recorded_frame = clip_frame;
  }

  void device_loop(DeviceSlot& d) {
    std::uint64_t seen_tracking = 0;
    while (!threads_stop.load(std::memory_order_relaxed)) {
      if (d.tracking.version() != seen_tracking) {
        TrackedSample t;
        if (d.tracking.load(t)) d.pipeline->feed_tracking(t.T_world_device, t.t_ns, t.source_frame);
        seen_tracking = d.tracking.version();
      }
      const drivers::SessionState st = d.session->pump(monotonic_now_ns(), 20, *d.sink);
      if (st == drivers::SessionState::running) {
        d.state.store(d.pipeline->state());
        continue;
      }
      // Unplugged or failed: say so in the ring at once, then retry the start-up.
      d.pipeline->set_connected(false);
      d.state.store(d.pipeline->state());
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      if (!d.fake || d.fake->plugged()) {
        if (d.session->start(monotonic_now_ns())) d.pipeline->set_connected(true);
      }
    }
  }

  void tracking_loop(std::int64_t start_ns) {
    const double speed = options.speed > 0 ? options.speed : 1.0;
    std::array<fake::TrackedPose, 3> poses{};
    for (std::uint64_t n = 0; !threads_stop.load(std::memory_order_relaxed); ++n) {
      const std::int64_t motion_ns = static_cast<std::int64_t>(n) * fake::kTrackingPeriodNs;
      const std::int64_t host_ns = start_ns + static_cast<std::int64_t>(static_cast<double>(motion_ns) / speed);
      sleep_until_ns(host_ns);
      if (!rig->tracking(n, poses)) break;
      fake::BodyTruth truth;
      const std::int64_t source_frame = rig->motion().sample(motion_ns, truth) ? truth.source_frame : -1;
      for (std::size_t i = 0; i < devices.size(); ++i) {
        if (poses[i].valid) devices[i].tracking.store({poses[i].T_world_device, host_ns, source_frame});
      }
    }
  }
};

std::unique_ptr<Runtime> Runtime::create(const RuntimeOptions& options, std::string& error) {
  std::unique_ptr<fake::MotionSource> motion;
  const fake::BvhMotionSource* clip = nullptr;
  fake::BvhReplayOptions replay_options;
  if (!options.replay_path.empty()) {
    auto bvh = fake::BvhMotionSource::load(options.replay_path, error, replay_options);
    if (!bvh) {
      error = options.replay_path + ": " + error;
      return nullptr;
    }
    clip = bvh.get();
    motion = std::move(bvh);
  } else {
    motion = fake::make_scenario(options.scenario, options.user_height_m, error);
    if (!motion) return nullptr;
  }

  // Replayed clips put the "headset" on the head joint and the "controllers" on the wrists
  // (bvh_eval.py export, no device offsets): tell the solver so.
  ik::BodySolverConfig cfg;
  if (clip) {
    cfg.head_joint_in_headset_m = glm::vec3(0.0f);
    cfg.right_hand = ik::OffsetFor(ik::ControllerModel::wrist_marker);
    cfg.left_hand = ik::Mirrored(cfg.right_hand);
  }
  std::unique_ptr<Runtime> rt(new Runtime());
  rt->impl_ = std::make_unique<Impl>(cfg);
  Impl& m = *rt->impl_;
  m.options = options;
  m.clip = clip;
  m.clip_start_ns = replay_options.tpose_hold_ns + replay_options.tpose_blend_ns;

  fake::FakeRigOptions rig_options;
  rig_options.seed = options.seed;
  rig_options.speed = options.deterministic ? 0.0 : options.speed;
  rig_options.left_psmove = options.left_psmove;
  m.rig = std::make_unique<fake::FakeRig>(std::move(motion), rig_options);

  for (std::size_t i = 0; i < kRoles.size(); ++i) {
    const fake::FakeDeviceSpec* spec = m.rig->device(kRoles[i]);
    DeviceSlot& d = m.devices[i];
    d.identity = spec->identity;
    auto transport = m.rig->open(kRoles[i]);
    d.fake = transport.get();
    d.session = std::make_unique<drivers::DeviceSession>(std::move(transport));
    DevicePipelineConfig pc;
    pc.role = kRoles[i];
    pc.T_device_imu = spec->model.T_device_imu;
    pc.use_magnetometer = spec->model.has_mag;
    pc.fake = true;
    d.pipeline = std::make_unique<DevicePipeline>(pc);
    d.sink = std::make_unique<PipelineSink>(*d.pipeline, d.fake, options.deterministic);
    if (!d.session->start(options.deterministic ? 0 : monotonic_now_ns())) {
      error = d.identity.product + " did not start: " + d.session->reason();
      return nullptr;
    }
  }

  if (!options.state_dir.empty()) {
    // systemd's StateDirectory= creates it for the service; by hand, create the last level.
    if (::mkdir(options.state_dir.c_str(), 0755) != 0 && errno != EEXIST) {
      std::fprintf(stderr, "propriod: cannot create state directory %s: %s (gyro biases not kept)\n",
                   options.state_dir.c_str(), std::strerror(errno));
    }
    m.bias_path = options.state_dir + "/gyro-bias.txt";
    std::string bias_error;
    if (::access(m.bias_path.c_str(), F_OK) == 0 && !m.biases.load(m.bias_path, &bias_error)) {
      std::fprintf(stderr, "propriod: ignoring %s: %s\n", m.bias_path.c_str(), bias_error.c_str());
    }
    for (auto& d : m.devices) {
      if (const auto entry = m.biases.find(d.identity.serial)) {
        d.pipeline->restore_bias(entry->bias_radps, entry->sigma_radps);
        ++m.biases_restored;
      }
    }
  }

  m.writer = ShmWriter::create(options.shm, error);
  if (!m.writer) return nullptr;
  if (!options.record_path.empty()) {
    if (options.record_format != "joints-csv") {
      error = "unknown record format '" + options.record_format + "' (joints-csv)";
      return nullptr;
    }
    m.record = std::fopen(options.record_path.c_str(), "w");
    if (!m.record) {
      error = "cannot write " + options.record_path + ": " + std::strerror(errno);
      return nullptr;
    }
    ik::io::WriteJointHeader(m.record);
  }
  m.publish_topology();
  return rt;
}

Runtime::~Runtime() {
  if (!impl_) return;
  impl_->threads_stop = true;
  for (auto& d : impl_->devices) {
    if (d.thread.joinable()) d.thread.join();
  }
  if (impl_->tracking_thread.joinable()) impl_->tracking_thread.join();
  if (!impl_->bias_path.empty()) {
    // Keep what every device's filter learned for its next start.
    for (auto& d : impl_->devices) {
      const auto& f = d.pipeline->filter();
      impl_->biases.put(d.identity.serial, {f.bias_radps(), f.bias_sigma_radps()});
    }
    std::string bias_error;
    if (!impl_->biases.save(impl_->bias_path, &bias_error)) {
      std::fprintf(stderr, "propriod: cannot keep the gyro biases: %s\n", bias_error.c_str());
    }
  }
  if (impl_->record) std::fclose(impl_->record);
  if (impl_->writer) impl_->writer->close();
}

std::uint64_t Runtime::frames_published() const noexcept {
  return status().frames;
}

std::size_t Runtime::biases_restored() const noexcept { return impl_ ? impl_->biases_restored : 0; }

Runtime::Status Runtime::status() const noexcept {
  Status s;
  if (impl_) impl_->status.load(s);
  return s;
}

int Runtime::run(const std::atomic<bool>& stop, const RuntimeHooks& hooks) {
  Impl& m = *impl_;
  const std::int64_t period_ns = static_cast<std::int64_t>(1e9 / m.options.rate_hz);
  const std::int64_t start_ns = monotonic_now_ns();
  const std::int64_t limit_ns =
      m.options.run_seconds > 0 ? static_cast<std::int64_t>(m.options.run_seconds * 1e9) : INT64_MAX;
  m.writer->go_live(start_ns);

  if (m.options.deterministic) {
    // Motion-time stepping on this thread: regular ticks plus one tick exactly at every
    // clip frame, so each recorded row uses only samples up to its own frame time.
    const fake::MotionSource& motion = m.rig->motion();
    const std::int64_t end_ns = motion.loops() ? std::min(limit_ns, motion.duration_ns()) : motion.duration_ns();
    const std::int64_t clip_period_ns = m.clip ? static_cast<std::int64_t>(1e9 / m.clip->fps()) : 0;
    std::uint64_t track_n = 0;
    std::int64_t next_regular = 0;
    std::int64_t next_clip_frame = 0;
    if (hooks.on_ready) hooks.on_ready();
    std::array<fake::TrackedPose, 3> poses{};
    for (std::int64_t tick = 0; !stop.load(); ++tick) {
      const std::int64_t clip_t = m.clip ? m.clip_start_ns + next_clip_frame * clip_period_ns : INT64_MAX;
      const bool is_clip_tick = m.clip && clip_t <= next_regular;
      const std::int64_t t = is_clip_tick ? clip_t : next_regular;
      if (t > end_ns) break;
      for (auto& d : m.devices) {
        d.sink->advance(t);
        while (d.fake->last_report().t_ns <= t) {
          const std::uint64_t before = d.fake->reports_served();
          if (d.session->pump(t, 0, *d.sink) != drivers::SessionState::running) break;
          if (d.fake->reports_served() == before) break;  // stream ended
        }
        d.sink->advance(t);
      }
      while (static_cast<std::int64_t>(track_n) * fake::kTrackingPeriodNs <= t) {
        const std::int64_t tn = static_cast<std::int64_t>(track_n) * fake::kTrackingPeriodNs;
        if (m.rig->tracking(track_n, poses)) {
          fake::BodyTruth truth;
          const std::int64_t sf = motion.sample(tn, truth) ? truth.source_frame : -1;
          for (std::size_t i = 0; i < m.devices.size(); ++i) {
            if (poses[i].valid) m.devices[i].pipeline->feed_tracking(poses[i].T_world_device, tn, sf);
          }
        }
        ++track_n;
      }
      for (auto& d : m.devices) d.state.store(d.pipeline->state());
      m.solve_and_publish(t, monotonic_now_ns());
      if (is_clip_tick) {
        m.record_row(next_clip_frame, static_cast<double>(next_clip_frame) / m.clip->fps());
        ++next_clip_frame;
      } else {
        next_regular += period_ns;
      }
      if (hooks.on_tick && (tick % 50) == 0) hooks.on_tick();
    }
    return 0;
  }

  // Real time: one reader thread per device, one tracking thread, the solver here.
  for (auto& d : m.devices) d.thread = std::thread([&m, &d] { m.device_loop(d); });
  m.tracking_thread = std::thread([&m, start_ns] { m.tracking_loop(start_ns); });
  if (hooks.on_ready) hooks.on_ready();
  std::int64_t next = start_ns;
  std::int64_t next_hook = start_ns;
  // A replayed clip ends; keep publishing its last pose briefly, then stop like a finished file.
  const fake::MotionSource& motion = m.rig->motion();
  const double speed = m.options.speed > 0 ? m.options.speed : 1.0;
  const std::int64_t motion_end_ns =
      motion.loops() ? INT64_MAX
                     : start_ns + static_cast<std::int64_t>(static_cast<double>(motion.duration_ns()) / speed) +
                           500 * kNsPerMs;
  while (!stop.load(std::memory_order_relaxed) && next < motion_end_ns) {
    next += period_ns;
    const std::int64_t now = monotonic_now_ns();
    if (next < now - 10 * period_ns) next = now;  // fell far behind (suspend, debugger): skip
    sleep_until_ns(next);
    if (next - start_ns > limit_ns) break;
    const std::int64_t t = monotonic_now_ns();
    m.solve_and_publish(t, t);
    if (m.clip) {
      const std::int64_t sf = m.frame.source_frame == UINT64_MAX ? -1 : static_cast<std::int64_t>(m.frame.source_frame);
      if (sf >= 0) m.record_row(sf, static_cast<double>(sf) / m.clip->fps());
    }
    if (t >= next_hook) {
      next_hook = t + 100 * kNsPerMs;
      if (hooks.on_tick) hooks.on_tick();
    }
  }
  return 0;
}

}  // namespace proprio::daemon
