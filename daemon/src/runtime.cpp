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
#include "proprio/daemon/commands.hpp"
#include "proprio/daemon/controller_binding.hpp"
#include "proprio/daemon/device_hub.hpp"
#include "proprio/daemon/device_pipeline.hpp"
#include "proprio/daemon/doorbell.hpp"
#include "proprio/daemon/fake_devices.hpp"
#include "proprio/daemon/frame_builder.hpp"
#include "proprio/daemon/latency_histogram.hpp"
#include "proprio/daemon/mailbox.hpp"
#include "proprio/daemon/pose_inference.hpp"
#include "proprio/daemon/realtime.hpp"
#include "proprio/daemon/solver_schedule.hpp"
#include "proprio/drivers/device_session.hpp"
#include "proprio/drivers/device_table.hpp"
#include "proprio/drivers/fake/bvh_motion.hpp"
#include "proprio/drivers/fake/fake_rig.hpp"
#include "proprio/drivers/fake/scenarios.hpp"
#include "proprio/fusion/bias_store.hpp"
#include "proprio/fusion/body_models.hpp"
#include "proprio/ik/body_solver.hpp"
#include "proprio/ik/io/sparse_csv.hpp"

namespace proprio::daemon {

namespace {

using drivers::DeviceRole;
namespace fake = drivers::fake;

constexpr std::array<DeviceRole, 3> kRoles{DeviceRole::head, DeviceRole::left_hand, DeviceRole::right_hand};
constexpr std::size_t kPendingSamples = 64;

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
  const bool connected = (s->status & PROPRIO_SHM_DEV_CONNECTED) != 0;
  // A lost or IMU-only device counts once the neck/arm model has placed it (pose_inference).
  t.valid = (connected && (s->samples > 0 || (s->status & PROPRIO_SHM_DEV_POSITION_TRACKED))) ||
            (s->status & PROPRIO_SHM_DEV_POSITION_INFERRED) != 0;
  t.position_inferred = !connected || (s->status & PROPRIO_SHM_DEV_POSITION_TRACKED) == 0;
  return t;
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
  std::uint32_t head_heading_epoch = 0;    // DeviceState::heading_epoch of the head last tick
  std::atomic<bool> threads_stop{false};
  fusion::BiasStore biases;
  std::string bias_path;
  std::size_t biases_restored = 0;
  Mailbox<Runtime::Status> status;
  std::thread tracking_thread;
  // Real time (fake or real devices): the hotplug layer and its readers ring `doorbell`.
  Doorbell doorbell;
  std::unique_ptr<FakeDevices> fake_devices;
  std::unique_ptr<DeviceHub> hub;
  std::array<drivers::DeviceIdentity, 3> hub_identities{};
  std::uint64_t seen_topology = UINT64_MAX;
  std::array<const Mailbox<DeviceState>*, 3> boxes{};  // the newest state of head, left, right
  std::array<DeviceState, 3> work{};                   // this tick's copies, positions inferred
  fusion::BodyLengths lengths;
  glm::vec3 default_neck_pivot_m{0.0f};
  LatencyHistogram latency;
  std::int64_t last_p50_ns = 0;
  std::atomic<std::uint64_t> frames_on_doorbell{0};  // published as fresh data arrived
  std::atomic<std::uint64_t> frames_on_due{0};       // published at the due time (nothing new)
  std::atomic<std::int64_t> pending_period_ns{0};    // SIGHUP: a new rate for the solver loop
  std::int64_t last_latency_read_ns = 0;             // newest report behind the last latency sample
  std::atomic<double> rate_hz{0.0};                  // the rate the loop runs at
  std::int64_t last_p99_ns = 0;

  SolverCommands* commands = nullptr;  // control socket's commands and recorder (hooks)
  // Per hand (left, right): the device's input binding and its hand offset follow the
  // device in that role, chosen again whenever another device takes it (hotplug). Both
  // are functions of the device's parser name alone, so no per-hand model or name is kept:
  // the identities say what each hand holds, and a start with no device (empty names) is
  // what the mappers and the solver are built with (stick gesture, the config's offsets).
  std::array<ControllerInputMapper, 2> pads{};
  bool clip_hands = false;  // a replayed clip tracks the wrists themselves: offsets stay
  ik::BodySolverConfig base_config;

