// A pose from a tracking system (the fake 90 Hz channel), handed to a device's reader thread.
#pragma once

#include <cstdint>

#include "proprio/core/pose.hpp"

namespace proprio::daemon {

struct TrackedSample {
  Pose T_world_device{};
  std::int64_t t_ns = 0;
  std::int64_t source_frame = -1;
};

}  // namespace proprio::daemon
