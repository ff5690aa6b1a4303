// The Watchman receiver parser against the real usbmon captures (shared/data/hid/README.md:
// an Index controller on 28de:2102, a Vive wand on 28de:2101), checked with oracles that do
// not come from our decoder: every report accepted, gravity ~1 g where the gyro says the
// controller is still, device time advancing like the host's usbmon time, sample steps that
// are whole ~4 ms periods, and inputs that move in the "all buttons pressed in turn" recording.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "capture.hpp"
#include "proprio/drivers/hexfile.hpp"
#include "proprio/drivers/parser_factory.hpp"
#include "proprio/drivers/protocol.hpp"
#include "proprio/drivers/valve/watchman.hpp"

namespace pd = proprio::drivers;
namespace pv = proprio::drivers::valve;
using proprio::test::hid_data;
using proprio::test::median;

namespace {

constexpr double kG = 9.80665;
constexpr const char* kIndexConfig = "valve-index/watchman-28de-2102-index-controller-config.json";
constexpr const char* kIndexButtonsConfig = "valve-index/watchman-28de-2102-index-controller-buttons-config.json";
constexpr const char* kWandConfig = "valve-vive/watchman-28de-2101-vive-wand-config.json";

std::unique_ptr<pd::ImuParser> make(const std::string& device, const std::string& config) {
  pd::ParserConfig cfg;
  if (!config.empty()) cfg.config_json = proprio::test::read_text(hid_data(config));
  std::string error;
  auto parser = pd::make_parser(device, cfg, error);
  EXPECT_NE(parser, nullptr) << error;
  return parser;
}

pv::WatchmanParser& watchman(pd::ImuParser& p) { return dynamic_cast<pv::WatchmanParser&>(p); }

struct Decoded {
  std::vector<pd::ImuSample> samples;
  std::vector<pd::InputState> inputs;  // every input state a report emitted, in order
  pd::ParseStats stats;
  std::uint64_t unknown = 0;
  std::uint64_t clock_jumps = 0;
  std::size_t reports = 0;
  double host_span_s = 0.0;  // usbmon completion time, last report minus first (file header)
};

// "usbmon completion time of first = A s, last = B s" from the file header.
double host_span(const pd::HexFile& f) {
  for (const auto& c : f.comments) {
    const auto at = c.find("time of first = ");
    const auto last = c.find("last = ");
    if (at != std::string::npos && last != std::string::npos) {
      return std::strtod(c.c_str() + last + 7, nullptr) - std::strtod(c.c_str() + at + 16, nullptr);
    }
  }
  return 0.0;
}

Decoded decode(const std::string& device, const std::string& capture, const std::string& config) {
  Decoded d;
  auto parser = make(device, config);
  if (!parser) return d;
  pd::HexFile file;
  std::string error;
  EXPECT_TRUE(pd::read_hex_file(hid_data(capture).string(), file, error)) << error;
  EXPECT_TRUE(file.errors.empty());
  pd::ParsedReport out;
  for (const auto& r : file.reports) {
    EXPECT_EQ(parser->parse(r.bytes, out), pd::ParseError::none) << capture << " line " << r.line;
    for (std::size_t i = 0; i < out.count; ++i) d.samples.push_back(out.samples[i]);
    if (out.input.valid) d.inputs.push_back(out.input);
  }
  d.reports = file.reports.size();
  d.stats = parser->stats();
  d.unknown = watchman(*parser).unknown_events();
  d.clock_jumps = watchman(*parser).clock_jumps();
  d.host_span_s = host_span(file);
  return d;
}

// Time increases, every step is a whole number of ~4 ms periods (a wrongly assembled time byte
// would leave steps off by 1.4 ms or more), the median per-period step is 4 ms, and the
// device clock covers the host's time span: never more, and less by at most `spliced_s` (time a
// clock-jump splice took out). Returns the median step in ms.
double expect_timing(const Decoded& d, double spliced_s) {
  EXPECT_GT(d.samples.size(), 10u);
  if (d.samples.size() < 2) return 0.0;
  std::vector<double> dt_ms;
  for (std::size_t i = 1; i < d.samples.size(); ++i) {
    EXPECT_GT(d.samples[i].t_ns, d.samples[i - 1].t_ns) << "time must increase, sample " << i;
    EXPECT_GT(d.samples[i].seq, d.samples[i - 1].seq);
    const double dt = static_cast<double>(d.samples[i].t_ns - d.samples[i - 1].t_ns) * 1e-6;
    EXPECT_LT(dt, 1000.0) << "no emitted gap of a second or more, sample " << i;
    dt_ms.push_back(dt);
  }
  // Per-period step: messages are lost (and 0x24-only files are sparse), so a step spans k
  // periods. The wand's time bytes jitter by up to 64 us (a 3.94 ms step next to a 4.06 ms one).
  std::vector<double> period_ms;
  std::size_t fractional = 0;
  for (double dt : dt_ms) {
    const double periods = std::max(1.0, std::round(dt / 4.0));
    period_ms.push_back(dt / periods);
    if (std::abs(dt / periods - 4.0) > 0.1) ++fractional;
  }
  EXPECT_EQ(fractional, 0u);
  const double step = median(period_ms);
  EXPECT_NEAR(step, 4.0, 0.05);
  const double device_span_s = static_cast<double>(d.samples.back().t_ns - d.samples.front().t_ns) * 1e-9;
  EXPECT_GT(d.host_span_s, 0.0) << "capture header has no usbmon times";
  EXPECT_LE(device_span_s, d.host_span_s + 0.02);
  EXPECT_GE(device_span_s, d.host_span_s - spliced_s - 0.02);
  std::printf("  %zu reports -> %zu samples, sample period %.4f ms (%.1f Hz), device %.3f s vs usbmon %.3f s, "
              "duplicates %llu, lost %llu, unknown %llu\n",
              d.reports, d.samples.size(), step, 1000.0 / step, device_span_s, d.host_span_s,
              static_cast<unsigned long long>(d.stats.duplicates), static_cast<unsigned long long>(d.stats.lost),
              static_cast<unsigned long long>(d.unknown));
  return step;
}

// Median |acc| over the at-rest stretches: samples whose 4 neighbours either side and own gyro
// all read under 0.05 rad/s (3 deg/s). A single slow sample is not enough: the wand capture
// swings like a pendulum, and its turning points read 0.985 g.
double resting_gravity(const Decoded& d, std::size_t& resting) {
  std::vector<double> norms;
  constexpr std::size_t kHalf = 4;
  for (std::size_t i = kHalf; i + kHalf < d.samples.size(); ++i) {
    bool still = true;
    for (std::size_t j = i - kHalf; j <= i + kHalf; ++j) still = still && glm::length(d.samples[j].gyr_radps) < 0.05f;
    if (still) norms.push_back(glm::length(glm::dvec3(d.samples[i].acc_mps2)));
  }
  resting = norms.size();
  return median(norms);
}

void expect_resting_gravity(const Decoded& d, std::size_t min_resting, double tolerance = 0.01) {
  std::size_t resting = 0;
  const double g = resting_gravity(d, resting);
  EXPECT_GE(resting, min_resting);
  EXPECT_NEAR(g, kG, tolerance * kG);
  std::printf("  resting samples %zu, median |acc| %.3f m/s^2 (%.4f g)\n", resting, g, g / kG);
}

std::vector<std::vector<std::uint8_t>> reports_of(const std::string& capture) {
  pd::HexFile f;
  std::string error;
  (void)pd::read_hex_file(hid_data(capture).string(), f, error);
  std::vector<std::vector<std::uint8_t>> out;
  for (const auto& r : f.reports) out.push_back(r.bytes);
  return out;
}

// A 0x23 report holding one message with the given payload bytes.
std::vector<std::uint8_t> one_message(std::uint16_t time16, std::initializer_list<std::uint8_t> payload) {
  std::vector<std::uint8_t> r(pv::kWatchmanOneMessageReportSize, 0);
  r[0] = pv::kWatchmanOneMessageId;
  r[1] = static_cast<std::uint8_t>(time16 >> 8);
  r[2] = static_cast<std::uint8_t>(payload.size() + 1);
  r[3] = static_cast<std::uint8_t>(time16 & 0xff);
  std::copy(payload.begin(), payload.end(), r.begin() + 4);
  return r;
}

}  // namespace

