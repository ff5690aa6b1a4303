// Ring fuzz: one writer floods frames whose every word is a function of the frame number,
// while reader *processes* copy and check every word. Zero torn frames may be accepted,
// and read_next's lost-frame count must account for every frame exactly.
#include <gtest/gtest.h>

#include <sys/mman.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdint>
#include <vector>

#include "proprio/daemon/shm_writer.hpp"
#include "proprio/shm.h"
#include "test_segment.hpp"

namespace {

using proprio::test::check_pattern;
using proprio::test::fill_pattern;
using proprio::test::pattern_tag;

constexpr std::uint64_t kFrames = 400'000;

enum class Mode { latest, next, next_lagging };

struct ReaderResult {
  std::atomic<int> ready;
  std::uint64_t accepted;
  std::uint64_t torn;          // accepted copies whose words do not match: must be 0
  std::uint64_t out_of_order;  // read_latest went backwards / read_next skipped unreported
  std::uint64_t lost;          // read_next's reported lost frames
  std::uint64_t first_frame;
  std::uint64_t last_frame;
  std::uint64_t busy;
};

int run_reader(const char* name, Mode mode, ReaderResult* out) {
  proprio_shm_reader* r = nullptr;
  char err[256];
  if (proprio_shm_open(name, &r, err, sizeof err) != PROPRIO_SHM_OK) return 2;
  out->ready.fetch_add(1);
  proprio_shm_frame frame;
  bool have_first = false;
  std::uint64_t expected_next = 0;
  std::uint64_t pending_lost = 0;  // lost frames reported since the last accepted copy
  std::uint64_t spins = 0;
  for (;;) {
    std::uint64_t lost = 0;
    const proprio_shm_status st = mode == Mode::latest ? proprio_shm_read_latest(r, &frame)
                                                       : proprio_shm_read_next(r, &frame, &lost);
    pending_lost += lost;
    if (st == PROPRIO_SHM_BUSY) {
      ++out->busy;
      continue;
    }
    if (st == PROPRIO_SHM_NO_FRAME) continue;
    if (st != PROPRIO_SHM_OK) break;
    ++out->accepted;
    if (frame.frame_number != pattern_tag(frame) || !check_pattern(frame)) ++out->torn;
    if (!have_first) {
      have_first = true;
      out->first_frame = frame.frame_number - pending_lost;
    } else if (mode == Mode::latest) {
      if (frame.frame_number < out->last_frame) ++out->out_of_order;
    } else if (frame.frame_number != expected_next + pending_lost) {
      ++out->out_of_order;
    }
    out->lost += pending_lost;
    pending_lost = 0;
    out->last_frame = frame.frame_number;
    expected_next = frame.frame_number + 1;
    if (frame.frame_number == kFrames - 1) break;
    if (mode == Mode::next_lagging && (++spins % 64) == 0) ::usleep(2000);  // fall behind
  }
  proprio_shm_close(r);
  return 0;
}

TEST(ShmRing, ReaderProcessesNeverAcceptATornFrameAndCountEveryLostOne) {
  proprio::test::SegmentName name;
  auto writer = proprio::test::live_writer(name);
  ASSERT_TRUE(writer);

  const std::vector<Mode> modes = {Mode::latest, Mode::latest, Mode::next, Mode::next_lagging};
  auto* results = static_cast<ReaderResult*>(::mmap(nullptr, sizeof(ReaderResult) * modes.size(),
                                                     PROT_READ | PROT_WRITE,
                                                     MAP_SHARED | MAP_ANONYMOUS, -1, 0));
  ASSERT_NE(results, MAP_FAILED);
  std::vector<pid_t> pids;
  for (std::size_t i = 0; i < modes.size(); ++i) {
    new (&results[i]) ReaderResult{};
    pids.push_back(proprio::test::spawn([&, i] { return run_reader(name.c_str(), modes[i], &results[i]); }));
  }
  // A reader that cannot open the segment never becomes ready: fail in 10 s, not at the
  // ctest timeout.
  const std::int64_t ready_deadline_ns = proprio::test::now_ns() + 10'000'000'000;
  for (std::size_t i = 0; i < modes.size(); ++i) {
    while (results[i].ready.load() == 0) {
      if (proprio::test::now_ns() > ready_deadline_ns) {
        for (pid_t pid : pids) ::kill(pid, SIGKILL);
        for (pid_t pid : pids) proprio::test::wait_child(pid);
        FAIL() << "reader " << i << " was not ready after 10 s (could it open the segment?)";
      }
      ::usleep(100);
    }
  }

  proprio_shm_frame frame{};
  for (std::uint64_t f = 0; f < kFrames; ++f) {
    fill_pattern(frame, f);
    ASSERT_EQ(writer->publish(frame), f);
    if ((f & 1023) == 0) writer->heartbeat(proprio::test::now_ns());
  }
  for (pid_t pid : pids) EXPECT_EQ(proprio::test::wait_child(pid), 0);

  for (std::size_t i = 0; i < modes.size(); ++i) {
    const ReaderResult& r = results[i];
    SCOPED_TRACE("reader " + std::to_string(i));
    EXPECT_GT(r.accepted, 0u);
    EXPECT_EQ(r.torn, 0u) << "a torn frame was accepted";
    EXPECT_EQ(r.out_of_order, 0u);
    EXPECT_EQ(r.last_frame, kFrames - 1);
    if (modes[i] != Mode::latest) {
      // Every frame from the first one on was either read or reported lost.
      EXPECT_EQ(r.accepted + r.lost, kFrames - r.first_frame);
    }
    std::printf("reader %zu (%s): accepted %llu, lost %llu, busy retries %llu\n", i,
                modes[i] == Mode::latest ? "read_latest" : modes[i] == Mode::next ? "read_next" : "read_next lagging",
                static_cast<unsigned long long>(r.accepted), static_cast<unsigned long long>(r.lost),
                static_cast<unsigned long long>(r.busy));
  }
  EXPECT_GT(results[3].lost, 0u) << "the lagging reader should have fallen behind the ring";
  ::munmap(results, sizeof(ReaderResult) * modes.size());
}

TEST(ShmRing, ReadNextDeliversEveryFrameInOrderWhenTheReaderKeepsUp) {
  proprio::test::SegmentName name;
  auto writer = proprio::test::live_writer(name);
  ASSERT_TRUE(writer);
  proprio_shm_reader* r = nullptr;
  ASSERT_EQ(proprio_shm_open(name.c_str(), &r, nullptr, 0), PROPRIO_SHM_OK);
  proprio_shm_frame frame{};
  std::uint64_t lost = 99;
  EXPECT_EQ(proprio_shm_read_next(r, &frame, &lost), PROPRIO_SHM_NO_FRAME);
  EXPECT_EQ(lost, 0u);
  for (std::uint64_t f = 0; f < 10; ++f) {
    fill_pattern(frame, f);
    writer->publish(frame);
  }
  for (std::uint64_t f = 0; f < 10; ++f) {
    ASSERT_EQ(proprio_shm_read_next(r, &frame, &lost), PROPRIO_SHM_OK);
    EXPECT_EQ(frame.frame_number, f);
    EXPECT_EQ(lost, 0u);
  }
  EXPECT_EQ(proprio_shm_read_next(r, &frame, &lost), PROPRIO_SHM_NO_FRAME);
  // Fall 200 frames behind a 64-slot ring: only the newest 63 are still safe to read.
  for (std::uint64_t f = 10; f < 210; ++f) {
    fill_pattern(frame, f);
    writer->publish(frame);
  }
  ASSERT_EQ(proprio_shm_read_next(r, &frame, &lost), PROPRIO_SHM_OK);
  EXPECT_EQ(lost, 210u - 63u - 10u);
  EXPECT_EQ(frame.frame_number, 210u - 63u);
  ASSERT_EQ(proprio_shm_read_latest(r, &frame), PROPRIO_SHM_OK);
  EXPECT_EQ(frame.frame_number, 209u);
  EXPECT_TRUE(check_pattern(frame));
  proprio_shm_close(r);
}

TEST(ShmRing, ReaderMappingIsReadOnly) {
  proprio::test::SegmentName name;
  std::string error;
  proprio::daemon::ShmWriterOptions options;
  options.name = name.str();
  auto writer = proprio::daemon::ShmWriter::create(options, error);
  ASSERT_TRUE(writer) << error;
  const pid_t pid = proprio::test::spawn([&] {
    proprio_shm_reader* r = nullptr;
    if (proprio_shm_open(name.c_str(), &r, nullptr, 0) != PROPRIO_SHM_OK) return 2;
    auto* h = const_cast<proprio_shm_header*>(proprio_shm_header_of(r));
    *reinterpret_cast<volatile std::uint32_t*>(&h->state) = 0;  // must fault
    return 0;
  });
  // The store faults: the child dies of SIGSEGV (or, under ASan, exits reporting it).
  const int rc = proprio::test::wait_child(pid);
  EXPECT_NE(rc, 0) << "a reader could write into the segment";
  // 2 is the child's own "could not open": then no store was tried and the test proves nothing.
  EXPECT_NE(rc, 2) << "the child could not open the segment";
  EXPECT_NE(rc, -1) << "the child was not reaped";
  proprio_shm_reader* r = nullptr;
  ASSERT_EQ(proprio_shm_open(name.c_str(), &r, nullptr, 0), PROPRIO_SHM_OK);
  EXPECT_EQ(proprio_shm_header_of(r)->state, PROPRIO_SHM_STATE_STARTING) << "the write landed";
  proprio_shm_close(r);
}

}  // namespace
