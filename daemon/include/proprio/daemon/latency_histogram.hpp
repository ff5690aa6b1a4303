// Per-frame latency (publish done - read time of the newest report in the frame) in a fixed
// histogram: no allocation, one writer (the solver), readers on any thread (the control
// socket). 1 us buckets up to 1 ms, 100 us buckets up to 100 ms, one overflow bucket.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>

namespace proprio::daemon {

class LatencyHistogram {
 public:
  static constexpr std::size_t kFine = 1000;      // [0, 1 ms) in 1 us steps
  static constexpr std::size_t kCoarse = 990;     // [1 ms, 100 ms) in 100 us steps
  static constexpr std::size_t kBuckets = kFine + kCoarse + 1;

  // Writer side (one thread). Negative values count as 0.
  void record(std::int64_t latency_ns) noexcept {
    const std::size_t b = bucket(latency_ns);
    counts_[b].store(counts_[b].load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    total_.store(total_.load(std::memory_order_relaxed) + 1, std::memory_order_release);
  }

  [[nodiscard]] std::uint64_t count() const noexcept { return total_.load(std::memory_order_acquire); }

  // The q-quantile (0 < q <= 1) as the upper edge of its bucket, in ns (conservative);
  // 0 when nothing was recorded. A concurrent record() may or may not be included.
  [[nodiscard]] std::int64_t quantile_ns(double q) const noexcept {
    std::uint64_t n = 0;
    for (const auto& c : counts_) n += c.load(std::memory_order_relaxed);
    if (n == 0) return 0;
    const auto rank = static_cast<std::uint64_t>(q * static_cast<double>(n) + 0.5);
    std::uint64_t seen = 0;
    for (std::size_t b = 0; b < kBuckets; ++b) {
      seen += counts_[b].load(std::memory_order_relaxed);
      if (seen >= (rank == 0 ? 1 : rank)) return upper_edge_ns(b);
    }
    return upper_edge_ns(kBuckets - 1);
  }

  [[nodiscard]] static std::size_t bucket(std::int64_t ns) noexcept {
    if (ns < 0) ns = 0;
    if (ns < 1'000'000) return static_cast<std::size_t>(ns / 1000);
    if (ns < 100'000'000) return kFine + static_cast<std::size_t>((ns - 1'000'000) / 100'000);
    return kBuckets - 1;
  }
  [[nodiscard]] static std::int64_t upper_edge_ns(std::size_t b) noexcept {
    if (b < kFine) return static_cast<std::int64_t>(b + 1) * 1000;
    if (b < kFine + kCoarse) return 1'000'000 + static_cast<std::int64_t>(b - kFine + 1) * 100'000;
    return 100'000'000;  // overflow: "at least 100 ms"
  }

 private:
  std::array<std::atomic<std::uint64_t>, kBuckets> counts_{};
  std::atomic<std::uint64_t> total_{0};
};

}  // namespace proprio::daemon