TEST(WatchmanCaptures, IndexControllerOneMessageReports) {
  const std::string cap = "valve-index/watchman-28de-2102-index-controller-ep81-report-0x23.hex";
  PROPRIO_REQUIRE_CAPTURE(hid_data(cap));
  const Decoded d = decode("watchman-index-controller", cap, kIndexConfig);
  EXPECT_EQ(d.stats.reports, d.reports);
  EXPECT_EQ(d.stats.rejected, 0u);
  EXPECT_EQ(d.stats.samples, d.samples.size());
  EXPECT_EQ(d.clock_jumps, 1u);
  // The messages on the old time base trickle in over the first 0.2 s of usbmon time (the 0x24
  // file still has them at 0.204 s) while their own clock moves 15 ms: the splice takes that out.
  expect_timing(d, 0.21);
  expect_resting_gravity(d, 100);
}

TEST(WatchmanCaptures, IndexControllerTwoMessageReports) {
  const std::string cap = "valve-index/watchman-28de-2102-index-controller-ep81-report-0x24.hex";
  PROPRIO_REQUIRE_CAPTURE(hid_data(cap));
  const Decoded d = decode("watchman-index-controller", cap, kIndexConfig);
  EXPECT_EQ(d.stats.rejected, 0u);
  // 14 reports, 28 messages: more samples than reports.
  EXPECT_GT(d.samples.size(), d.reports);
  for (std::size_t i = 1; i < d.samples.size(); ++i) EXPECT_GT(d.samples[i].t_ns, d.samples[i - 1].t_ns);
  // Too few samples for an at-rest stretch: gravity over all of them, moving or not.
  std::vector<double> norms;
  for (const auto& s : d.samples) norms.push_back(glm::length(glm::dvec3(s.acc_mps2)));
  EXPECT_NEAR(median(norms), kG, 0.02 * kG);
}

