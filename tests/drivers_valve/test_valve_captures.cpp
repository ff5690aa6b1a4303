// The Valve parsers against the real usbmon captures (libsurvive-extras-data, see
// shared/data/hid/README.md), checked with oracles that do not come from our decoder:
// gravity ~1 g at rest, tick deltas ~ the measured sample period, monotonic time across
// the u32 tick wrap, and the set of distinct (seq, ticks) pairs in the raw bytes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdint>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>

#include "capture.hpp"
#include "proprio/drivers/hexfile.hpp"
#include "proprio/drivers/parser_factory.hpp"
#include "proprio/drivers/unwrap.hpp"

namespace pd = proprio::drivers;
using proprio::test::hid_data;
using proprio::test::median;

namespace {

struct Decoded {
  std::vector<pd::ImuSample> samples;
  pd::ParseStats stats;
  std::size_t reports = 0;
  std::set<std::pair<std::uint8_t, std::uint32_t>> distinct_after_first;  // oracle from raw bytes
};

std::uint32_t raw_ticks(const std::vector<std::uint8_t>& r, std::size_t slot) {
  const std::size_t o = 1 + slot * 17 + 12;
  return static_cast<std::uint32_t>(r[o]) | (static_cast<std::uint32_t>(r[o + 1]) << 8) |
         (static_cast<std::uint32_t>(r[o + 2]) << 16) | (static_cast<std::uint32_t>(r[o + 3]) << 24);
}

Decoded decode(const std::string& device, const std::string& capture, const std::string& config) {
  Decoded d;
  pd::ParserConfig cfg;
  cfg.config_json = proprio::test::read_text(hid_data(config));
  std::string error;
  auto parser = pd::make_parser(device, cfg, error);
  EXPECT_NE(parser, nullptr) << error;
  if (!parser) return d;
  pd::HexFile file;
  EXPECT_TRUE(pd::read_hex_file(hid_data(capture).string(), file, error)) << error;
  EXPECT_TRUE(file.errors.empty());
  pd::ParsedReport out;
  for (std::size_t n = 0; n < file.reports.size(); ++n) {
    const auto& r = file.reports[n].bytes;
    EXPECT_EQ(parser->parse(r, out), pd::ParseError::none) << "line " << file.reports[n].line;
    for (std::size_t i = 0; i < out.count; ++i) d.samples.push_back(out.samples[i]);
    if (n > 0) {
      for (std::size_t s = 0; s < 3; ++s) d.distinct_after_first.insert({r[1 + s * 17 + 16], raw_ticks(r, s)});
    }
  }
  d.reports = file.reports.size();
  d.stats = parser->stats();
  return d;
}

constexpr double kG = 9.80665;

void expect_stream_invariants(const Decoded& d, double period_ms, double period_tol_ms) {
  ASSERT_GT(d.samples.size(), d.reports) << "ring slots should give more unique samples than reports";
  // Every distinct (seq, ticks) pair after the stale first report appears exactly once.
  EXPECT_EQ(d.samples.size(), d.distinct_after_first.size());
  std::vector<double> dt_ms;
  for (std::size_t i = 1; i < d.samples.size(); ++i) {
    ASSERT_GT(d.samples[i].t_ns, d.samples[i - 1].t_ns) << "time must increase, sample " << i;
    ASSERT_GT(d.samples[i].seq, d.samples[i - 1].seq);
    dt_ms.push_back(static_cast<double>(d.samples[i].t_ns - d.samples[i - 1].t_ns) * 1e-6);
  }
  EXPECT_NEAR(median(dt_ms), period_ms, period_tol_ms);
  // Sequence gaps and time gaps agree: each lost sample is one missing period. One exception
  // is real: the Vive capture pauses 120 ms between consecutive sequence numbers 81 -> 82
  // (ticks 1789302516 -> 1795108511), so a single outlier is allowed.
  std::uint64_t seq_gaps = 0;
  std::size_t outliers = 0;
  for (std::size_t i = 1; i < d.samples.size(); ++i) {
    const std::uint64_t step = d.samples[i].seq - d.samples[i - 1].seq;
    seq_gaps += step - 1;
    const double dt = static_cast<double>(d.samples[i].t_ns - d.samples[i - 1].t_ns) * 1e-6;
    if (std::abs(dt / static_cast<double>(step) - period_ms) > 0.05 * period_ms) {
      ++outliers;
      std::printf("  note: sample %zu: %.3f ms for %llu sequence step(s)\n", i, dt,
                  static_cast<unsigned long long>(step));
    }
  }
  EXPECT_LE(outliers, 1u);
  EXPECT_EQ(seq_gaps, d.stats.lost);
  EXPECT_EQ(d.stats.samples, d.samples.size());
  EXPECT_EQ(d.stats.rejected, 0u);
}

std::vector<double> acc_norms(const Decoded& d) {
  std::vector<double> v;
  for (const auto& s : d.samples) v.push_back(glm::length(glm::dvec3(s.acc_mps2)));
  return v;
}

}  // namespace

