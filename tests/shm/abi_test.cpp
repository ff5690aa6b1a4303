// ABI of the shm contract: the C and C++ compilers agree on every size and offset, the
// constants are what docs/shm.md says, and a live segment's header describes itself.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cstddef>
#include <cstring>
#include <map>
#include <string>

#include "abi_layout.h"
#include "proprio/daemon/shm_writer.hpp"
#include "proprio/shm.h"
#include "test_segment.hpp"

namespace {

#define CXX_ENTRY(type, field) {#type "." #field, offsetof(type, field)},
#define CXX_SIZE(type) {"sizeof " #type, sizeof(type)},

const std::map<std::string, std::size_t> kCxxView = {PROPRIO_ABI_LAYOUT(CXX_ENTRY, CXX_SIZE)};

TEST(ShmAbi, CAndCxxCompilersAgreeOnEveryCheckedLayoutValue) {
  // 8 sizes and 84 fields: every field of every struct in shm.h (a duplicate name would shrink the map).
  ASSERT_EQ(proprio_abi_c_entry_count, 92u);
  ASSERT_EQ(proprio_abi_c_entry_count, kCxxView.size());
  for (std::size_t i = 0; i < proprio_abi_c_entry_count; ++i) {
    const abi_entry& e = proprio_abi_c_entries[i];
    const auto it = kCxxView.find(e.what);
    ASSERT_NE(it, kCxxView.end()) << e.what;
    EXPECT_EQ(it->second, e.value) << e.what;
  }
}

TEST(ShmAbi, GoldenSizesOfVersion1) {
  // Frozen for ABI 1.x: changing any of these needs a new major version.
  EXPECT_EQ(sizeof(proprio_shm_header), 512u);
  EXPECT_EQ(sizeof(proprio_shm_pose), 32u);
  EXPECT_EQ(sizeof(proprio_shm_device), 128u);
  EXPECT_EQ(sizeof(proprio_shm_frame), 2432u);
  EXPECT_EQ(sizeof(proprio_shm_slot), 2560u);
  EXPECT_EQ(sizeof(proprio_shm_topology), 3776u);
  EXPECT_EQ(offsetof(proprio_shm_header, write_index) % 128, 0u);
  EXPECT_EQ(offsetof(proprio_shm_header, heartbeat_ns) % 128, 0u);
  EXPECT_NE(offsetof(proprio_shm_header, write_index) / 128,
            offsetof(proprio_shm_header, heartbeat_ns) / 128);
}

TEST(ShmAbi, MagicSpellsItsName) {
  const std::uint64_t magic = PROPRIO_SHM_MAGIC;
  char text[9] = {};
  std::memcpy(text, &magic, 8);  // little-endian: the bytes as they lie in the segment
  EXPECT_EQ(std::string(text, 7), "PRPRSHM");
  EXPECT_EQ(text[7], '\x01');
  EXPECT_EQ(PROPRIO_SHM_ABI_MAJOR, 1u);
}

TEST(ShmAbi, LiveSegmentHeaderDescribesItself) {
  proprio::test::SegmentName name;
  auto writer = proprio::test::live_writer(name);
  ASSERT_TRUE(writer);

  proprio_shm_reader* reader = nullptr;
  char err[256];
  ASSERT_EQ(proprio_shm_open(name.c_str(), &reader, err, sizeof err), PROPRIO_SHM_OK) << err;
  const proprio_shm_header* h = proprio_shm_header_of(reader);
  EXPECT_EQ(h->magic, PROPRIO_SHM_MAGIC);
  EXPECT_EQ(h->abi_major, PROPRIO_SHM_ABI_MAJOR);
  EXPECT_EQ(h->abi_minor, PROPRIO_SHM_ABI_MINOR);
  EXPECT_EQ(h->header_size, sizeof(proprio_shm_header));
  EXPECT_EQ(h->slot_size, sizeof(proprio_shm_slot));
  EXPECT_EQ(h->slot_count, 64u);
  EXPECT_EQ(h->slots_offset % 128, 0u);
  EXPECT_GE(h->topology_offset, h->header_size);
  EXPECT_LE(h->topology_offset + h->topology_size, h->slots_offset);
  EXPECT_GE(h->total_size, std::uint64_t{h->slots_offset} + 64u * h->slot_size);
  EXPECT_EQ(h->total_size % 4096, 0u);
  EXPECT_EQ(h->joint_count, 22u);
  EXPECT_EQ(h->device_count, 8u);
  EXPECT_EQ(h->clock_id, PROPRIO_SHM_CLOCK_MONOTONIC);
  EXPECT_EQ(h->axis_convention, PROPRIO_SHM_AXES_RH_Y_UP_NEG_Z_FWD_M);
  EXPECT_EQ(h->writer_pid, static_cast<std::uint32_t>(::getpid()));
  EXPECT_EQ(h->state, PROPRIO_SHM_STATE_LIVE);
  EXPECT_NE(h->generation, 0u);
  EXPECT_EQ(proprio_shm_generation(reader), h->generation);
  proprio_shm_close(reader);
}

TEST(ShmAbi, SegmentModeIsWhatTheWriterWasToldRegardlessOfUmask) {
  proprio::test::SegmentName name;
  const mode_t old_mask = ::umask(077);
  std::string error;
  proprio::daemon::ShmWriterOptions options;
  options.name = name.str();
  options.mode = 0640;
  auto writer = proprio::daemon::ShmWriter::create(options, error);
  ::umask(old_mask);
  ASSERT_TRUE(writer) << error;
  struct stat st {};
  ASSERT_EQ(::stat(("/dev/shm/" + name.str()).c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0640u);
}

}  // namespace
