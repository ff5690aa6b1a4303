// Everything that happens to one device's samples before the solver sees it, with no
// threads and no I/O so it is testable and replayable: parsed samples -> host clock ->
// orientation filter -> device frame and world frame -> merged with tracked positions.
#pragma once

#include <cstdint>

#include "proprio/core/pose.hpp"
#include "proprio/daemon/device_state.hpp"
#include "proprio/drivers/device.hpp"
#include "proprio/drivers/parser.hpp"
#include "proprio/fusion/imu_filter.hpp"

namespace proprio::daemon {

// Maps a device's own sample clock to CLOCK_MONOTONIC: the smallest (arrival - device time)
// seen is the transport latency floor; it relaxes slowly so host/device clock drift is followed.
class DeviceClock {
 public:
  [[nodiscard]] std::int64_t to_host(std::int64_t device_ns, std::int64_t arrival_ns) noexcept;
  void reset() noexcept { valid_ = false; }

 private:
  std::int64_t offset_ns_ = 0;
  std::int64_t last_arrival_ns_ = 0;
  bool valid_ = false;
};

struct DevicePipelineConfig {
  drivers::DeviceRole role = drivers::DeviceRole::unknown;
  Pose T_device_imu{};          // the IMU chip inside the device (device configuration)
  bool use_magnetometer = true;
  float heading_align_tau_s = 2.0f;  // how fast tracked orientation corrects the IMU's heading
  bool fake = false;
};

class DevicePipeline {
 public:
  explicit DevicePipeline(const DevicePipelineConfig& config);

  // Host time (CLOCK_MONOTONIC) of a sample that arrived at arrival_ns.
  [[nodiscard]] std::int64_t host_time(const drivers::ImuSample& s, std::int64_t arrival_ns) noexcept {
    return clock_.to_host(s.t_ns, arrival_ns);
  }
  // Fuses one sample whose host time is known (see host_time).
  void push_sample(const drivers::ImuSample& s, std::int64_t host_ns) noexcept;
  void set_input(const drivers::InputState& input) noexcept { state_.input = input; }
  // When the newest report was read (the start of the latency the solver measures).
  void mark_report(std::int64_t read_ns) noexcept { state_.report_read_ns = read_ns; }
  void count_rejected(std::uint64_t rejected) noexcept { state_.reports_rejected = rejected; }
  // An absolute pose from a tracking system (lighthouse, cameras, the fake tracking channel).
  void feed_tracking(const Pose& T_world_device, std::int64_t t_ns, std::int64_t source_frame) noexcept;

  void set_connected(bool connected) noexcept;
  // The gyro bias learned in an earlier run (BiasStore, keyed by device serial).
  void restore_bias(const glm::vec3& bias_radps, float sigma_radps) noexcept {
    filter_.set_bias(bias_radps, sigma_radps);
  }
  [[nodiscard]] const DeviceState& state() const noexcept { return state_; }
  [[nodiscard]] const fusion::ImuFilter& filter() const noexcept { return filter_; }

 private:
  DevicePipelineConfig config_;
  fusion::ImuFilter filter_;
  DeviceClock clock_;
  DeviceState state_{};
  glm::quat q_imu_device_{1.0f, 0.0f, 0.0f, 0.0f};
  glm::quat q_heading_fix_{1.0f, 0.0f, 0.0f, 0.0f};  // yaw about world +Y from tracking
  bool heading_fixed_ = false;
  bool has_tracking_ = false;
  Pose last_tracked_{};
  std::int64_t last_tracked_ns_ = 0;
};

}  // namespace proprio::daemon
