// The one clock used inside proprio: CLOCK_MONOTONIC in integer nanoseconds.
#pragma once

#include <cstdint>
#include <ctime>

namespace proprio {

[[nodiscard]] inline std::int64_t monotonic_now_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

inline constexpr std::int64_t kNsPerSecond = 1'000'000'000;
inline constexpr std::int64_t kNsPerMs = 1'000'000;

[[nodiscard]] constexpr double ns_to_s(std::int64_t ns) noexcept {
  return static_cast<double>(ns) * 1e-9;
}
[[nodiscard]] constexpr std::int64_t s_to_ns(double s) noexcept {
  return static_cast<std::int64_t>(s * 1e9);
}

}  // namespace proprio
