// Writer lifecycle as readers see it: reader-before-writer, clean close, kill -9 and
// restart (resync without remapping), a second writer, and segments a reader must refuse.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <string>

#include "proprio/daemon/shm_writer.hpp"
#include "proprio/shm.h"
#include "test_segment.hpp"

namespace {

using proprio::daemon::ShmWriter;
using proprio::daemon::ShmWriterOptions;
using proprio::test::SegmentName;

// "Alive" allows a loaded machine seconds of scheduling delay; only a writer that stopped fails.
constexpr std::int64_t kAliveWithinNs = 5'000'000'000;

std::unique_ptr<ShmWriter> make_writer(const SegmentName& name, std::uint32_t slots = 64) {
  return proprio::test::live_writer(name, slots);
}

bool segment_exists(const SegmentName& name) {
  const int fd = ::shm_open(("/" + name.str()).c_str(), O_RDONLY, 0);
  if (fd >= 0) ::close(fd);
  return fd >= 0;
}

// Creates a raw object of `size` bytes filled with `fill`, as a foreign program might.
void make_raw_segment(const SegmentName& name, std::size_t size, unsigned char fill) {
  const int fd = ::shm_open(("/" + name.str()).c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::ftruncate(fd, static_cast<off_t>(size)), 0);
  void* p = ::mmap(nullptr, size, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  ASSERT_NE(p, MAP_FAILED);
  std::memset(p, fill, size);
  ::munmap(p, size);
  ::close(fd);
}

// Maps the live segment read-write to corrupt one field, as a broken writer might.
template <typename Fn>
void poke_header(const SegmentName& name, Fn fn) {
  const int fd = ::shm_open(("/" + name.str()).c_str(), O_RDWR, 0);
  ASSERT_GE(fd, 0);
  void* p = ::mmap(nullptr, sizeof(proprio_shm_header), PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  ASSERT_NE(p, MAP_FAILED);
  fn(*static_cast<proprio_shm_header*>(p));
  ::munmap(p, sizeof(proprio_shm_header));
  ::close(fd);
}

std::string open_error(const SegmentName& name, proprio_shm_status expected) {
  proprio_shm_reader* r = nullptr;
  char err[256] = {};
  EXPECT_EQ(proprio_shm_open(name.c_str(), &r, err, sizeof err), expected) << err;
  EXPECT_EQ(r, nullptr);
  return err;
}

TEST(ShmLifecycle, ReaderStartedBeforeTheWriterIsToldWhyAndCanRetry) {
  SegmentName name;
  const std::string err = open_error(name, PROPRIO_SHM_ENOENT);
  EXPECT_NE(err.find("is propriod running"), std::string::npos) << err;
  auto writer = make_writer(name);
  proprio_shm_reader* r = nullptr;
  ASSERT_EQ(proprio_shm_open(name.c_str(), &r, nullptr, 0), PROPRIO_SHM_OK);
  proprio_shm_frame frame{};
  EXPECT_EQ(proprio_shm_read_latest(r, &frame), PROPRIO_SHM_NO_FRAME);
  writer->publish(frame);
  EXPECT_EQ(proprio_shm_read_latest(r, &frame), PROPRIO_SHM_OK);
  proprio_shm_close(r);
}

TEST(ShmLifecycle, CleanCloseMarksClosedAndRemovesTheSegment) {
  SegmentName name;
  auto writer = make_writer(name);
  proprio_shm_reader* r = nullptr;
  ASSERT_EQ(proprio_shm_open(name.c_str(), &r, nullptr, 0), PROPRIO_SHM_OK);
  proprio_shm_frame frame{};
  writer->publish(frame);
  writer->close();
  EXPECT_FALSE(segment_exists(name));
  EXPECT_EQ(proprio_shm_read_latest(r, &frame), PROPRIO_SHM_CLOSED);
  EXPECT_EQ(proprio_shm_check_writer(r, 0, 0), PROPRIO_SHM_CLOSED);
  EXPECT_EQ(proprio_shm_reopen(r), PROPRIO_SHM_ENOENT);
  // A new writer under the same name: the same reader handle reopens and reads it.
  auto second = make_writer(name);
  ASSERT_EQ(proprio_shm_reopen(r), PROPRIO_SHM_OK);
  second->publish(frame);
  frame.frame_number = ~0ull;  // publish() wrote 0 into our copy too: only the read may restore it
  EXPECT_EQ(proprio_shm_read_latest(r, &frame), PROPRIO_SHM_OK);
  EXPECT_EQ(frame.frame_number, 0u);
  proprio_shm_close(r);
}

TEST(ShmLifecycle, KillNineThenRestartReadersResyncWithoutRemapping) {
  SegmentName name;
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = proprio::test::spawn([&] {
    auto w = make_writer(name);
    if (!w) return 3;
    proprio_shm_frame frame{};
    for (int i = 0; i < 100; ++i) w->publish(frame);
    w->heartbeat(proprio::test::now_ns());
    const char c = 'r';
    if (::write(ready[1], &c, 1) != 1) return 4;
    for (;;) {
      w->publish(frame);
      w->heartbeat(proprio::test::now_ns());
      ::usleep(1000);
    }
  });
  char c = 0;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  proprio_shm_reader* r = nullptr;
  char err[256];
  ASSERT_EQ(proprio_shm_open(name.c_str(), &r, err, sizeof err), PROPRIO_SHM_OK) << err;
  const std::uint64_t old_generation = proprio_shm_generation(r);
  proprio_shm_frame frame{};
  EXPECT_EQ(proprio_shm_read_latest(r, &frame), PROPRIO_SHM_OK);
  EXPECT_GE(frame.frame_number, 99u);
  EXPECT_EQ(proprio_shm_check_writer(r, 0, kAliveWithinNs), PROPRIO_SHM_OK);

  ASSERT_EQ(::kill(child, SIGKILL), 0);
  EXPECT_EQ(proprio::test::wait_child(child), 128 + SIGKILL);
  ::usleep(300'000);  // a dead writer's heartbeat only ages: after 300 ms it is past 250 ms, however loaded
  EXPECT_EQ(proprio_shm_check_writer(r, 0, 250'000'000), PROPRIO_SHM_STALE);
  EXPECT_NE(std::string(proprio_shm_last_error(r)).find("not responding"), std::string::npos);

  // The crash left the segment and its lock file; the kernel released the lock.
  std::string error;
  ShmWriterOptions options;
  options.name = name.str();
  options.slot_count = 64;
  auto writer = ShmWriter::create(options, error);
  ASSERT_TRUE(writer) << error;
  EXPECT_TRUE(writer->reused_after_crash());
  EXPECT_NE(writer->generation(), old_generation);
  writer->go_live(proprio::test::now_ns());

  EXPECT_EQ(proprio_shm_read_latest(r, &frame), PROPRIO_SHM_RESYNCED);
  EXPECT_EQ(proprio_shm_generation(r), writer->generation());
  EXPECT_EQ(proprio_shm_read_latest(r, &frame), PROPRIO_SHM_NO_FRAME);  // the ring was emptied
  writer->publish(frame);
  frame.frame_number = ~0ull;  // publish() wrote 0 into our copy too: only the read may restore it
  ASSERT_EQ(proprio_shm_read_latest(r, &frame), PROPRIO_SHM_OK);
  EXPECT_EQ(frame.frame_number, 0u);
  EXPECT_EQ(proprio_shm_check_writer(r, 0, kAliveWithinNs), PROPRIO_SHM_OK);
  proprio_shm_close(r);
  ::close(ready[0]);
  ::close(ready[1]);
}

TEST(ShmLifecycle, ASecondWriterIsRefusedWithTheOwnersPid) {
  SegmentName name;
  auto first = make_writer(name);
  // flock excludes other open file descriptions, so try from another process.
  const pid_t child = proprio::test::spawn([&] {
    std::string error;
    ShmWriterOptions options;
    options.name = name.str();
    auto second = ShmWriter::create(options, error);
    if (second) return 1;
    return error.find("already publishes") != std::string::npos &&
                   error.find(std::to_string(::getppid())) != std::string::npos
               ? 0
               : 2;
  });
  EXPECT_EQ(proprio::test::wait_child(child), 0);
}

// The system unit (user proprio) stops cleanly and leaves its lock file; the user unit
// (another uid) cannot write or unlink it in sticky /dev/shm but must still be able to lock it.
TEST(ShmLifecycle, AnotherUsersLeftoverLockDoesNotStopTheNextWriter) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to test as another user";
  SegmentName name;
  const pid_t first = proprio::test::spawn([&] {
    auto w = make_writer(name);
    return w ? 0 : 1;  // closes cleanly: segment removed, lock file (root, 0644) kept
  });
  ASSERT_EQ(proprio::test::wait_child(first), 0);
  const std::string lock = "/dev/shm/" + name.str() + ".lock";
  ASSERT_EQ(::access(lock.c_str(), F_OK), 0) << "the first writer should leave its lock file";
  const pid_t other_user = proprio::test::spawn([&] {
    if (::setgid(65534) != 0 || ::setuid(65534) != 0) return 3;
    if (::access(lock.c_str(), W_OK) == 0) return 4;  // the situation under test
    std::string error;
    ShmWriterOptions options;
    options.name = name.str();
    auto writer = ShmWriter::create(options, error);
    if (!writer) return 1;
    // Still exclusive: a second writer (another open file description) is refused, and the
    // stale pid in the file is not named as the owner.
    std::string second_error;
    if (ShmWriter::create(options, second_error)) return 2;
    if (second_error.find("already publishes") == std::string::npos) return 5;
    return second_error.find("(pid ") == std::string::npos ? 0 : 6;
  });
  EXPECT_EQ(proprio::test::wait_child(other_user), 0);
  ::unlink(lock.c_str());
}

TEST(ShmLifecycle, AnIncompatibleLeftoverIsClosedAndReplaced) {
  SegmentName name;
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = proprio::test::spawn([&] {
    auto w = make_writer(name, 64);
    if (!w) return 3;
    const char c = 'r';
    if (::write(ready[1], &c, 1) != 1) return 4;
    for (;;) ::pause();
  });
  char c = 0;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  proprio_shm_reader* r = nullptr;
  ASSERT_EQ(proprio_shm_open(name.c_str(), &r, nullptr, 0), PROPRIO_SHM_OK);
  ASSERT_EQ(::kill(child, SIGKILL), 0);
  proprio::test::wait_child(child);

  // The new writer wants another ring size: the leftover cannot be reused.
  auto writer = make_writer(name, 128);
  ASSERT_TRUE(writer);
  EXPECT_FALSE(writer->reused_after_crash());
  proprio_shm_frame frame{};
  EXPECT_EQ(proprio_shm_read_latest(r, &frame), PROPRIO_SHM_CLOSED);
  ASSERT_EQ(proprio_shm_reopen(r), PROPRIO_SHM_OK);
  EXPECT_EQ(proprio_shm_header_of(r)->slot_count, 128u);
  writer->publish(frame);
  EXPECT_EQ(proprio_shm_read_latest(r, &frame), PROPRIO_SHM_OK);
  proprio_shm_close(r);
  ::close(ready[0]);
  ::close(ready[1]);
}

TEST(ShmLifecycle, ReaderRefusesAForeignSegment) {
  SegmentName name;
  make_raw_segment(name, 1 << 16, 0xab);
  const std::string err = open_error(name, PROPRIO_SHM_EMAGIC);
  EXPECT_NE(err.find("not a proprio segment"), std::string::npos) << err;
}

TEST(ShmLifecycle, ReaderRefusesAnotherAbiMajor) {
  SegmentName name;
  auto writer = make_writer(name);
  poke_header(name, [](proprio_shm_header& h) { h.abi_major = 2; });
  const std::string err = open_error(name, PROPRIO_SHM_EABI);
  EXPECT_NE(err.find("ABI 2.0"), std::string::npos) << err;
  EXPECT_NE(err.find("speaks 1.x"), std::string::npos) << err;
}

TEST(ShmLifecycle, ReaderRefusesATruncatedSegment) {
  SegmentName name;
  auto writer = make_writer(name);
  poke_header(name, [](proprio_shm_header& h) { h.total_size *= 2; });
  const std::string err = open_error(name, PROPRIO_SHM_ETRUNCATED);
  EXPECT_NE(err.find("truncated"), std::string::npos) << err;
}

TEST(ShmLifecycle, ReaderRefusesAnInconsistentLayout) {
  SegmentName name;
  auto writer = make_writer(name);
  poke_header(name, [](proprio_shm_header& h) { h.slot_count = 63; });
  open_error(name, PROPRIO_SHM_ELAYOUT);
}

TEST(ShmLifecycle, PermissionDeniedIsExplained) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to test as another user";
  SegmentName name;
  std::string error;
  ShmWriterOptions options;
  options.name = name.str();
  options.mode = 0600;
  auto writer = ShmWriter::create(options, error);
  ASSERT_TRUE(writer) << error;
  const pid_t child = proprio::test::spawn([&] {
    if (::setgid(65534) != 0 || ::setuid(65534) != 0) return 3;
    proprio_shm_reader* r = nullptr;
    char err[256] = {};
    const proprio_shm_status st = proprio_shm_open(name.c_str(), &r, err, sizeof err);
    return st == PROPRIO_SHM_EACCES && std::strstr(err, "permission denied") ? 0 : 1;
  });
  EXPECT_EQ(proprio::test::wait_child(child), 0);
}

TEST(ShmLifecycle, HeartbeatAgeDecidesStaleness) {
  SegmentName name;
  auto writer = make_writer(name);
  proprio_shm_reader* r = nullptr;
  ASSERT_EQ(proprio_shm_open(name.c_str(), &r, nullptr, 0), PROPRIO_SHM_OK);
  const std::int64_t t = proprio::test::now_ns();
  writer->heartbeat(t);
  EXPECT_EQ(proprio_shm_check_writer(r, t + 100'000'000, 250'000'000), PROPRIO_SHM_OK);
  EXPECT_EQ(proprio_shm_check_writer(r, t + 300'000'000, 250'000'000), PROPRIO_SHM_STALE);
  writer->heartbeat(t + 300'000'000);
  EXPECT_EQ(proprio_shm_check_writer(r, t + 300'000'000, 250'000'000), PROPRIO_SHM_OK);
  proprio_shm_close(r);
}

TEST(ShmLifecycle, TopologyRoundTripsThroughItsSeqlock) {
  SegmentName name;
  auto writer = make_writer(name);
  proprio_shm_topology t{};
  t.layout_version = PROPRIO_SHM_TOPOLOGY_LAYOUT;
  t.bone_count = 22;
  t.height_m = 1.81f;
  t.arm_span_m = 1.79f;
  std::strcpy(t.bones[7].name, "leftUpperArm");
  t.bones[7].parent = 6;
  writer->set_topology(t);
  proprio_shm_reader* r = nullptr;
  ASSERT_EQ(proprio_shm_open(name.c_str(), &r, nullptr, 0), PROPRIO_SHM_OK);
  proprio_shm_topology out{};
  ASSERT_EQ(proprio_shm_read_topology(r, &out), PROPRIO_SHM_OK);
  EXPECT_EQ(out.seq % 2, 0u);
  EXPECT_GT(out.seq, 0u);
  EXPECT_FLOAT_EQ(out.height_m, 1.81f);
  EXPECT_STREQ(out.bones[7].name, "leftUpperArm");
  EXPECT_EQ(out.bones[7].parent, 6);
  const std::uint64_t first_seq = out.seq;
  t.height_m = 1.60f;
  writer->set_topology(t);
  ASSERT_EQ(proprio_shm_read_topology(r, &out), PROPRIO_SHM_OK);
  EXPECT_GT(out.seq, first_seq);
  EXPECT_FLOAT_EQ(out.height_m, 1.60f);
  proprio_shm_close(r);
}

TEST(ShmLifecycle, PredictExtrapolatesWithAClampedHorizon) {
  proprio_shm_frame frame{};
  proprio_shm_device& d = frame.devices[PROPRIO_SHM_DEVICE_HEAD];
  d.status = PROPRIO_SHM_DEV_CONNECTED;
  d.sample_time_ns = 1'000'000'000;
  d.pose.orientation_xyzw[3] = 1.0f;
  d.linear_velocity_mps[0] = 1.0f;          // 1 m/s along +x
  d.angular_velocity_radps[1] = 3.14159265f;  // pi rad/s about +y
  proprio_shm_pose out{};
  ASSERT_EQ(proprio_shm_predict(&frame, 0, 1'010'000'000, 50'000'000, &out), PROPRIO_SHM_OK);
  EXPECT_NEAR(out.position_m[0], 0.010f, 1e-6f);
  // 10 ms at pi rad/s = 0.0314 rad about y: q = (0, sin(h), 0, cos(h)), h = 0.0157.
  EXPECT_NEAR(out.orientation_xyzw[1], std::sin(0.015707963f), 1e-6f);
  EXPECT_NEAR(out.orientation_xyzw[3], std::cos(0.015707963f), 1e-6f);
  // One second ahead is clamped to the 50 ms horizon; the past is not extrapolated.
  ASSERT_EQ(proprio_shm_predict(&frame, 0, 2'000'000'000, 50'000'000, &out), PROPRIO_SHM_OK);
  EXPECT_NEAR(out.position_m[0], 0.050f, 1e-6f);
  ASSERT_EQ(proprio_shm_predict(&frame, 0, 0, 50'000'000, &out), PROPRIO_SHM_OK);
  EXPECT_NEAR(out.position_m[0], 0.0f, 1e-7f);
  d.status = 0;
  EXPECT_EQ(proprio_shm_predict(&frame, 0, 1'010'000'000, 0, &out), PROPRIO_SHM_EINVAL);
  EXPECT_EQ(proprio_shm_predict(&frame, 99, 0, 0, &out), PROPRIO_SHM_EINVAL);
}

}  // namespace
