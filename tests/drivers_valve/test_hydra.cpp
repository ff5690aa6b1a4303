// Razer Hydra parser. No real Hydra capture exists anywhere we looked (shared/data/hid/README.md
// "Not found"): these tests check the parser against the DOCUMENTED layout only (docs/devices.md,
// after Monado's hydra driver), using reports built here from that layout.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "proprio/drivers/parser_factory.hpp"
#include "proprio/drivers/protocol.hpp"
#include "proprio/drivers/razer/hydra.hpp"

namespace pd = proprio::drivers;
namespace pr = proprio::drivers::razer;

namespace {

void put16(std::vector<std::uint8_t>& r, std::size_t at, int v) {
  const auto u = static_cast<std::uint16_t>(static_cast<std::int16_t>(v));
  r[at] = static_cast<std::uint8_t>(u & 0xff);
  r[at + 1] = static_cast<std::uint8_t>(u >> 8);
}

// Controller 0: at (100, -250, 400) mm, rotated 90 deg about z; controller 1 absent (zeros).
std::vector<std::uint8_t> report(std::uint8_t seq) {
  // The layout typed in from the published drivers (Monado's hydra driver, after VRPN's): a
  // 52-byte report, the sequence number at byte 7, the controllers' blocks at 8 and 30. Not the
  // parser's constants, so a wrong offset there cannot hide.
  std::vector<std::uint8_t> r(52, 0);
  r[7] = seq;
  const std::size_t o = 8;
  put16(r, o, 100);
  put16(r, o + 2, -250);
  put16(r, o + 4, 400);
  const int c = static_cast<int>(std::lround(std::sqrt(0.5) * 32768.0));
  put16(r, o + 6, c);   // w
  put16(r, o + 8, 0);   // x
  put16(r, o + 10, 0);  // y
  put16(r, o + 12, c);  // z
  r[o + 14] = 0x41;     // bumper + joystick click
  put16(r, o + 15, -16384);
  put16(r, o + 17, 32767);
  r[o + 19] = 255;
  return r;
}

}  // namespace

TEST(Hydra, DocumentedLayoutDecodesToSiPose) {
  pr::HydraParser p;
  pr::HydraReport out;
  ASSERT_EQ(p.parse_pose(report(7), out), pd::ParseError::none);
  const auto& c = out.controllers[0];
  ASSERT_TRUE(c.valid);
  EXPECT_NEAR(c.p_base_m.x, 0.100f, 1e-6f);
  EXPECT_NEAR(c.p_base_m.y, -0.250f, 1e-6f);
  EXPECT_NEAR(c.p_base_m.z, 0.400f, 1e-6f);
  EXPECT_NEAR(c.q_base_controller.w, std::sqrt(0.5f), 1e-4f);
  EXPECT_NEAR(c.q_base_controller.z, std::sqrt(0.5f), 1e-4f);
  EXPECT_NEAR(c.q_base_controller.x, 0.0f, 1e-6f);
  EXPECT_EQ(c.buttons, 0x41);
  EXPECT_NEAR(c.joystick_x, -0.5f, 1e-6f);
  EXPECT_NEAR(c.joystick_y, 1.0f, 1e-4f);
  EXPECT_FLOAT_EQ(c.trigger, 1.0f);
  EXPECT_FALSE(out.controllers[1].valid);  // all-zero orientation: no controller
  EXPECT_EQ(out.seq, 7u);
}

TEST(Hydra, SequenceDuplicatesAndLoss) {
  pr::HydraParser p;
  pr::HydraReport out;
  p.parse_pose(report(254), out);
  p.parse_pose(report(254), out);
  EXPECT_EQ(p.stats().duplicates, 1u);
  p.parse_pose(report(2), out);  // wraps, skipping 255, 0, 1
  EXPECT_EQ(p.stats().lost, 3u);
  EXPECT_EQ(out.seq, 258u);
}

TEST(Hydra, ImuInterfaceEmitsNoSamplesButInputs) {
  std::string error;
  auto p = pd::make_parser("hydra", {}, error);
  ASSERT_NE(p, nullptr) << error;
  pd::ParsedReport out;
  ASSERT_EQ(p->parse(report(1), out), pd::ParseError::none);
  EXPECT_EQ(out.count, 0u);
  EXPECT_TRUE(out.input.valid);
  EXPECT_EQ(out.input.buttons, 0x41u);
  EXPECT_FLOAT_EQ(out.input.axes[2], 1.0f);
  auto* hydra = dynamic_cast<pr::HydraParser*>(p.get());
  ASSERT_NE(hydra, nullptr);
  EXPECT_TRUE(hydra->last_report().controllers[0].valid);
}

TEST(Hydra, MalformedReports) {
  pr::HydraParser p;
  pd::ParsedReport out;
  auto r = report(1);
  EXPECT_EQ(p.parse(std::span(r).first(51), out), pd::ParseError::too_short);
  r.push_back(0);
  EXPECT_EQ(p.parse(r, out), pd::ParseError::too_long);
  EXPECT_EQ(p.parse({}, out), pd::ParseError::too_short);
  EXPECT_EQ(p.stats().rejected, 3u);
  EXPECT_EQ(p.stats().reports, 0u);
}

TEST(Hydra, MotionModeFeatureReportAsData) {
  const pd::DeviceProtocol* proto = pd::find_protocol("hydra");
  ASSERT_NE(proto, nullptr);
  ASSERT_EQ(proto->startup.size(), 1u);
  const auto bytes = proto->startup[0].bytes;
  ASSERT_EQ(bytes.size(), 91u);
  EXPECT_EQ(bytes[0], 0x00);
  EXPECT_EQ(bytes[6], 0x01);
  EXPECT_EQ(bytes[8], 0x04);
  EXPECT_EQ(bytes[9], 0x03);
  EXPECT_EQ(bytes[89], 0x06);
}
