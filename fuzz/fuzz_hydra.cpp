// libFuzzer target: arbitrary bytes into the Razer Hydra parser, whole and as 52-byte reports.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>

#include "proprio/drivers/razer/hydra.hpp"

namespace pd = proprio::drivers;
namespace pr = proprio::drivers::razer;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> input(data, size);
  pr::HydraParser parser;
  pd::ParsedReport out;
  (void)parser.parse(input, out);
  for (std::size_t at = 0; at + pr::kReportSize <= size; at += pr::kReportSize) {
    pr::HydraReport pose;
    if (parser.parse_pose(input.subspan(at, pr::kReportSize), pose) != pd::ParseError::none) __builtin_trap();
    for (const auto& c : pose.controllers) {
      const auto& q = c.q_base_controller;
      // Every reported orientation is a unit quaternion (or identity when invalid).
      if (std::fabs(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z - 1.0f) > 1e-3f) __builtin_trap();
    }
  }
  return 0;
}