TEST(WatchmanCaptures, IndexControllerClockRestartKeepsTimeMonotonic) {
  // The capture starts with messages stamped 0x27xx, then (right after the receiver's protocol
  // switch) the controller's clock reads 0xf3xx: 3.4e9 ticks on, which a 32-bit unwrap reads as
  // 18 s back. The parser splices one period after the last old sample.
  const std::string cap = "valve-index/watchman-28de-2102-index-controller-ep81-report-0x23.hex";
  PROPRIO_REQUIRE_CAPTURE(hid_data(cap));
  const auto reports = reports_of(cap);
  ASSERT_GE(reports.size(), 3u);
  ASSERT_EQ(reports[0][1], 0x27);
  ASSERT_EQ(reports[2][1], 0xf3);
  auto p = make("watchman-index-controller", kIndexConfig);
  pd::ParsedReport out;
  std::vector<std::int64_t> t;
  for (std::size_t i = 0; i < 3; ++i) {
    ASSERT_EQ(p->parse(reports[i], out), pd::ParseError::none);
    for (std::size_t k = 0; k < out.count; ++k) t.push_back(out.samples[k].t_ns);
  }
  ASSERT_EQ(t.size(), 3u);
  EXPECT_GT(t[2], t[1]);
  EXPECT_EQ(t[2] - t[1], pd::ticks_to_ns(pv::kWatchmanPeriodTicks, pd::TickPeriod::from_hz(48'000'000)));
  EXPECT_EQ(p->stats().duplicates, 0u);
  EXPECT_EQ(watchman(*p).clock_jumps(), 1u);
}