  explicit Impl(const ik::BodySolverConfig& cfg) : solver(cfg), base_config(cfg) {}

  // Another device in a hand role (`was` -> `now`, by parser name): that hand's teleport
  // gesture, and both hands' offsets from the tracked pose to the wrist (mirrored for the
  // left hand). A device we know no shape of gets the solver's default.
  void bind_hands(const std::array<drivers::DeviceIdentity, 3>& was,
                  const std::array<drivers::DeviceIdentity, 3>& now) {
    bool changed = false;
    std::array<ik::HandOffset, 2> offsets{base_config.left_hand, base_config.right_hand};
    for (std::size_t h = 0; h < 2; ++h) {
      const std::string& name = now[h + 1].name;
      if (name != was[h + 1].name) {
        changed = true;
        pads[h].bind(BindingFor(name));
      }
      if (const auto model = ik::ControllerModelFor(name)) {
        const ik::HandOffset right = ik::OffsetFor(*model);
        offsets[h] = h == 0 ? ik::Mirrored(right) : right;
      }
    }
    if (changed && !clip_hands) solver.SetHandOffsets(offsets[0], offsets[1]);
  }

  ik::ControllerInput controller_input(std::size_t hand, const DeviceState* s) {
    return pads[hand].map(s ? s->input : drivers::InputState{});
  }

  void publish_topology() {
    TopologyInput in;
    in.body = &solver.dimensions();
    in.calibration = body.calibration;
    for (std::size_t i = 0; i < devices.size(); ++i) {
      if (hub) in.devices[i] = hub_identities[i].name.empty() ? nullptr : &hub_identities[i];
      else in.devices[i] = &devices[i].identity;
    }
    in.fake = options.fake;
    build_topology(in, topology);
    writer->set_topology(topology);
  }

