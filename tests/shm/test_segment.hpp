// Helpers for the shm tests: unique segment names, a pattern payload that makes any torn
// copy visible, and running code in a child process.
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "proprio/daemon/shm_writer.hpp"
#include "proprio/shm.h"
#include "proprio_test/process.hpp"  // now_ns

namespace proprio::test {

// A name no other test (or parallel ctest job) uses; removes leftovers on destruction.
class SegmentName {
 public:
  SegmentName();
  ~SegmentName();
  [[nodiscard]] const std::string& str() const { return name_; }
  [[nodiscard]] const char* c_str() const { return name_.c_str(); }

 private:
  std::string name_;
};

// Fills every 8-byte word of the frame after frame_number with a value derived from
// (tag, word index), and frame_number-independent word 1 = tag, so readers can check it.
void fill_pattern(proprio_shm_frame& frame, std::uint64_t tag) noexcept;
// True when every word matches the pattern of the tag stored in word 1.
[[nodiscard]] bool check_pattern(const proprio_shm_frame& frame) noexcept;
[[nodiscard]] std::uint64_t pattern_tag(const proprio_shm_frame& frame) noexcept;

// Forks; the child runs fn and _exits with its return value. Returns the child's pid.
pid_t spawn(const std::function<int()>& fn);
// Waits for pid; returns its exit code, or 128 + signal.
int wait_child(pid_t pid);

// A writer on `name` that is already LIVE; nullptr (with a test failure) when it cannot start.
std::unique_ptr<daemon::ShmWriter> live_writer(const SegmentName& name, std::uint32_t slots = 64);

}  // namespace proprio::test
