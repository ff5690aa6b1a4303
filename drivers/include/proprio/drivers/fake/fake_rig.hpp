// FakeRig: one fake person (a MotionSource) wearing an Index HMD, an Index controller in
// the right hand and a PS Move ZCM1 in the left (or a second Index controller), plus the
// 90 Hz tracking channel. Deterministic for a seed; paced in real time, scaled, or as fast
// as possible. What `propriod --fake` opens instead of hidraw devices.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>

#include "proprio/drivers/device.hpp"
#include "proprio/drivers/fake/device_streams.hpp"
#include "proprio/drivers/fake/fake_transport.hpp"
#include "proprio/drivers/fake/tracking.hpp"
#include "proprio/drivers/parser_factory.hpp"

namespace proprio::drivers::fake {

struct FakeRigOptions {
  std::uint64_t seed = 1;
  double speed = 1.0;   // real-time factor; 0 = as fast as possible
  bool noise = true;
  bool left_psmove = true;  // false: the left hand is a second Index controller
  // A fourth device (FakeRig::spare()): a left-hand controller of the other model (an Index
  // controller beside a left PS Move, a PS Move beside a left Index), at "fake:spare", for
  // hotplug tests that put another model in the left hand. It follows the left hand's motion
  // and presses the left device's buttons (buttons[1]).
  bool spare_left = false;
  // IMU rate of the fake Index controllers, one report per sample; 0: the captured ~249 Hz.
  // 1000 makes a 3 x 1 kHz rig (with left_psmove = false) for the daemon's benchmark and soak.
  double controller_rate_hz = 0.0;
  // false: the Index controllers send one report per sample (the wired 249 Hz capture; at
  // 1 kHz the heaviest load, 1000 reads/s per controller). true: a report every 2-3 samples,
  // as the captured 1 kHz Index HMD does with the same 3-slot 0x20 report.
  bool controller_batched = false;
  bool stale_first_report = true;
  EarthField field{};
  TrackingNoise tracking{};
  // Buttons pressed on the head, left and right devices (button_script.hpp), in motion time.
  std::array<ButtonScript, 3> buttons{};
};

struct FakeDeviceSpec {
  DeviceIdentity identity;       // name = parser name, path "fake:<role>"
  DeviceCapabilities capabilities;
  ImuModel model;
  ParserConfig parser_config;    // what make_parser needs (range report, config JSON)
};

class FakeRig {
 public:
  FakeRig(std::unique_ptr<MotionSource> motion, const FakeRigOptions& options);

  [[nodiscard]] const MotionSource& motion() const noexcept { return *motion_; }
  [[nodiscard]] const FakeRigOptions& options() const noexcept { return options_; }
  // head, left_hand or right_hand; nullptr for other roles.
  [[nodiscard]] const FakeDeviceSpec* device(DeviceRole role) const noexcept;

  // The spare left-hand device (FakeRigOptions::spare_left); nullptr without one.
  [[nodiscard]] const FakeDeviceSpec* spare() const noexcept;

  // Opens a device: a transport streaming its reports from motion time 0, answering the
  // feature reports the real start-up reads (range report 0x01, config 0x10/0x11).
  [[nodiscard]] std::unique_ptr<FakeHidTransport> open(DeviceRole role) const;
  [[nodiscard]] std::unique_ptr<FakeHidTransport> open_spare() const;

  // Tracking poses of the three devices at the n-th 90 Hz tick; false past the motion's end.
  // The noise is a function of (seed, n) only, so any call order gives the same poses.
  bool tracking(std::uint64_t n, std::array<TrackedPose, 3>& out) const;

 private:
  std::unique_ptr<MotionSource> motion_;
  FakeRigOptions options_;
  [[nodiscard]] std::unique_ptr<FakeHidTransport> open_spec(const FakeDeviceSpec& d, DeviceRole role,
                                                            std::uint64_t noise_stream) const;

  std::array<FakeDeviceSpec, 3> devices_;
  std::optional<FakeDeviceSpec> spare_;
};

}  // namespace proprio::drivers::fake