  // One solver tick at host time t_ns: newest device states -> body -> shm (+ recording).
  // False when there was nothing to publish (no head yet): only the heartbeat moved.
  bool solve_and_publish(std::int64_t t_ns, std::int64_t publish_ns) {
    ik::BodyInput in;
    std::int64_t newest = 0;
    std::int64_t source_frame = -1;
    if (hub && hub->topology_version() != seen_topology) {
      seen_topology = hub->topology_version();  // a role got another device: name it in the ring
      const std::array<drivers::DeviceIdentity, 3> was = hub_identities;
      hub_identities = hub->identities();
      bind_hands(was, hub_identities);
      publish_topology();
    }
    std::int64_t newest_read_ns = 0;
    for (std::size_t i = 0; i < devices.size(); ++i) {
      if (boxes[i]->load(states[i])) have_state[i] = true;
      if (have_state[i]) {
        newest = std::max(newest, states[i].sample_time_ns);
        source_frame = std::max(source_frame, states[i].source_frame);
        newest_read_ns = std::max(newest_read_ns, states[i].report_read_ns);
      }
      work[i] = states[i];
    }
    if (commands) commands->before_solve(solver, work, have_state, t_ns);  // control commands, recenter
    if (have_state[0] && work[0].heading_epoch != head_heading_epoch) {
      // The head's yaw jumped to a new reference (tracking took over from the IMU's own yaw):
      // heading, posture and feet restart from it, as after a recenter, instead of the slow
      // heading anchor taking many seconds to forget the old yaw.
      head_heading_epoch = work[0].heading_epoch;
      solver.Reset();
    }
    // Untracked or lost devices: neck model for the head, arm model for the hands.
    InferenceResult inferred;
    InferPositionsJob infer;
    infer.lengths = &lengths;
    infer.default_neck_pivot_world_m = default_neck_pivot_m;
    for (std::size_t i = 0; i < devices.size(); ++i) infer.devices[i] = have_state[i] ? &work[i] : nullptr;
    infer.result = &inferred;
    infer.Run();
    const auto state = [&](std::size_t i) { return have_state[i] ? &work[i] : nullptr; };
    in.t_ns = t_ns;
    in.head = tracked(state(0));
    in.left_hand = tracked(state(1));
    in.right_hand = tracked(state(2));
    in.left_input = controller_input(0, state(1));
    in.right_input = controller_input(1, state(2));
    if (!solver.Validate(in)) {
      writer->heartbeat(publish_ns);  // alive, but nothing to publish until the head appears
      return false;
    }
    solver.Run(in, body);
    if (commands) commands->after_solve(solver, body, t_ns);  // calibration news, recording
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
    fi.frame_flags = (options.fake ? PROPRIO_SHM_FRAME_FAKE_DEVICES : 0u) | inferred.frame_flags;
    if (!in.left_hand.valid || in.left_hand.position_inferred) fi.frame_flags |= PROPRIO_SHM_FRAME_LEFT_DEGRADED;
    if (!in.right_hand.valid || in.right_hand.position_inferred) fi.frame_flags |= PROPRIO_SHM_FRAME_RIGHT_DEGRADED;
    fi.source_frame = source_frame;
    build_frame(fi, frame);
    writer->publish(frame);
    // Only frames that carry a report newer than the last recorded one: a silent (lost) device
    // keeps its last read time in its mailbox and would otherwise count its age as latency.
    if (newest_read_ns > last_latency_read_ns) {
      latency.record(monotonic_now_ns() - newest_read_ns);
      last_latency_read_ns = newest_read_ns;
    }
    writer->heartbeat(publish_ns);
    Runtime::Status st;
    st.frames = writer->frames_published();
    st.generation = writer->generation();
    st.height_m = body.calibration.height_m;
    st.arm_span_m = body.calibration.arm_span_m;
    st.posture = static_cast<std::uint32_t>(body.posture);
    for (std::size_t i = 0; i < st.device_status.size(); ++i) {
      st.device_status[i] = frame.devices[i].status;
      if (const DeviceState* d = state(i)) {
        st.gyro_bias_radps[i] = {d->gyro_bias_radps.x, d->gyro_bias_radps.y, d->gyro_bias_radps.z};
      }
    }
    st.frame_flags = frame.frame_flags;
    st.latency_frames = latency.count();
    if ((st.frames & 63u) == 0 || st.frames < 64) {  // a percentile walk every 64 frames is plenty
      last_p50_ns = latency.quantile_ns(0.50);
      last_p99_ns = latency.quantile_ns(0.99);
    }
    st.latency_p50_ns = last_p50_ns;
    st.latency_p99_ns = last_p99_ns;
    st.devices_running = hub ? hub->running() : devices.size();
    st.frames_on_doorbell = frames_on_doorbell.load(std::memory_order_relaxed);
    st.frames_on_due = frames_on_due.load(std::memory_order_relaxed);
    st.rate_hz = rate_hz.load(std::memory_order_relaxed);
    status.store(st);
    return true;
  }

  void record_row(std::int64_t clip_frame, double time_s) {
    if (clip_frame <= last_recorded_frame) return;
    if (commands) commands->on_clip_frame(clip_frame, time_s, body, solver.diagnostics());  // proprio record
    last_recorded_frame = clip_frame;
    if (record) ik::io::WriteJointRow(record, static_cast<int>(clip_frame), time_s, body, solver.diagnostics());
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
        if (poses[i].valid) hub->tracking(i).store({poses[i].T_world_device, host_ns, source_frame});
      }
    }
  }
};