TEST(ValveCaptures, ViveHmdAtRest) {
  const std::string cap = "valve-vive/vive-hmd-28de-2000-ep81-report-0x20-imu.hex";
  PROPRIO_REQUIRE_CAPTURE(hid_data(cap));
  const Decoded d = decode("vive-hmd", cap, "valve-vive/vive-hmd-28de-2000-config.json");
  expect_stream_invariants(d, 1.000, 0.01);  // README: median delta 47983 ticks
  EXPECT_NEAR(median(acc_norms(d)), kG, 0.03 * kG);
  EXPECT_GE(d.stats.lost, 10u);  // README: the window jumps seq 172 -> 183
  EXPECT_EQ(d.stats.stale, 3u);  // first report always dropped
  // At rest the bias-corrected gyro reads near zero (well under 1 deg/s).
  std::vector<double> gyr;
  for (const auto& s : d.samples) gyr.push_back(glm::length(glm::dvec3(s.gyr_radps)));
  EXPECT_LT(median(gyr), 0.0175);
}

TEST(ValveCaptures, IndexHmdStaleFirstReportAndWrap) {
  const std::string cap = "valve-index/index-hmd-28de-2300-ep81-report-0x20-imu.hex";
  PROPRIO_REQUIRE_CAPTURE(hid_data(cap));
  const Decoded d = decode("index-hmd", cap, "valve-index/index-hmd-28de-2300-config.json");
  expect_stream_invariants(d, 1.000, 0.01);
  EXPECT_NEAR(median(acc_norms(d)), kG, 0.03 * kG);
  EXPECT_EQ(d.stats.stale, 3u);
  // The stale report is ~18 s away from the stream: no emitted gap may be that large.
  for (std::size_t i = 1; i < d.samples.size(); ++i) {
    EXPECT_LT(d.samples[i].t_ns - d.samples[i - 1].t_ns, 1'000'000'000) << "sample " << i;
  }
  // This window crosses the u32 tick wrap, so unwrapped ticks pass 2^32.
  EXPECT_LT(d.samples.front().t_ns, pd::ticks_to_ns(std::int64_t{1} << 32, pd::TickPeriod::from_hz(48'000'000)));
  EXPECT_GT(d.samples.back().t_ns, pd::ticks_to_ns(std::int64_t{1} << 32, pd::TickPeriod::from_hz(48'000'000)));
}

TEST(ValveCaptures, IndexHmdTickRollover) {
  const std::string cap = "valve-index/index-hmd-28de-2300-ep81-report-0x20-imu-tick-rollover.hex";
  PROPRIO_REQUIRE_CAPTURE(hid_data(cap));
  const Decoded d = decode("index-hmd", cap, "valve-index/index-hmd-28de-2300-config.json");
  expect_stream_invariants(d, 1.000, 0.01);
  // Find the wrap in the emitted time: the sample whose unwrapped ticks first pass 2^32.
  const std::int64_t wrap_ns = pd::ticks_to_ns(std::int64_t{1} << 32, pd::TickPeriod::from_hz(48'000'000));
  std::size_t first_after = 0;
  for (std::size_t i = 0; i < d.samples.size(); ++i) {
    if (d.samples[i].t_ns >= wrap_ns) {
      first_after = i;
      break;
    }
  }
  ASSERT_GT(first_after, 0u) << "the window should cross the u32 tick wrap";
  const auto step = d.samples[first_after].seq - d.samples[first_after - 1].seq;
  const double dt_ms = static_cast<double>(d.samples[first_after].t_ns - d.samples[first_after - 1].t_ns) * 1e-6;
  EXPECT_NEAR(dt_ms / static_cast<double>(step), 1.0, 0.01);
}

TEST(ValveCaptures, IndexHmdMoving) {
  const std::string cap = "valve-index/index-hmd-28de-2300-ep81-report-0x20-imu-moving.hex";
  PROPRIO_REQUIRE_CAPTURE(hid_data(cap));
  const Decoded d = decode("index-hmd", cap, "valve-index/index-hmd-28de-2300-config.json");
  expect_stream_invariants(d, 1.000, 0.01);
  const auto norms = acc_norms(d);
  EXPECT_NEAR(median(norms), kG, 0.03 * kG);
  // README: raw |acc| 8101..8263 at 8192 LSB/g, i.e. within ~1.5 % of 1 g even while moving.
  for (double n : norms) EXPECT_NEAR(n, kG, 0.04 * kG);
  // Small head motion: the gyro must show it (README: raw |gyro| up to 377 = 5.8 deg/s).
  double max_gyr = 0.0;
  for (const auto& s : d.samples) max_gyr = std::max(max_gyr, static_cast<double>(glm::length(s.gyr_radps)));
  EXPECT_GT(max_gyr, 0.05);
}

TEST(ValveCaptures, IndexControllerWired) {
  const std::string cap = "valve-index/index-controller-wired-28de-2300-ep81-report-0x20-imu.hex";
  PROPRIO_REQUIRE_CAPTURE(hid_data(cap));
  const Decoded d = decode("index-controller", cap, "valve-index/index-controller-wired-28de-2300-config.json");
  // README: 192772..192773 ticks = 4.016 ms.
  expect_stream_invariants(d, 192'772.5 / 48'000.0, 0.005);
  EXPECT_NEAR(median(acc_norms(d)), kG, 0.03 * kG);
  EXPECT_EQ(d.stats.stale, 3u);
}