TEST(WatchmanCaptures, IndexControllerButtonsRecording) {
  const std::string start = "valve-index/watchman-28de-2102-index-controller-buttons-ep81-report-0x23.hex";
  const std::string mid = "valve-index/watchman-28de-2102-index-controller-buttons-ep81-report-0x23-mid.hex";
  const std::string two = "valve-index/watchman-28de-2102-index-controller-buttons-ep81-report-0x24.hex";
  PROPRIO_REQUIRE_CAPTURE(hid_data(mid));
  for (const std::string& cap : {start, two}) {
    const Decoded d = decode("watchman-index-controller", cap, kIndexButtonsConfig);
    EXPECT_EQ(d.stats.rejected, 0u) << cap;
    expect_resting_gravity(d, 90);
    expect_timing(d, 0.0);
    // Opens with messages stamped 6 s before the rest (0x13xx, then 0x24xx within 2 ms of
    // usbmon time): one splice, not a 6 s leap.
    EXPECT_EQ(d.clock_jumps, 1u) << cap;
  }
  const Decoded s = decode("watchman-index-controller", start, kIndexButtonsConfig);
  // Battery metadata (marker 0x80, 0x5d = 93 %) appears once in the first window.
  ASSERT_FALSE(s.inputs.empty());
  EXPECT_NEAR(s.inputs.back().battery, 0.93f, 1e-6f);

  auto p = make("watchman-index-controller", kIndexButtonsConfig);
  pd::ParsedReport out;
  std::vector<pd::InputState> inputs;
  float min_index = 1.0f, max_index = 0.0f;
  for (const auto& r : reports_of(mid)) {
    ASSERT_EQ(p->parse(r, out), pd::ParseError::none);
    if (!out.input.valid) continue;
    inputs.push_back(out.input);
    const float index = watchman(*p).hand().finger_proximity[3];
    min_index = std::min(min_index, index);
    max_index = std::max(max_index, index);
  }
  ASSERT_GT(inputs.size(), 50u);
  float min_x = 1, max_x = -1, min_y = 1, max_y = -1;
  std::uint32_t touch_seen = 0, touch_all = 0xff00;
  for (const auto& in : inputs) {
    min_x = std::min(min_x, in.axes[0]);
    max_x = std::max(max_x, in.axes[0]);
    min_y = std::min(min_y, in.axes[1]);
    max_y = std::max(max_y, in.axes[1]);
    for (float a : in.axes) EXPECT_TRUE(a >= -1.0f && a <= 1.0f);
    // The trackpad is never touched in this window, so the motion events are the stick's.
    EXPECT_EQ(in.buttons & pv::kWatchmanTrackpadTouch, 0u);
    EXPECT_EQ(in.axes[4], 0.0f);
    touch_seen |= in.buttons & 0xff00u;
    touch_all &= in.buttons;
  }
  std::printf("  stick x %.3f..%.3f, y %.3f..%.3f; index-finger proximity %.3f..%.3f; touch bits seen 0x%04x\n",
              min_x, max_x, min_y, max_y, min_index, max_index, touch_seen);
  EXPECT_GT(max_x, 0.95f);   // pushed fully right
  EXPECT_LT(min_x, -0.5f);   // then up-left
  EXPECT_GT(max_y, 0.7f);
  EXPECT_LT(min_y, -0.8f);   // and down
  EXPECT_NE(touch_seen & pv::kWatchmanTouchThumbstick, 0u);
  // The trigger is touched at the start of the window and let go later.
  EXPECT_NE(touch_seen & pv::kWatchmanTouchTrigger, 0u);
  EXPECT_EQ(touch_all & pv::kWatchmanTouchTrigger, 0u);
  EXPECT_GT(max_index - min_index, 0.1f);
  // The stick springs back to the centre once: the last motion event is (0, 0) or near it.
  EXPECT_TRUE(std::any_of(inputs.begin(), inputs.end(),
                          [](const auto& in) { return in.axes[0] == 0.0f && in.axes[1] == 0.0f; }));
}

TEST(WatchmanCaptures, ViveWandReports) {
  const std::string one = "valve-vive/watchman-28de-2101-vive-wand-ep81-report-0x23.hex";
  const std::string two = "valve-vive/watchman-28de-2101-vive-wand-ep81-report-0x24.hex";
  PROPRIO_REQUIRE_CAPTURE(hid_data(one));
  const Decoded d = decode("watchman-vive-wand", one, kWandConfig);
  EXPECT_EQ(d.stats.rejected, 0u);
  expect_timing(d, 0.0);
  // The wand rests untouched: input events arrive (buttons/trigger/trackpad all zero).
  ASSERT_FALSE(d.inputs.empty());
  for (const auto& in : d.inputs) {
    EXPECT_EQ(in.buttons, 0u);
    for (float a : in.axes) EXPECT_EQ(a, 0.0f);
    EXPECT_LT(in.battery, 0.0f) << "its battery byte reads 00: unknown, not empty";
  }
  // The 0x24 window ends at rest. Without the config, gravity reads 1 g to 0.2 %; this wand's
  // config acc_bias z = -0.204 m/s^2 points along gravity in this pose, so the calibrated
  // value reads 2.4 % low (one pose cannot tell whether that bias is right).
  const Decoded raw = decode("watchman-vive-wand", two, "");
  EXPECT_EQ(raw.stats.rejected, 0u);
  EXPECT_GT(raw.samples.size(), raw.reports / 2);
  expect_resting_gravity(raw, 40, 0.01);
  const Decoded calibrated = decode("watchman-vive-wand", two, kWandConfig);
  expect_resting_gravity(calibrated, 40, 0.03);
}

