// One entry point for `propriod --fake[=SCENARIO]` and `--fake-replay=FILE.bvh`.
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "proprio/drivers/fake/motion_source.hpp"

namespace proprio::drivers::fake {

// A path ending in ".bvh" replays that clip (with the calibration T-pose prepended; the
// person's height comes from the clip, `height_m` is ignored); an empty spec means "demo";
// anything else names a built-in scenario for a person `height_m` tall.
// nullptr and a one-line reason in `error` on failure.
[[nodiscard]] std::unique_ptr<MotionSource> make_motion_source(std::string_view spec, float height_m,
                                                               std::string& error);

}  // namespace proprio::drivers::fake
