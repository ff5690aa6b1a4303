#include "proprio/fusion/imu_update_job.hpp"

namespace proprio::fusion {

bool ImuUpdateJob::Validate() const noexcept {
  return mount != nullptr && filter != nullptr && output != nullptr;
}

bool ImuUpdateJob::Run() const noexcept {
  if (!Validate()) return false;
  filter->set_use_mag(use_mag);
  for (const auto& s : samples) {
    if (filter->update(s)) output->t_ns = s.t_ns;
  }
  const ImuFilterFlags& f = filter->flags();
  const glm::quat q_enu_sensor = f.heading_from_mag ? filter->quat_9d() : filter->quat_6d();
  output->T_world_device.orientation = world_from_sensor_enu(q_enu_sensor, *mount);
  // omega_world = R_world_sensor * omega_sensor.
  output->angular_velocity_radps =
      kQ_world_enu * (q_enu_sensor * filter->angular_rate_radps());
  std::uint32_t flags = output->flags & kPosePositionInferred;
  if (!samples.empty() || output->t_ns != 0) flags |= kPoseOrientationValid;
  if (f.at_rest) flags |= kPoseAtRest;
  if (f.mag_disturbed) flags |= kPoseMagDisturbed;
  if (f.bias_converged) flags |= kPoseBiasConverged;
  if (f.heading_from_mag) flags |= kPoseHeadingFromMag;
  output->flags = flags;
  return true;
}

}  // namespace proprio::fusion