TEST(WatchmanCaptures, ViveWandDisconnectReleasesInput) {
  const std::string cap = "valve-vive/watchman-28de-2101-vive-wand-ep81-report-0x26.hex";
  PROPRIO_REQUIRE_CAPTURE(hid_data(cap));
  auto p = make("watchman-vive-wand", kWandConfig);
  pd::ParsedReport out;
  // Hold the trigger (first-generation input 0xf4: trigger byte), then the real 0x26 report.
  ASSERT_EQ(p->parse(one_message(0x1000, {0xf4, 0xff}), out), pd::ParseError::none);
  ASSERT_TRUE(out.input.valid);
  EXPECT_EQ(out.input.axes[2], 1.0f);
  const auto reports = reports_of(cap);
  ASSERT_EQ(reports.size(), 1u);
  ASSERT_EQ(p->parse(reports[0], out), pd::ParseError::none);
  EXPECT_TRUE(out.input.valid);
  EXPECT_EQ(out.input.axes[2], 0.0f);
  EXPECT_EQ(out.count, 0u);
  EXPECT_EQ(watchman(*p).disconnects(), 1u);
}

TEST(Watchman, WrongSizesIdsAndLengthsAreRejected) {
  auto p = make("watchman-index-controller", "");
  pd::ParsedReport out;
  auto r = one_message(0x1234, {0x80, 0x10, 1, 0, 2, 0, 3, 0, 4, 0, 5, 0, 6, 0});
  EXPECT_EQ(p->parse(std::span<const std::uint8_t>(r.data(), 29), out), pd::ParseError::too_short);
  auto longer = r;
  longer.push_back(0);
  EXPECT_EQ(p->parse(longer, out), pd::ParseError::too_long);
  auto two = r;
  two[0] = pv::kWatchmanTwoMessagesId;  // a 0x24 needs 59 bytes
  EXPECT_EQ(p->parse(two, out), pd::ParseError::too_short);
  auto wrong = r;
  wrong[0] = 0x25;
  EXPECT_EQ(p->parse(wrong, out), pd::ParseError::wrong_report_id);
  EXPECT_EQ(p->parse({}, out), pd::ParseError::too_short);
  const std::uint8_t disconnect_short[] = {pv::kWatchmanDisconnectId};
  EXPECT_EQ(p->parse(disconnect_short, out), pd::ParseError::too_short);
  auto zero_len = r;
  zero_len[2] = 0;
  EXPECT_EQ(p->parse(zero_len, out), pd::ParseError::bad_value);
  auto over_len = r;
  over_len[2] = 28;  // payload would be 27 of 26 bytes
  EXPECT_EQ(p->parse(over_len, out), pd::ParseError::bad_value);
  auto cut_imu = r;
  cut_imu[2] = 10;  // the IMU flag promises 13 bytes, the length gives 8 after the flags
  EXPECT_EQ(p->parse(cut_imu, out), pd::ParseError::too_short);
  auto cut_input = one_message(0x1234, {0x20, 0xf2, 0x01, 0x02});  // motion needs 4 bytes
  EXPECT_EQ(p->parse(cut_input, out), pd::ParseError::too_short);
  EXPECT_EQ(out.count, 0u);
  EXPECT_FALSE(out.input.valid);
  EXPECT_EQ(p->stats().rejected, 10u);
  EXPECT_EQ(p->stats().reports, 0u);
  // The good one still parses: 16-bit message time, time byte 0x10, acc (1, 2, 3).
  ASSERT_EQ(p->parse(r, out), pd::ParseError::none);
  ASSERT_EQ(out.count, 1u);
  EXPECT_EQ(out.samples[0].t_ns, pd::ticks_to_ns((std::int64_t{0x1234} << 16) | 0x1000,
                                                 pd::TickPeriod::from_hz(48'000'000)));
  EXPECT_NEAR(out.samples[0].acc_mps2.y, 2.0 * 8.0 * kG / 32768.0, 1e-6);
}

