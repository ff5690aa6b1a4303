#include "proprio_test/ring.hpp"

#include <chrono>
#include <cmath>
#include <thread>

#include "proprio_test/process.hpp"

namespace proprio::test {

proprio_shm_reader* open_ring(const std::string& name, double seconds, bool need_frame) {
  const std::int64_t deadline = now_ns() + static_cast<std::int64_t>(seconds * 1e9);
  proprio_shm_reader* r = nullptr;
  while (r == nullptr && now_ns() < deadline) {
    if (proprio_shm_open(name.c_str(), &r, nullptr, 0) != PROPRIO_SHM_OK) {
      r = nullptr;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  if (r == nullptr || !need_frame) return r;
  proprio_shm_frame f{};
  const bool framed = wait_until([&] { return proprio_shm_read_latest(r, &f) == PROPRIO_SHM_OK; },
                                 static_cast<double>(deadline - now_ns()) * 1e-9);
  if (framed) return r;
  proprio_shm_close(r);
  return nullptr;
}

std::uint32_t publish_rate_hz(const proprio_shm_reader* reader) {
  return __atomic_load_n(&proprio_shm_header_of(reader)->publish_rate_hz, __ATOMIC_ACQUIRE);
}

void skip_to_newest(proprio_shm_reader* reader) {
  proprio_shm_frame f{};
  while (proprio_shm_read_next(reader, &f, nullptr) == PROPRIO_SHM_OK) {
  }
}

bool next_frame_where(proprio_shm_reader* reader, const std::function<bool(const proprio_shm_frame&)>& pred,
                      double seconds, proprio_shm_frame& out, std::uint64_t* lost) {
  const std::int64_t deadline = now_ns() + static_cast<std::int64_t>(seconds * 1e9);
  while (now_ns() < deadline) {
    std::uint64_t skipped = 0;
    const proprio_shm_status st = proprio_shm_read_next(reader, &out, &skipped);
    if (lost != nullptr) *lost += skipped;
    if (st == PROPRIO_SHM_OK) {
      if (pred(out)) return true;
    } else {
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
  }
  return false;
}

bool FrameTrace::in_order() const {
  for (std::size_t i = 1; i < numbers.size(); ++i) {
    if (numbers[i] <= numbers[i - 1] || publish_ns[i] <= publish_ns[i - 1]) return false;
  }
  return true;
}

double FrameTrace::span_s() const {
  return publish_ns.size() < 2 ? 0.0 : static_cast<double>(publish_ns.back() - publish_ns.front()) * 1e-9;
}

std::uint64_t FrameTrace::published() const { return numbers.size() < 2 ? 0 : numbers.back() - numbers.front(); }

FrameTrace trace_frames(proprio_shm_reader* reader, double writer_seconds, double deadline_s) {
  FrameTrace t;
  skip_to_newest(reader);
  const std::int64_t deadline = now_ns() + static_cast<std::int64_t>(deadline_s * 1e9);
  proprio_shm_frame f{};
  while (now_ns() < deadline && t.span_s() < writer_seconds) {
    std::uint64_t skipped = 0;
    const proprio_shm_status st = proprio_shm_read_next(reader, &f, &skipped);
    t.lost += skipped;
    if (st == PROPRIO_SHM_OK) {
      t.numbers.push_back(f.frame_number);
      t.publish_ns.push_back(f.publish_time_ns);
    } else {
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
  }
  return t;
}

std::uint64_t grid_max_frames(double rate_hz, double span_s) {
  // span * rate grid points, one more for the window, 11 for the catch-up, and a few for a
  // ring that lands just before its window opens.
  return static_cast<std::uint64_t>(std::floor(span_s * rate_hz)) + 16;
}

}  // namespace proprio::test
