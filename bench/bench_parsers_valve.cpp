// Parser cost per report (target <= 100 ns) for the Valve, Joy-Con and Hydra parsers, replaying
// the real captures from shared/data/hid when present (the parser is reset when the capture
// wraps around, once per few hundred reports, so the time includes ring-slot dedupe, unwrapping
// and calibration exactly as on a live stream).
#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include "proprio/drivers/hexfile.hpp"
#include "proprio/drivers/parser_factory.hpp"

namespace {

namespace pd = proprio::drivers;

std::vector<std::vector<std::uint8_t>> load(const char* relative) {
  pd::HexFile f;
  std::string error;
  pd::read_hex_file(std::string(PROPRIO_SHARED_DIR) + "/data/hid/" + relative, f, error);
  std::vector<std::vector<std::uint8_t>> out;
  for (auto& r : f.reports) out.push_back(std::move(r.bytes));
  return out;
}

void replay(benchmark::State& state, const char* device, const char* capture) {
  const auto reports = load(capture);
  if (reports.empty()) {
    state.SkipWithError("capture not found (shared data absent)");
    return;
  }
  std::string error;
  auto parser = pd::make_parser(device, {}, error);
  if (!parser) {
    state.SkipWithError(error.c_str());
    return;
  }
  pd::ParsedReport out;
  std::size_t i = 0;
  std::size_t samples = 0;
  for (auto _ : state) {
    if (i == reports.size()) {
      i = 0;
      parser->reset();
    }
    benchmark::DoNotOptimize(parser->parse(reports[i++], out));
    samples += out.count;
    benchmark::DoNotOptimize(out);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["samples_per_report"] =
      benchmark::Counter(static_cast<double>(samples) / static_cast<double>(state.iterations()));
}

void BM_ParseReport_ViveHmd(benchmark::State& s) {
  replay(s, "vive-hmd", "valve-vive/vive-hmd-28de-2000-ep81-report-0x20-imu.hex");
}
void BM_ParseReport_IndexHmd(benchmark::State& s) {
  replay(s, "index-hmd", "valve-index/index-hmd-28de-2300-ep81-report-0x20-imu-moving.hex");
}
void BM_ParseReport_IndexController(benchmark::State& s) {
  replay(s, "index-controller", "valve-index/index-controller-wired-28de-2300-ep81-report-0x20-imu.hex");
}
void BM_ParseReport_WatchmanIndexController(benchmark::State& s) {
  replay(s, "watchman-index-controller",
         "valve-index/watchman-28de-2102-index-controller-buttons-ep81-report-0x23-mid.hex");
}
void BM_ParseReport_WatchmanViveWand(benchmark::State& s) {
  replay(s, "watchman-vive-wand", "valve-vive/watchman-28de-2101-vive-wand-ep81-report-0x24.hex");
}
void BM_ParseReport_JoyconLeft(benchmark::State& s) {
  replay(s, "joycon-left", "nintendo-joycon/left-uart-input-0x30-imu.hex");
}
void BM_ParseReport_JoyconRight(benchmark::State& s) {
  replay(s, "joycon-right", "nintendo-joycon/left-uart-input-0x30-imu.hex");
}

// No real Hydra capture exists: a report built from the documented layout, seq advancing.
void BM_ParseReport_Hydra(benchmark::State& state) {
  std::string error;
  auto parser = pd::make_parser("hydra", {}, error);
  std::vector<std::uint8_t> report(52, 0);
  report[8 + 6] = 0xff;  // w = 0x7fff: a valid orientation
  report[8 + 7] = 0x7f;
  pd::ParsedReport out;
  for (auto _ : state) {
    ++report[7];
    benchmark::DoNotOptimize(parser->parse(report, out));
    benchmark::DoNotOptimize(out);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

}  // namespace

BENCHMARK(BM_ParseReport_ViveHmd);
BENCHMARK(BM_ParseReport_IndexHmd);
BENCHMARK(BM_ParseReport_IndexController);
BENCHMARK(BM_ParseReport_WatchmanIndexController);
BENCHMARK(BM_ParseReport_WatchmanViveWand);
BENCHMARK(BM_ParseReport_JoyconLeft);
BENCHMARK(BM_ParseReport_JoyconRight);
BENCHMARK(BM_ParseReport_Hydra);