TEST(Watchman, CorruptedReportsBetweenRealOnesLoseNothing) {
  for (const auto& [device, cap] :
       {std::pair<std::string, std::string>{"watchman-index-controller",
                                            "valve-index/watchman-28de-2102-index-controller-buttons-ep81-report-0x24.hex"},
        std::pair<std::string, std::string>{"watchman-vive-wand",
                                            "valve-vive/watchman-28de-2101-vive-wand-ep81-report-0x24.hex"}}) {
    PROPRIO_REQUIRE_CAPTURE(hid_data(cap));
    const auto reports = reports_of(cap);
    ASSERT_GT(reports.size(), 50u);
    auto clean = make(device, "");
    auto noisy = make(device, "");
    pd::ParsedReport a, b;
    std::size_t rejected = 0;
    for (const auto& r : reports) {
      // Truncated, then with the second message's length byte broken.
      const std::vector<std::uint8_t> truncated(r.begin(), r.end() - 1);
      EXPECT_EQ(noisy->parse(truncated, b), pd::ParseError::too_short);
      auto bad_len = r;
      bad_len[1 + pv::kWatchmanMessageSize + 1] = 0xff;
      EXPECT_EQ(noisy->parse(bad_len, b), pd::ParseError::bad_value);
      EXPECT_EQ(b.count, 0u);
      rejected += 2;
      ASSERT_EQ(clean->parse(r, a), pd::ParseError::none);
      ASSERT_EQ(noisy->parse(r, b), pd::ParseError::none);
      ASSERT_EQ(a.count, b.count);
      for (std::size_t i = 0; i < a.count; ++i) {
        EXPECT_EQ(a.samples[i].t_ns, b.samples[i].t_ns);
        EXPECT_EQ(a.samples[i].seq, b.samples[i].seq);
        EXPECT_EQ(a.samples[i].acc_mps2, b.samples[i].acc_mps2);
      }
      EXPECT_EQ(a.input.valid, b.input.valid);
      EXPECT_EQ(a.input.buttons, b.input.buttons);
      EXPECT_EQ(a.input.axes, b.input.axes);
    }
    EXPECT_EQ(clean->stats().samples, noisy->stats().samples);
    EXPECT_EQ(noisy->stats().rejected, rejected);
    EXPECT_GT(clean->stats().samples, 0u);
  }
}

TEST(Watchman, RepeatedReportIsADuplicate) {
  const std::string cap = "valve-vive/watchman-28de-2101-vive-wand-ep81-report-0x23.hex";
  PROPRIO_REQUIRE_CAPTURE(hid_data(cap));
  const auto reports = reports_of(cap);
  auto p = make("watchman-vive-wand", "");
  pd::ParsedReport out;
  std::size_t with_imu = 0;
  for (const auto& r : reports) {
    ASSERT_EQ(p->parse(r, out), pd::ParseError::none);
    if (out.count == 0) continue;
    ++with_imu;
    ASSERT_EQ(p->parse(r, out), pd::ParseError::none);
    EXPECT_EQ(out.count, 0u);
  }
  EXPECT_GT(with_imu, 0u) << "no report carried IMU samples: nothing was repeated";
  EXPECT_EQ(p->stats().duplicates, with_imu);
}

TEST(Watchman, IndexTrackpadAndStickShareTheMotionEvent) {
  auto p = make("watchman-index-controller", "");
  pd::ParsedReport out;
  // Input flags 0xf3: buttons + motion. Trackpad touched (bit 1), thumb at (+0.5, -0.5).
  ASSERT_EQ(p->parse(one_message(0x0100, {0x20, 0xf3, 0x02, 0x00, 0x40, 0x00, 0xc0}), out), pd::ParseError::none);
  ASSERT_TRUE(out.input.valid);
  EXPECT_NEAR(out.input.axes[4], 0.5f, 1e-4f);
  EXPECT_NEAR(out.input.axes[5], -0.5f, 1e-4f);
  EXPECT_EQ(out.input.axes[0], 0.0f);
  // Released: the (0, 0) after the release still belongs to the trackpad.
  ASSERT_EQ(p->parse(one_message(0x0101, {0x20, 0xf3, 0x00, 0x00, 0x00, 0x00, 0x00}), out), pd::ParseError::none);
  EXPECT_EQ(out.input.axes[4], 0.0f);
  EXPECT_EQ(out.input.buttons & pv::kWatchmanTrackpadTouch, 0u);
  // Then motion alone is the stick: pushed forward.
  ASSERT_EQ(p->parse(one_message(0x0102, {0x20, 0xf2, 0x00, 0x00, 0xff, 0x7f}), out), pd::ParseError::none);
  EXPECT_EQ(out.input.axes[0], 0.0f);
  EXPECT_EQ(out.input.axes[1], 1.0f);
  EXPECT_EQ(out.input.axes[5], 0.0f);
  // Trigger byte and A pressed keep the stick (the state accumulates across messages).
  ASSERT_EQ(p->parse(one_message(0x0103, {0x20, 0xf5, pv::kWatchmanGripOrA, 0x80}), out), pd::ParseError::none);
  EXPECT_EQ(out.input.buttons & 0xffu, pv::kWatchmanGripOrA);
  EXPECT_NEAR(out.input.axes[2], 128.0f / 255.0f, 1e-6f);
  EXPECT_EQ(out.input.axes[1], 1.0f);
  // An IMU-only message carries no input.
  ASSERT_EQ(p->parse(one_message(0x0104, {0x80, 0x00, 0, 0, 0, 0, 0, 0x10, 0, 0, 0, 0, 0, 0}), out),
            pd::ParseError::none);
  EXPECT_EQ(out.count, 1u);
  EXPECT_FALSE(out.input.valid);
}

