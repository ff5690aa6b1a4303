// Razer Hydra (1532:0300): two wired controllers tracked by a magnetic base. It reports an
// absolute pose per controller, not IMU data, so besides the ImuParser interface (which emits
// no samples for it) this parser has a second output: HydraReport.
//
// Layout: ONLY from documentation (docs/devices.md, after Monado's hydra driver); no real
// capture exists (shared/data/hid/README.md "Not found"). Interface 0 sends 52-byte reports
// without a report id: byte 7 = sequence u8; controller 0 at byte 8, controller 1 at byte 30,
// 22 bytes each: int16 position[3] in mm, int16 orientation[4] / 32768 in the order w, x, y, z,
// u8 buttons (bit 0 bumper, 1..4 buttons 3,1,2,4, 5 middle, 6 joystick click), int16 joystick
// x, y / 32768, u8 trigger / 255; the last 2 bytes are not documented.
// Output is in the base's own frame, metres (no axis remapping: Monado's remaps of position
// (x, z, -y) and orientation (w, x, -y, -z) are not mutually consistent as a frame change, so
// the right one is left to a test with a real device).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "proprio/drivers/parser.hpp"
#include "proprio/drivers/unwrap.hpp"

namespace proprio::drivers::razer {

inline constexpr std::size_t kReportSize = 52;
inline constexpr std::size_t kSeqOffset = 7;
inline constexpr std::array<std::size_t, 2> kControllerOffset{8, 30};

struct HydraController {
  bool valid = false;               // false when the orientation is not a rotation (|q| far from 1)
  glm::vec3 p_base_m{0.0f};         // position in the base frame, metres
  glm::quat q_base_controller{1.0f, 0.0f, 0.0f, 0.0f};  // normalised
  std::uint8_t buttons = 0;
  float joystick_x = 0.0f;          // -1..1
  float joystick_y = 0.0f;
  float trigger = 0.0f;             // 0..1
};

struct HydraReport {
  std::uint64_t seq = 0;            // unwrapped from the 8-bit counter
  std::array<HydraController, 2> controllers{};
};

class HydraParser final : public ImuParser {
 public:
  // Pose output: too_short / too_long unless exactly 52 bytes; duplicates (same sequence
  // number as the last report) are decoded but counted in stats().duplicates.
  ParseError parse_pose(std::span<const std::uint8_t> report, HydraReport& out) noexcept;
  // ImuParser: validates and decodes like parse_pose (the pose is then in last_report()),
  // emits no IMU samples; `out.input` carries controller 0's buttons and axes
  // (axes[0..1] joystick, axes[2] trigger).
  ParseError parse(std::span<const std::uint8_t> report, ParsedReport& out) noexcept override;
  void reset() noexcept override;
  [[nodiscard]] const ParseStats& stats() const noexcept override { return stats_; }
  [[nodiscard]] const HydraReport& last_report() const noexcept { return last_; }

 private:
  SequenceTracker seq_{8};
  HydraReport last_{};
  ParseStats stats_{};
};

}  // namespace proprio::drivers::razer
