// Body solver cost per frame, next to the naive reference placement in the same run.
// Input: 10 s of synthetic 90 Hz motion (walk, crouch, reach) precomputed, so the loop
// measures only the solve.
#include <cmath>
#include <vector>

#include <benchmark/benchmark.h>

#include "proprio/ik/body_solver.hpp"
#include "proprio/ik/naive_placement.hpp"

namespace {

using namespace proprio::ik;

std::vector<BodyInput> SyntheticMotion() {
  std::vector<BodyInput> frames;
  const int n = 900;
  frames.reserve(n);
  for (int f = 0; f < n; ++f) {
    const float t = static_cast<float>(f) / 90.0f;
    BodyInput in;
    in.t_ns = 1'000'000'000 + static_cast<std::int64_t>(f) * 11'111'111;
    glm::vec3 head{0.02f * std::sin(6.0f * t), 1.60f, t < 4.0f ? -0.8f * t : -3.2f};
    if (t > 5.0f && t < 8.0f) head.y -= 0.5f * std::sin(3.14159f * (t - 5.0f) / 3.0f);
    const glm::quat q_head = glm::angleAxis(0.4f * std::sin(0.7f * t), glm::vec3(0, 1, 0));
    in.head = {{head, q_head}, true, false};
    const glm::vec3 reach{0.1f * std::sin(2.0f * t), 0.2f * std::sin(1.3f * t), -0.3f * std::fabs(std::sin(t))};
    in.left_hand = {{head + glm::vec3(-0.25f, -0.6f, -0.1f) + reach, glm::quat(1, 0, 0, 0)}, true, false};
    in.right_hand = {{head + glm::vec3(0.25f, -0.6f, -0.1f) - reach, glm::quat(1, 0, 0, 0)}, true, false};
    frames.push_back(in);
  }
  return frames;
}

void BM_BodySolver(benchmark::State& state) {
  const auto frames = SyntheticMotion();
  BodySolver solver;
  BodyOutput out;
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(solver.Run(frames[i], out));
    benchmark::ClobberMemory();
    if (++i == frames.size()) i = 0;  // wraps: the solver sees a time jump and copes
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_BodySolver);

void BM_NaivePlacement(benchmark::State& state) {
  const auto frames = SyntheticMotion();
  const BodyDimensions body = MakeBodyDimensions(1.75f, 1.4f);
  BodyOutput out;
  std::size_t i = 0;
  for (auto _ : state) {
    NaivePlacementJob job{&frames[i], &body, glm::vec3(0.0f, -0.09f, 0.08f), &out};
    benchmark::DoNotOptimize(job.Run());
    benchmark::ClobberMemory();
    if (++i == frames.size()) i = 0;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_NaivePlacement);

}  // namespace