TEST(Watchman, FactoryAndProtocol) {
  for (const char* name : {"watchman-vive-wand", "watchman-index-controller"}) {
    auto p = make(name, "");
    ASSERT_NE(p, nullptr);
    // Default ranges: the receivers' captured range reply 01 03 02.
    EXPECT_NEAR(watchman(*p).calibration().acc_range_mps2, 8.0 * kG, 1e-4);
    EXPECT_NEAR(watchman(*p).calibration().gyro_range_radps, 2000.0 * std::numbers::pi / 180.0, 1e-4);
    const pd::DeviceProtocol* proto = pd::find_protocol(name);
    ASSERT_NE(proto, nullptr);
    // Three radio commands, then the range and config reads, which stall while the receiver
    // fetches them over the radio: those are background steps, never waited for.
    ASSERT_EQ(proto->startup.size(), 6u);
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_EQ(proto->startup[i].kind, pd::ControlKind::send_feature);
      EXPECT_EQ(proto->startup[i].bytes[0], 0xff);
      EXPECT_FALSE(proto->startup[i].background);
    }
    EXPECT_EQ(proto->startup[0].bytes[1], 0x96);
    EXPECT_EQ(proto->startup[1].bytes[1], 0x87);
    const std::uint8_t reads[] = {0x01, 0x10, 0x11};
    for (std::size_t i = 0; i < 3; ++i) {
      const pd::ControlStep& step = proto->startup[3 + i];
      EXPECT_EQ(step.kind, pd::ControlKind::get_feature);
      EXPECT_EQ(step.bytes[0], reads[i]);
      EXPECT_TRUE(step.background);
    }
  }
}

TEST(WatchmanCaptures, StartupBytesAreTheCapturedOnes) {
  const std::string cap = "valve-index/watchman-28de-2102-index-controller-control.txt";
  PROPRIO_REQUIRE_CAPTURE(hid_data(cap));
  const std::string text = proprio::test::read_text(hid_data(cap));
  for (const auto& step : pd::find_protocol("watchman-index-controller")->startup) {
    if (step.kind != pd::ControlKind::send_feature) {
      // The reads: GET_REPORT(feature) of the same id, as captured.
      char value[8];
      std::snprintf(value, sizeof value, "03%02x", step.bytes[0]);
      EXPECT_NE(text.find(std::string("IN  bmRequestType=a1 bRequest=01 wValue=") + value), std::string::npos) << value;
      continue;
    }
    std::string hex;
    char b[4];
    for (std::uint8_t v : step.bytes) {
      std::snprintf(b, sizeof b, hex.empty() ? "%02x" : " %02x", v);
      hex += b;
    }
    EXPECT_NE(text.find("wValue=03ff wIndex=0000 wLength=" + std::to_string(step.bytes.size()) + " data: " + hex + "\n"),
              std::string::npos)
        << hex;
  }
}

TEST(WatchmanCaptures, ConfigFromChunksAppliesTheImuBias) {
  const std::string chunks = "valve-index/watchman-28de-2102-index-controller-config-0x11-chunks.hex";
  PROPRIO_REQUIRE_CAPTURE(hid_data(chunks));
  pd::ParserConfig cfg;
  for (const auto& r : reports_of(chunks)) cfg.feature_reports.push_back(r);
  std::string error;
  auto p = pd::make_parser("watchman-index-controller", cfg, error);
  ASSERT_NE(p, nullptr) << error;
  // imu.acc_bias z of this controller's config.
  EXPECT_NEAR(watchman(*p).calibration().acc_bias_mps2.z, 0.157144591f, 1e-6f);
}
