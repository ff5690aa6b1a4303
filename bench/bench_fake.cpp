// Cost of the fake devices, to know how far faster than real time a fake rig can run:
// one encoded report per iteration (including IMU synthesis), and one motion sample.
#include <benchmark/benchmark.h>

#include <string>

#include "proprio/drivers/fake/bvh_motion.hpp"
#include "proprio/drivers/fake/device_streams.hpp"
#include "proprio/drivers/fake/scenarios.hpp"

using namespace proprio::drivers::fake;

namespace {

void BM_FakeIndexHmdReport(benchmark::State& state) {
  std::string error;
  auto motion = make_scenario("demo", 1.75f, error);
  IndexReportSource src(*motion, BodyPart::head, index_hmd_model(), IndexStreamConfig{}, StreamOptions{});
  FakeReport r;
  for (auto _ : state) {
    if (!src.next(r)) state.SkipWithError("motion ended");
    benchmark::DoNotOptimize(r.bytes);
  }
  state.SetLabel("2.5 samples per report");
}
BENCHMARK(BM_FakeIndexHmdReport);

void BM_FakePsMoveReport(benchmark::State& state) {
  std::string error;
  auto motion = make_scenario("demo", 1.75f, error);
  PsMoveReportSource src(*motion, BodyPart::left_hand, psmove_zcm1_model(), StreamOptions{});
  FakeReport r;
  for (auto _ : state) {
    if (!src.next(r)) state.SkipWithError("motion ended");
    benchmark::DoNotOptimize(r.bytes);
  }
  state.SetLabel("2 samples + mag per report");
}
BENCHMARK(BM_FakePsMoveReport);

void BM_ScenarioSample(benchmark::State& state) {
  std::string error;
  auto motion = make_scenario("demo", 1.75f, error);
  BodyTruth t;
  std::int64_t at = 0;
  for (auto _ : state) {
    motion->sample(at, t);
    at += 1'000'000;
    benchmark::DoNotOptimize(t);
  }
}
BENCHMARK(BM_ScenarioSample);

void BM_BvhSample(benchmark::State& state) {
  std::string error;
  auto motion = BvhMotionSource::load(std::string(PROPRIO_SHARED_DIR) + "/data/mocap/cmu_002_06.bvh", error);
  if (!motion) {
    state.SkipWithError(("shared mocap data missing: " + error).c_str());
    return;
  }
  BodyTruth t;
  std::int64_t at = 0;
  for (auto _ : state) {
    motion->sample(at, t);
    at = (at + 1'000'000) % motion->duration_ns();
    benchmark::DoNotOptimize(t);
  }
}
BENCHMARK(BM_BvhSample);

}  // namespace
