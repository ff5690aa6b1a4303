#include <cmath>

#include "proprio/drivers/razer/hydra.hpp"

#include "../le.hpp"

namespace proprio::drivers::razer {

namespace {

float le16f(const std::uint8_t* p) noexcept { return static_cast<float>(detail::le_i16(p)); }

HydraController read_controller(const std::uint8_t* p) noexcept {
  HydraController c;
  c.p_base_m = glm::vec3(le16f(p), le16f(p + 2), le16f(p + 4)) * 0.001f;
  const glm::quat q(le16f(p + 6) / 32768.0f, le16f(p + 8) / 32768.0f, le16f(p + 10) / 32768.0f,
                    le16f(p + 12) / 32768.0f);  // glm order: w, x, y, z
  const float norm = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  // A rotation quantised to int16 has |q| within ~1e-4 of 1; zeros mean "no controller".
  c.valid = std::fabs(norm - 1.0f) < 0.05f;
  c.q_base_controller = c.valid ? q / norm : glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
  c.buttons = p[14];
  c.joystick_x = le16f(p + 15) / 32768.0f;
  c.joystick_y = le16f(p + 17) / 32768.0f;
  c.trigger = static_cast<float>(p[19]) / 255.0f;
  return c;
}

}  // namespace

ParseError HydraParser::parse_pose(std::span<const std::uint8_t> report, HydraReport& out) noexcept {
  if (report.size() != kReportSize) {
    ++stats_.rejected;
    return report.size() < kReportSize ? ParseError::too_short : ParseError::too_long;
  }
  ++stats_.reports;
  const SeqStep step = seq_.accept(report[kSeqOffset]);
  if (!step.is_new) ++stats_.duplicates;
  stats_.lost += step.lost;
  out.seq = static_cast<std::uint64_t>(step.seq);
  for (std::size_t i = 0; i < 2; ++i) out.controllers[i] = read_controller(report.data() + kControllerOffset[i]);
  last_ = out;
  return ParseError::none;
}

ParseError HydraParser::parse(std::span<const std::uint8_t> report, ParsedReport& out) noexcept {
  out.count = 0;
  out.input = {};
  HydraReport pose;
  const ParseError e = parse_pose(report, pose);
  if (e != ParseError::none) return e;
  const HydraController& c = pose.controllers[0];
  out.input.buttons = c.buttons;
  out.input.axes[0] = c.joystick_x;
  out.input.axes[1] = c.joystick_y;
  out.input.axes[2] = c.trigger;
  out.input.valid = true;
  return ParseError::none;
}

void HydraParser::reset() noexcept {
  seq_.reset();
  last_ = {};
  stats_ = {};
}

}  // namespace proprio::drivers::razer
