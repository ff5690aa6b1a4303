// Built-in scripted people for `propriod --fake=SCENARIO` and the tests.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "proprio/drivers/fake/motion_source.hpp"

namespace proprio::drivers::fake {

// tpose, idle, crouch, lean, step, walk, turn, reach, wave, and demo: a T-pose (2 s, arms
// horizontal, still), then idle, crouch, lean, step and wave, looping. All loop smoothly
// (position, velocity and acceleration continuous), so synthesised IMUs see no spikes.
[[nodiscard]] std::span<const std::string_view> scenario_names() noexcept;

// nullptr and a one-line reason in `error` for an unknown name or a height outside 0.5..2.5 m.
[[nodiscard]] std::unique_ptr<MotionSource> make_scenario(std::string_view name, float height_m,
                                                          std::string& error);

inline constexpr std::int64_t kTposeHoldNs = 2'000'000'000;  // the calibration T-pose

}  // namespace proprio::drivers::fake