std::unique_ptr<Runtime> Runtime::create(const RuntimeOptions& options, std::string& error) {
  if (options.deterministic && !options.fake) {
    error = "--deterministic steps fake devices in motion time; add --fake or --fake-replay";
    return nullptr;
  }
  std::unique_ptr<fake::MotionSource> motion;
  const fake::BvhMotionSource* clip = nullptr;
  fake::BvhReplayOptions replay_options;
  if (options.fake && !options.replay_path.empty()) {
    auto bvh = fake::BvhMotionSource::load(options.replay_path, error, replay_options);
    if (!bvh) {
      error = options.replay_path + ": " + error;
      return nullptr;
    }
    clip = bvh.get();
    motion = std::move(bvh);
  } else if (options.fake) {
    motion = fake::make_scenario(options.scenario, options.user_height_m, error);
    if (!motion) return nullptr;
  }

  // Replayed clips put the "headset" on the head joint and the "controllers" on the wrists
  // (bvh_eval.py export, no device offsets): tell the solver so.
  ik::BodySolverConfig cfg;
  if (clip) {
    cfg.head = ik::HeadJointAt(glm::vec3(0.0f));
    cfg.right_hand = ik::OffsetFor(ik::ControllerModel::wrist_marker);
    cfg.left_hand = ik::Mirrored(cfg.right_hand);
  }
  std::unique_ptr<Runtime> rt(new Runtime());
  rt->impl_ = std::make_unique<Impl>(cfg);
  Impl& m = *rt->impl_;
  m.options = options;
  m.clip = clip;
  m.clip_hands = clip != nullptr;
  m.clip_start_ns = replay_options.tpose_hold_ns + replay_options.tpose_blend_ns;
  m.lengths = fusion::BodyLengths::from_height(options.user_height_m);
  m.rate_hz.store(options.rate_hz);
  m.default_neck_pivot_m = glm::vec3(0.0f, m.lengths.eye_height_m - m.lengths.neck_to_eye_up_m, 0.0f);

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
  }

  if (options.fake) {
    fake::FakeRigOptions rig_options;
    rig_options.seed = options.seed;
    rig_options.speed = options.deterministic ? 0.0 : options.speed;
    rig_options.left_psmove = options.left_psmove;
    rig_options.spare_left = options.fake_spare_left;
    rig_options.controller_rate_hz = options.fake_controller_rate_hz;
    rig_options.controller_batched = options.fake_controller_batched;
    rig_options.buttons = options.fake_buttons;
    m.rig = std::make_unique<fake::FakeRig>(std::move(motion), rig_options);
  }

  if (options.fake && options.deterministic) {
    // One thread, motion time: the sessions are stepped directly (no hotplug layer).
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
      if (!d.session->start(0)) {
        error = d.identity.product + " did not start: " + d.session->reason();
        return nullptr;
      }
      if (const auto entry = m.biases.find(d.identity.serial)) {
        d.pipeline->restore_bias(entry->bias_radps, entry->sigma_radps);
        ++m.biases_restored;
      }
      m.boxes[i] = &d.state;
    }
    m.bind_hands({}, {m.devices[0].identity, m.devices[1].identity, m.devices[2].identity});
  } else {
    // Real time: fake or real devices through the same hotplug manager and reader threads.
    DeviceHubOptions ho;
    ho.fake = options.fake;
    ho.real_devices = !options.fake;
    ho.filter = options.devices;
    ho.biases = &m.biases;
    ho.realtime = options.realtime;
    ho.realtime_priority = options.realtime_priority;
    ho.log = [](std::string_view line) {
      std::fprintf(stderr, "propriod: %.*s\n", static_cast<int>(line.size()), line.data());
    };
    if (options.fake) {
      m.fake_devices = std::make_unique<FakeDevices>(*m.rig);
      ho.factory = m.fake_devices->factory();
      FakeDevices* fd = m.fake_devices.get();
      ho.pipeline_config = [fd](const drivers::DeviceIdentity& id) { return fd->pipeline_config(id); };
    } else {
      ho.factory = drivers::hidapi_transport_factory();
    }
    m.hub = std::make_unique<DeviceHub>(std::move(ho), m.doorbell);
    for (std::size_t i = 0; i < kRoles.size(); ++i) {
      m.boxes[i] = &m.hub->state(i);
      if (m.fake_devices) m.devices[i].identity = m.fake_devices->identity(i);
    }
  }

  if (!options.record_path.empty() && clip == nullptr) {
    // Live frames go through `proprio record`, whose writer thread keeps the disk off the
    // solver thread; a replay in motion time has no deadline, so it writes here.
    error = "--record writes the frames of a replayed clip (--fake-replay); with live devices use "
            "`proprio record --out FILE`";
    return nullptr;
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
  if (impl_->hub) impl_->hub->stop();
  if (impl_->tracking_thread.joinable()) impl_->tracking_thread.join();
  if (!impl_->bias_path.empty()) {
    // Keep what every device's filter learned for its next start.
    if (impl_->hub) {
      impl_->hub->collect_biases(impl_->biases);
    } else {
      for (auto& d : impl_->devices) {
        if (!d.pipeline) continue;
        const auto& f = d.pipeline->filter();
        impl_->biases.put(d.identity.serial, {f.bias_radps(), f.bias_sigma_radps()});
      }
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

std::size_t Runtime::biases_restored() const noexcept {
  if (!impl_) return 0;
  return impl_->hub ? impl_->hub->biases_restored() : impl_->biases_restored;
}

std::vector<DeviceInfo> Runtime::devices() const {
  if (!impl_) return {};
  if (impl_->hub) return impl_->hub->devices();
  std::vector<DeviceInfo> out;
  for (std::size_t i = 0; i < impl_->devices.size(); ++i) {
    const DeviceSlot& d = impl_->devices[i];
    DeviceInfo info;
    info.slot = static_cast<int>(i);
    info.name = d.identity.name;
    info.product = d.identity.product;
    info.serial = d.identity.serial;
    info.path = d.identity.path;
    info.role = drivers::role_name(kRoles[i]);
    info.state = "running";  // deterministic: stepped on the solver thread, no counters shared
    out.push_back(std::move(info));
  }
  return out;
}

void Runtime::reconfigure(double rate_hz, const DeviceFilter& devices) {
  if (!impl_ || !impl_->hub) return;  // deterministic runs step in motion time: nothing to change
  if (rate_hz > 0) impl_->pending_period_ns.store(static_cast<std::int64_t>(1e9 / rate_hz));
  impl_->hub->set_filter(devices);
}

bool Runtime::set_fake_plugged(std::string_view device, bool plugged, std::string& error) {
  if (!impl_ || !impl_->fake_devices) {
    error = "only a real-time fake run (propriod --fake) has fake devices to unplug";
    return false;
  }
  return impl_->fake_devices->set_plugged(device, plugged, *impl_->hub, error);
}

Runtime::Status Runtime::status() const noexcept {
  Status s;
  if (impl_) impl_->status.load(s);
  return s;
}

int Runtime::run(const std::atomic<bool>& stop, const RuntimeHooks& hooks) {
  Impl& m = *impl_;
  std::int64_t period_ns = static_cast<std::int64_t>(1e9 / m.options.rate_hz);
  const std::int64_t start_ns = monotonic_now_ns();
  const std::int64_t limit_ns =
      m.options.run_seconds > 0 ? static_cast<std::int64_t>(m.options.run_seconds * 1e9) : INT64_MAX;
  m.writer->go_live(start_ns);
  m.commands = hooks.commands;
  if (m.commands) {
    m.commands->configure({m.clip != nullptr, m.options.deterministic,
                           m.clip ? 1.0 / m.clip->fps() : 1.0 / m.options.rate_hz});
  }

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
    if (m.commands && m.clip && !m.record && hooks.wait_for_recorder_s > 0) {
      // Every frame of the clip must reach `proprio record`: start once it is attached.
      std::fprintf(stderr, "propriod: waiting up to %.0f s for `proprio record` before the replay starts "
                   "(--no-wait to skip)\n", hooks.wait_for_recorder_s);
      if (!m.commands->wait_for_recorder(m.solver, static_cast<std::int64_t>(hooks.wait_for_recorder_s * 1e9), stop)) {
        std::fprintf(stderr, "propriod: no recorder attached; replaying anyway\n");
      }
    }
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

  // Real time: the device layer's threads, the fake tracking feed, the solver here.
  if (m.fake_devices) m.fake_devices->plug_all(*m.hub);
  std::string warning;
  m.hub->start(warning);  // real devices: enumerated and started before READY
  if (!warning.empty()) std::fprintf(stderr, "propriod: %s\n", warning.c_str());
  if (!m.options.fake && m.hub->running() == 0) {
    std::fprintf(stderr, "propriod: waiting for a headset (no supported device found; see `proprio devices`)\n");
  }
  if (m.rig) m.tracking_thread = std::thread([&m, start_ns] { m.tracking_loop(start_ns); });
  if (m.options.realtime) {
    std::string rt_error;
    if (!make_thread_realtime(m.options.realtime_priority, rt_error)) {
      std::fprintf(stderr, "propriod: solver thread: %s; running with normal priority\n", rt_error.c_str());
    }
  }
  if (hooks.on_ready) hooks.on_ready();
  std::int64_t next_hook = start_ns;
  // A replayed clip ends; keep publishing its last pose briefly, then stop like a finished file.
  const double speed = m.options.speed > 0 ? m.options.speed : 1.0;
  const std::int64_t motion_end_ns =
      !m.rig || m.rig->motion().loops()
          ? INT64_MAX
          : start_ns + static_cast<std::int64_t>(static_cast<double>(m.rig->motion().duration_ns()) / speed) +
                500 * kNsPerMs;
  // One frame per period on a fixed grid; inside the window before each due time (by default
  // the whole period) the first doorbell ring (a device stored a new state) publishes at once,
  // else the due time does.
  const auto grid_from = [&m](std::int64_t t_ns, std::int64_t p_ns) {
    return SolverSchedule(t_ns, p_ns, static_cast<std::int64_t>(m.options.solver_window * static_cast<double>(p_ns)));
  };
  SolverSchedule schedule = grid_from(start_ns, period_ns);
  constexpr std::int64_t kIdleTickNs = 50 * kNsPerMs;
  bool idle = false;
  while (!stop.load(std::memory_order_relaxed) && schedule.due_ns() < motion_end_ns) {
    if (const std::int64_t p = m.pending_period_ns.exchange(0); p > 0 && p != period_ns) {
      // SIGHUP with a new [solver] rate_hz: a new grid from now on; the ring stays.
      period_ns = p;
      schedule = grid_from(monotonic_now_ns(), p);
      m.rate_hz.store(1e9 / static_cast<double>(p));
      m.writer->set_publish_rate(static_cast<std::uint32_t>(std::lround(1e9 / static_cast<double>(p))));
      std::fprintf(stderr, "propriod: solver rate now %.0f Hz\n", 1e9 / static_cast<double>(p));
    }
    if (schedule.due_ns() - start_ns > limit_ns) break;
    bool rung = false;
    if (idle) {
      // Nothing to solve (no head): tick at 20 Hz, twice the heartbeat the ring promises
      // (>= 10 Hz), or at once when a device rings, instead of waking 500 times a second.
      m.doorbell.arm(0);
      rung = m.doorbell.wait(m.doorbell.seq(), monotonic_now_ns() + kIdleTickNs);
    } else if (schedule.window_open_ns() >= schedule.due_ns()) {
      sleep_until_ns(schedule.due_ns());  // --solver-window 0: strictly periodic
    } else {
      // Readers ring only from the window's opening on, so one wake-up per frame.
      m.doorbell.arm(schedule.window_open_ns());
      rung = m.doorbell.wait(m.doorbell.seq(), schedule.due_ns());
    }
    const std::int64_t t = monotonic_now_ns();
    const bool was_idle = idle;
    idle = !m.solve_and_publish(t, t);
    if (!idle) (rung ? m.frames_on_doorbell : m.frames_on_due).fetch_add(1, std::memory_order_relaxed);
    if (was_idle) {
      schedule = grid_from(t, period_ns);  // no burst of catch-up frames after an idle spell
    } else {
      schedule.advance(t);
    }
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
