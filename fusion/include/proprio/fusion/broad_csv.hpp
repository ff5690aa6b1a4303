// Reader for the BROAD CSV layout (header line naming the columns; gzip or plain text):
// t [s], gyr_* [rad/s], acc_* [m/s^2], mag_* [uT], optional gt_q*, gt_valid, movement.
// Used by `proprio fuse` and the regression tests; not on any hot path.
#pragma once

#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>

#include "proprio/drivers/imu_sample.hpp"

namespace proprio::fusion {

struct BroadTrial {
  std::vector<drivers::ImuSample> samples;  // t_ns from the t column
  std::vector<glm::quat> truth;             // sensor -> ENU, NaN where invalid (empty if absent)
  std::vector<bool> evaluated;              // gt_valid && movement (empty if absent)
};

// Reads the whole file. On failure returns false and puts a one-line reason in *error.
bool read_broad_csv(const std::string& path, BroadTrial* out, std::string* error);

}  // namespace proprio::fusion
