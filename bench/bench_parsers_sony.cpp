// Parser cost per report for every Sony device (target: <= 100 ns per report).
// Each case cycles through 64 reports built from the documented layouts whose counters
// close exactly on their wrap, so every report is a new sample and the parser never resets.
#include <benchmark/benchmark.h>

#include <array>
#include <cstdint>
#include <vector>

#include "proprio/drivers/sony/ds4_parser.hpp"
#include "proprio/drivers/sony/dualsense_parser.hpp"
#include "proprio/drivers/sony/psmove_encoder.hpp"
#include "proprio/drivers/sony/psmove_parser.hpp"
#include "proprio/drivers/sony/psvr_parser.hpp"
#include "proprio/drivers/sony/sony_crc.hpp"

namespace {

using namespace proprio::drivers;
using namespace proprio::drivers::sony;

constexpr std::size_t kReports = 64;
using Reports = std::vector<std::vector<std::uint8_t>>;

void put16(std::vector<std::uint8_t>& r, std::size_t at, std::uint32_t v) {
  r[at] = static_cast<std::uint8_t>(v & 0xFF);
  r[at + 1] = static_cast<std::uint8_t>((v >> 8) & 0xFF);
}
void put32(std::vector<std::uint8_t>& r, std::size_t at, std::uint32_t v) {
  put16(r, at, v & 0xFFFF);
  put16(r, at + 2, v >> 16);
}

Reports ds4_reports(bool bt) {
  Reports out;
  for (std::size_t i = 0; i < kReports; ++i) {
    std::vector<std::uint8_t> r(bt ? ds4::kBtReportSize : ds4::kUsbReportSize, 0);
    r[0] = bt ? ds4::kBtReportId : ds4::kUsbReportId;
    const std::size_t c = bt ? ds4::kBtCommonOffset : ds4::kUsbCommonOffset;
    r[c + 6] = static_cast<std::uint8_t>(i << 2);
    put16(r, c + ds4::kTimestamp, static_cast<std::uint32_t>(i * 1024));
    for (std::size_t k = 0; k < 6; ++k) put16(r, c + ds4::kGyro + 2 * k, static_cast<std::uint32_t>(100 * i + k));
    if (bt) crc32_store(kCrcSeedInput, r);
    out.push_back(r);
  }
  return out;
}

Reports dualsense_reports(bool bt) {
  Reports out;
  for (std::size_t i = 0; i < kReports; ++i) {
    std::vector<std::uint8_t> r(bt ? dualsense::kBtReportSize : dualsense::kUsbReportSize, 0);
    r[0] = bt ? dualsense::kBtReportId : dualsense::kUsbReportId;
    const std::size_t c = bt ? dualsense::kBtCommonOffset : dualsense::kUsbCommonOffset;
    r[c + dualsense::kSeq] = static_cast<std::uint8_t>(i * 4);
    put32(r, c + dualsense::kTimestamp, static_cast<std::uint32_t>(i << 26));
    for (std::size_t k = 0; k < 6; ++k) put16(r, c + dualsense::kGyro + 2 * k, static_cast<std::uint32_t>(100 * i + k));
    if (bt) crc32_store(kCrcSeedInput, r);
    out.push_back(r);
  }
  return out;
}

Reports psmove_zcm1_reports() {
  Reports out;
  for (std::size_t i = 0; i < kReports; ++i) {
    std::vector<std::uint8_t> r(psmove::kInputReportSize, 0);
    PsMoveZcm1EncodeJob job;
    job.seq = static_cast<std::uint8_t>(i);
    job.samples[0].acc_mps2 = {0.1f * static_cast<float>(i), 9.8f, 0.0f};
    job.samples[1].t_ns = static_cast<std::int64_t>(i) * 1024 * 1000;
    job.samples[1].mag_uT = {20.0f, -30.0f, 40.0f};
    job.output = r;
    job.Run();
    out.push_back(r);
  }
  return out;
}

Reports psmove_zcm2_reports() {
  Reports out;
  for (std::size_t i = 0; i < kReports; ++i) {
    std::vector<std::uint8_t> r(psmove::kInputReportSize, 0);
    r[0] = psmove::kInputReportId;
    r[4] = static_cast<std::uint8_t>(i & 0x0F);
    const auto ts = static_cast<std::uint32_t>(i * 1024);
    r[psmove::kZcm2TimestampLow] = static_cast<std::uint8_t>(ts & 0xFF);
    r[psmove::kZcm2TimestampHigh] = static_cast<std::uint8_t>(ts >> 8);
    put16(r, psmove::kAccel1, 4096);
    out.push_back(r);
  }
  return out;
}

Reports psvr_reports() {
  Reports out;
  for (std::size_t i = 0; i < kReports; ++i) {
    std::vector<std::uint8_t> r(psvr::kSensorReportSize, 0);
    put32(r, psvr::kSample0, static_cast<std::uint32_t>(i << 18));  // 64 reports close the 24-bit wrap
    put32(r, psvr::kSample1, static_cast<std::uint32_t>((i << 18) + 500));
    put16(r, psvr::kSample0 + psvr::kSampleAccel, 16384);
    r[psvr::kSeq] = static_cast<std::uint8_t>(i * 4);
    out.push_back(r);
  }
  return out;
}

template <typename Parser>
void run(benchmark::State& state, Parser& parser, const Reports& reports) {
  ParsedReport out;
  std::size_t i = 0;
  for (auto _ : state) {
    const ParseError e = parser.parse(reports[i], out);
    benchmark::DoNotOptimize(e);
    benchmark::DoNotOptimize(out);
    i = (i + 1) % reports.size();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  if (parser.stats().rejected != 0 || parser.stats().duplicates != 0) state.SkipWithError("reports were not all new samples");
}

void BM_SonyParse_Ds4Usb(benchmark::State& state) {
  Ds4Parser p(SonyBus::usb);
  run(state, p, ds4_reports(false));
}
void BM_SonyParse_Ds4Bt(benchmark::State& state) {
  Ds4Parser p(SonyBus::bluetooth);
  run(state, p, ds4_reports(true));
}
void BM_SonyParse_DualSenseUsb(benchmark::State& state) {
  DualSenseParser p(SonyBus::usb);
  run(state, p, dualsense_reports(false));
}
void BM_SonyParse_DualSenseBt(benchmark::State& state) {
  DualSenseParser p(SonyBus::bluetooth);
  run(state, p, dualsense_reports(true));
}
void BM_SonyParse_PsMoveZcm1(benchmark::State& state) {
  PsMoveParser p(PsMoveModel::zcm1);
  run(state, p, psmove_zcm1_reports());
}
void BM_SonyParse_PsMoveZcm2(benchmark::State& state) {
  PsMoveParser p(PsMoveModel::zcm2);
  run(state, p, psmove_zcm2_reports());
}
void BM_SonyParse_Psvr(benchmark::State& state) {
  PsvrParser p;
  run(state, p, psvr_reports());
}
void BM_SonyEncode_PsMoveZcm1(benchmark::State& state) {
  std::array<std::uint8_t, 49> bytes{};
  PsMoveZcm1EncodeJob job;
  job.samples[0].acc_mps2 = {0.5f, 9.8f, -0.2f};
  job.samples[1].gyr_radps = {0.1f, -0.2f, 0.3f};
  job.output = bytes;
  std::int64_t t = 0;
  for (auto _ : state) {
    job.samples[1].t_ns = t += 11'363'636;
    benchmark::DoNotOptimize(job.Run());
    benchmark::DoNotOptimize(bytes);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

}  // namespace

BENCHMARK(BM_SonyParse_Ds4Usb);
BENCHMARK(BM_SonyParse_Ds4Bt);
BENCHMARK(BM_SonyParse_DualSenseUsb);
BENCHMARK(BM_SonyParse_DualSenseBt);
BENCHMARK(BM_SonyParse_PsMoveZcm1);
BENCHMARK(BM_SonyParse_PsMoveZcm2);
BENCHMARK(BM_SonyParse_Psvr);
BENCHMARK(BM_SonyEncode_PsMoveZcm1);
