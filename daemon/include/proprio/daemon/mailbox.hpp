// A single-writer, multi-reader "latest value" box: the bounded lock-free hand-off between
// a device thread and the solver thread. The writer never waits; a reader retries only while
// a write is in flight (a seqlock with word-wise atomic copies, so it is data-race free).
#pragma once

#include <atomic>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace proprio::daemon {

template <typename T>
class Mailbox {
  static_assert(std::is_trivially_copyable_v<T>);
  static constexpr std::size_t kWords = (sizeof(T) + 7) / 8;

 public:
  // Writer side (one thread only).
  void store(const T& value) noexcept {
    std::uint64_t words[kWords] = {};
    std::memcpy(words, &value, sizeof(T));
    const std::uint64_t s = seq_.load(std::memory_order_relaxed);
    seq_.store(s + 1, std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_release);
    for (std::size_t i = 0; i < kWords; ++i) data_[i].store(words[i], std::memory_order_relaxed);
    seq_.store(s + 2, std::memory_order_release);
  }

  // Reader side: false until the first store. Bounded retries, so never blocks for long.
  bool load(T& out) const noexcept {
    for (int attempt = 0; attempt < 1000; ++attempt) {
      const std::uint64_t s0 = seq_.load(std::memory_order_acquire);
      if (s0 == 0) return false;
      if (s0 & 1u) continue;
      std::uint64_t words[kWords];
      for (std::size_t i = 0; i < kWords; ++i) words[i] = data_[i].load(std::memory_order_relaxed);
      std::atomic_thread_fence(std::memory_order_acquire);
      if (seq_.load(std::memory_order_relaxed) == s0) {
        std::memcpy(&out, words, sizeof(T));
        return true;
      }
    }
    return false;
  }

  // Stores since start (even = stable); lets a reader tell whether anything new arrived.
  [[nodiscard]] std::uint64_t version() const noexcept { return seq_.load(std::memory_order_acquire) / 2; }

 private:
  alignas(64) std::atomic<std::uint64_t> seq_{0};
  alignas(64) std::atomic<std::uint64_t> data_[kWords]{};
};

}  // namespace proprio::daemon
