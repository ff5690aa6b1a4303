#include <array>

#include <gtest/gtest.h>

#include "proprio/fusion/frames.hpp"
#include "proprio/fusion/imu_update_job.hpp"
#include "synthetic.hpp"

namespace proprio::fusion {
namespace {

void expect_vec_near(const glm::vec3& a, const glm::vec3& b, float tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

TEST(Frames, EnuToWorldIsYUpMinusZNorth) {
  expect_vec_near(kQ_world_enu * glm::vec3(1, 0, 0), glm::vec3(1, 0, 0), 1e-6f);   // east = +X
  expect_vec_near(kQ_world_enu * glm::vec3(0, 1, 0), glm::vec3(0, 0, -1), 1e-6f);  // north = -Z
  expect_vec_near(kQ_world_enu * glm::vec3(0, 0, 1), glm::vec3(0, 1, 0), 1e-6f);   // up = +Y
}

// A chip mounted rotated inside the device: the published pose is the device's.
TEST(Frames, MountRotationIsRemoved) {
  ImuMount mount;
  mount.q_device_sensor = glm::angleAxis(1.5707963f, glm::vec3(0, 0, 1));  // chip x = device y
  // Device level and facing north: device -Z (forward) is north, +Y up.
  const glm::quat q_world_device(1.0f, 0.0f, 0.0f, 0.0f);
  const glm::quat q_enu_sensor = glm::conjugate(kQ_world_enu) * q_world_device * mount.q_device_sensor;
  EXPECT_LT(test::angle_deg(world_from_sensor_enu(q_enu_sensor, mount), q_world_device), 1e-3f);
}

TEST(ImuUpdateJob, ValidatesAndPublishesWorldPoseAndRates) {
  ImuFilter filter;
  ImuMount mount;
  DevicePose out;
  ImuUpdateJob bad;
  EXPECT_FALSE(bad.Validate());
  EXPECT_FALSE(bad.Run());

  // Sensor = device, level, device forward (-Z world) = north; turning left at 0.5 rad/s.
  const glm::quat q_enu_sensor = glm::conjugate(kQ_world_enu);
  std::array<drivers::ImuSample, 300> samples{};
  const glm::vec3 w_sensor = glm::conjugate(q_enu_sensor) * glm::vec3(0, 0, 0.5f);  // about up
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const float t = static_cast<float>(i) * 0.004f;
    const glm::quat q = glm::angleAxis(0.5f * t, glm::vec3(0, 0, 1)) * q_enu_sensor;
    samples[i] = test::make_sample(static_cast<std::int64_t>(i) * 4'000'000, q, w_sensor);
  }
  ImuUpdateJob job{samples, &mount, true, &filter, &out};
  ASSERT_TRUE(job.Validate());
  ASSERT_TRUE(job.Run());
  EXPECT_EQ(out.t_ns, samples.back().t_ns);
  EXPECT_TRUE(out.flags & kPoseOrientationValid);
  EXPECT_TRUE(out.flags & kPoseHeadingFromMag);
  expect_vec_near(out.angular_velocity_radps, glm::vec3(0.0f, 0.5f, 0.0f), 1e-3f);  // about +Y
  const float t_end = static_cast<float>(samples.size() - 1) * 0.004f;
  const glm::quat expect_world = glm::angleAxis(0.5f * t_end, glm::vec3(0, 1, 0));
  EXPECT_LT(test::angle_deg(out.T_world_device.orientation, expect_world), 0.5f);
}

}  // namespace
}  // namespace proprio::fusion
