// Fusion cost per sample: our filter (9D and 6D) next to our Madgwick in the same process.
// Input: BROAD trial 07 (fast rotation) when ../shared is present, else a synthetic tumble;
// both are replayed from memory so only the filter is timed.
#include <cmath>
#include <ctime>
#include <type_traits>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "proprio/fusion/broad_csv.hpp"
#include "proprio/fusion/imu_filter.hpp"
#include "proprio/fusion/madgwick.hpp"

namespace {

using proprio::drivers::ImuSample;

const std::vector<ImuSample>& samples() {
  static const std::vector<ImuSample> data = [] {
    proprio::fusion::BroadTrial trial;
    std::string error;
    const std::string path =
        std::string(PROPRIO_SHARED_DIR) + "/data/imu/broad/07_undisturbed_fast_rotation_B.csv.gz";
    if (proprio::fusion::read_broad_csv(path, &trial, &error)) return trial.samples;
    std::vector<ImuSample> synth(50000);
    for (std::size_t i = 0; i < synth.size(); ++i) {
      const float t = static_cast<float>(i) * 0.0035f;
      ImuSample& s = synth[i];
      s.t_ns = static_cast<std::int64_t>(i) * 3'500'000;
      s.gyr_radps = {3.0f * std::sin(t), 2.0f * std::cos(1.3f * t), 1.0f};
      s.acc_mps2 = {9.81f * std::sin(0.2f * t), 0.5f, 9.81f * std::cos(0.2f * t)};
      s.mag_uT = {15.0f, 10.0f, -40.0f};
      s.has_mag = true;
    }
    return synth;
  }();
  return data;
}

// Thread CPU time, so other processes on a shared machine do not inflate the figure.
double thread_cpu_ns() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e9 + static_cast<double>(ts.tv_nsec);
}

template <typename Filter, typename Read>
double run_ns_per_sample(Filter& f, bool use_mag, Read read) {
  const auto& in = samples();
  const double t0 = thread_cpu_ns();
  for (const auto& s : in) {
    if constexpr (std::is_same_v<Filter, proprio::fusion::Madgwick>) {
      f.update(s, use_mag);
    } else {
      f.update(s);
    }
    benchmark::DoNotOptimize(read(f));
  }
  return (thread_cpu_ns() - t0) / static_cast<double>(in.size());
}

void BM_ImuFilter9D(benchmark::State& state) {
  for (auto _ : state) {
    proprio::fusion::ImuFilter f;
    for (const auto& s : samples()) {
      f.update(s);
      benchmark::DoNotOptimize(f.quat_9d());
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(samples().size()));
}
BENCHMARK(BM_ImuFilter9D)->Unit(benchmark::kMillisecond);

void BM_ImuFilter6D(benchmark::State& state) {
  for (auto _ : state) {
    proprio::fusion::ImuFilter f;
    f.set_use_mag(false);
    for (const auto& s : samples()) {
      f.update(s);
      benchmark::DoNotOptimize(f.quat_6d());
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(samples().size()));
}
BENCHMARK(BM_ImuFilter6D)->Unit(benchmark::kMillisecond);

void BM_Madgwick9D(benchmark::State& state) {
  for (auto _ : state) {
    proprio::fusion::Madgwick m;
    for (const auto& s : samples()) {
      m.update(s, true);
      benchmark::DoNotOptimize(m.quat());
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(samples().size()));
}
BENCHMARK(BM_Madgwick9D)->Unit(benchmark::kMillisecond);

// Both filters alternately in one loop: ns per 9D update for each (minimum over the runs,
// the least disturbed by other processes) and their ratio.
void BM_FusionVsMadgwick9D(benchmark::State& state) {
  double ours = 1e30;
  double madgwick = 1e30;
  for (auto _ : state) {
    proprio::fusion::ImuFilter f;
    proprio::fusion::Madgwick m;
    ours = std::fmin(ours, run_ns_per_sample(f, true, [](const auto& x) { return x.quat_9d(); }));
    madgwick = std::fmin(madgwick, run_ns_per_sample(m, true, [](const auto& x) { return x.quat(); }));
  }
  state.counters["ours_ns"] = ours;
  state.counters["madgwick_ns"] = madgwick;
  state.counters["ratio"] = ours / madgwick;
}
BENCHMARK(BM_FusionVsMadgwick9D)->Unit(benchmark::kMillisecond)->Iterations(10);

}  // namespace
