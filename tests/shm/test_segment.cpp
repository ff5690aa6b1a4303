#include "test_segment.hpp"

#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <ctime>

#include <gtest/gtest.h>

namespace proprio::test {

namespace {
std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}
constexpr std::size_t kWords = sizeof(proprio_shm_frame) / 8;
}  // namespace

SegmentName::SegmentName() {
  static std::atomic<int> counter{0};
  name_ = "proprio-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  ::shm_unlink(("/" + name_).c_str());
}

SegmentName::~SegmentName() {
  ::shm_unlink(("/" + name_).c_str());
  ::shm_unlink(("/" + name_ + ".lock").c_str());
}

void fill_pattern(proprio_shm_frame& frame, std::uint64_t tag) noexcept {
  auto* w = reinterpret_cast<std::uint64_t*>(&frame);
  w[1] = tag;
  for (std::size_t i = 2; i < kWords; ++i) w[i] = splitmix64(tag * kWords + i);
}

std::uint64_t pattern_tag(const proprio_shm_frame& frame) noexcept {
  return reinterpret_cast<const std::uint64_t*>(&frame)[1];
}

bool check_pattern(const proprio_shm_frame& frame) noexcept {
  const auto* w = reinterpret_cast<const std::uint64_t*>(&frame);
  const std::uint64_t tag = w[1];
  for (std::size_t i = 2; i < kWords; ++i) {
    if (w[i] != splitmix64(tag * kWords + i)) return false;
  }
  return true;
}

pid_t spawn(const std::function<int()>& fn) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    int rc = 99;
    try {
      rc = fn();
    } catch (...) {
      rc = 98;
    }
    ::_exit(rc);
  }
  return pid;
}

int wait_child(pid_t pid) {
  int status = 0;
  if (::waitpid(pid, &status, 0) != pid) return -1;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

std::unique_ptr<daemon::ShmWriter> live_writer(const SegmentName& name, std::uint32_t slots) {
  std::string error;
  daemon::ShmWriterOptions options;
  options.name = name.str();
  options.slot_count = slots;
  auto w = daemon::ShmWriter::create(options, error);
  EXPECT_TRUE(w) << error;
  if (w) w->go_live(now_ns());
  return w;
}

}  // namespace proprio::test
