#include "proprio/drivers/fake/fake_rig.hpp"

#include "proprio/drivers/sony/psmove_layout.hpp"

namespace proprio::drivers::fake {

namespace {

constexpr std::uint64_t kSeedMix = 0x9E3779B97F4A7C15ull;  // golden-ratio stream splitter

std::size_t slot(DeviceRole role) {
  switch (role) {
    case DeviceRole::head: return 0;
    case DeviceRole::left_hand: return 1;
    case DeviceRole::right_hand: return 2;
    default: return 3;
  }
}

BodyPart part(DeviceRole role) {
  return role == DeviceRole::left_hand ? BodyPart::left_hand
         : role == DeviceRole::right_hand ? BodyPart::right_hand
                                          : BodyPart::head;
}

std::string fake_path(DeviceRole role) {
  return "fake:" + std::string(role == DeviceRole::head ? "head" : role == DeviceRole::left_hand ? "left" : "right");
}

FakeDeviceSpec index_device(DeviceRole role, const ImuModel& model, std::string_view name, std::string_view product,
                            std::string_view device_class, const std::string& serial,
                            const std::string& path) {
  FakeDeviceSpec d;
  d.identity = {std::string(name), std::string(product), 0x28de, 0x2300, Bus::usb, 0, serial, path, role};
  d.capabilities = {model.rate_hz, model.acc.range(), model.gyr.range(), false, true, role != DeviceRole::head};
  d.model = model;
  d.parser_config.config_json = index_config_json(model, device_class, serial);
  d.parser_config.feature_reports.push_back(index_range_report(model));
  return d;
}

FakeDeviceSpec psmove_left(const std::string& serial, const std::string& path) {
  FakeDeviceSpec d;
  d.model = psmove_zcm1_model();
  d.identity = {"psmove-zcm1", "PlayStation Move ZCM1 (fake)", 0x054c, 0x03d5, Bus::bluetooth, -1,
                serial, path, DeviceRole::left_hand};
  d.capabilities = {d.model.rate_hz, d.model.acc.range(), d.model.gyr.range(), true, true, true};
  d.parser_config.feature_reports = psmove_zcm1_calibration_blocks();
  return d;
}

}  // namespace

FakeRig::FakeRig(std::unique_ptr<MotionSource> motion, const FakeRigOptions& options)
    : motion_(std::move(motion)), options_(options) {
  const std::string seed = std::to_string(options.seed);
  devices_[0] = index_device(DeviceRole::head, index_hmd_model(), "index-hmd", "Valve Index HMD (fake)", "hmd",
                             "FAKE-HMD-" + seed, fake_path(DeviceRole::head));
  ImuModel controller = index_controller_model();
  if (options.controller_rate_hz > 0.0) controller.rate_hz = static_cast<float>(options.controller_rate_hz);
  devices_[2] = index_device(DeviceRole::right_hand, controller, "index-controller",
                             "Valve Index controller (fake)", "controller", "FAKE-RIGHT-" + seed,
                             fake_path(DeviceRole::right_hand));
  const auto index_left = [&](const std::string& serial, const std::string& path) {
    return index_device(DeviceRole::left_hand, controller, "index-controller", "Valve Index controller (fake)",
                        "controller", serial, path);
  };
  const std::string move_serial = "fa:ce:00:00:00:" + std::to_string(options.seed % 100);
  devices_[1] = options.left_psmove ? psmove_left(move_serial, fake_path(DeviceRole::left_hand))
                                    : index_left("FAKE-LEFT-" + seed, fake_path(DeviceRole::left_hand));
  if (options.spare_left) {
    spare_ = options.left_psmove ? index_left("FAKE-SPARE-" + seed, "fake:spare")
                                 : psmove_left("fa:ce:00:00:01:" + std::to_string(options.seed % 100), "fake:spare");
  }
}

const FakeDeviceSpec* FakeRig::device(DeviceRole role) const noexcept {
  const std::size_t i = slot(role);
  return i < devices_.size() ? &devices_[i] : nullptr;
}

const FakeDeviceSpec* FakeRig::spare() const noexcept { return spare_ ? &*spare_ : nullptr; }

std::unique_ptr<FakeHidTransport> FakeRig::open(DeviceRole role) const {
  const FakeDeviceSpec* d = device(role);
  if (d == nullptr) return nullptr;
  return open_spec(*d, role, slot(role));
}

std::unique_ptr<FakeHidTransport> FakeRig::open_spare() const {
  if (!spare_) return nullptr;
  return open_spec(*spare_, DeviceRole::left_hand, 4);  // its own noise stream (3 is the tracking's)
}

std::unique_ptr<FakeHidTransport> FakeRig::open_spec(const FakeDeviceSpec& spec, DeviceRole role,
                                                     std::uint64_t noise_stream) const {
  const FakeDeviceSpec* d = &spec;
  StreamOptions so;
  so.seed = options_.seed * kSeedMix + noise_stream;
  so.noise = options_.noise;
  so.stale_first_report = options_.stale_first_report;
  so.field = options_.field;
  so.buttons = options_.buttons[slot(role)];
  std::unique_ptr<ReportSource> source;
  if (d->identity.name == "psmove-zcm1") {
    source = std::make_unique<PsMoveReportSource>(*motion_, part(role), d->model, so);
  } else {
    IndexStreamConfig stream;
    std::mt19937_64 rng(so.seed ^ 0x5eed);
    stream.first_ticks = static_cast<std::uint32_t>(rng());  // the counter is anywhere in its 89 s cycle
    stream.first_seq = static_cast<std::uint8_t>(rng());
    stream.first_slot = static_cast<std::uint8_t>(rng() % 3);
    if (role != DeviceRole::head) {
      // 48 MHz device clock: 192 773 ticks apart in the captures (~249 Hz).
      stream.ticks_per_sample = options_.controller_rate_hz > 0.0
                                    ? static_cast<std::uint32_t>(48.0e6 / options_.controller_rate_hz + 0.5)
                                    : 192'773u;
      if (!options_.controller_batched) stream.samples_per_report = {1, 1, 1, 1};  // else the HMD's 2, 3, 2, 3
    }
    source = std::make_unique<IndexReportSource>(*motion_, part(role), d->model, stream, so);
  }
  FakeTransportOptions to;
  to.pacing = options_.speed > 0.0 ? Pacing::real_time : Pacing::as_fast_as_possible;
  to.speed = options_.speed > 0.0 ? options_.speed : 1.0;
  auto t = std::make_unique<FakeHidTransport>(d->identity, std::move(source), to);
  if (d->identity.name == "psmove-zcm1") {
    t->set_feature_replies(0x10, d->parser_config.feature_reports);  // three blocks, in order
  } else {
    t->set_feature_replies(0x01, {d->parser_config.feature_reports.front()});
    auto chunks = index_config_chunks(d->parser_config.config_json);
    t->set_feature_replies(0x10, {chunks.front()});
    chunks.erase(chunks.begin());
    t->set_feature_replies(0x11, std::move(chunks));
  }
  return t;
}

bool FakeRig::tracking(std::uint64_t n, std::array<TrackedPose, 3>& out) const {
  std::mt19937_64 rng((options_.seed * kSeedMix + 3) ^ (n * 0xD1B54A32D192ED03ull));
  TrackingJob job;
  job.motion = motion_.get();
  job.t_ns = static_cast<std::int64_t>(n) * kTrackingPeriodNs;
  job.noise = options_.tracking;
  job.rng = options_.noise ? &rng : nullptr;
  job.out = &out;
  return job.Run();
}

}  // namespace proprio::drivers::fake
