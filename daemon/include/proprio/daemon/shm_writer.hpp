// The one writer of the shared-memory ring (Boost.Interprocess shared_memory_object +
// mapped_region). It never blocks on readers and cannot see them: readers detect their
// own lag. One writer per segment name, enforced by an flock the kernel drops on a crash.
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "proprio/shm.h"

namespace proprio::daemon {

struct ShmWriterOptions {
  std::string name = PROPRIO_SHM_DEFAULT_NAME;  // /dev/shm/<name>
  mode_t mode = 0644;                           // readers need read permission only
  std::optional<gid_t> group;                   // chown the segment to this group
  std::uint32_t slot_count = 128;               // power of two >= PROPRIO_SHM_MIN_SLOTS
  std::uint32_t publish_rate_hz = 500;          // advertised in the header
  bool lock_memory = false;                     // mlock the mapping (needs CAP_IPC_LOCK)
};

class ShmWriter {
 public:
  // Creates (or, after a crash, reuses) the segment and leaves it STARTING. nullptr and a
  // one-line reason in `error` when another writer owns the name or the system refuses.
  static std::unique_ptr<ShmWriter> create(const ShmWriterOptions& options, std::string& error);
  ~ShmWriter();
  ShmWriter(const ShmWriter&) = delete;
  ShmWriter& operator=(const ShmWriter&) = delete;

  // Seqlock-guarded copy into the topology section (bones, calibration, devices).
  void set_topology(const proprio_shm_topology& topology) noexcept;
  // Marks the segment LIVE (call after the first topology and before the first frame).
  void go_live(std::int64_t now_ns) noexcept;
  // Stamps frame.frame_number and publishes it into the next slot. Wait-free.
  std::uint64_t publish(proprio_shm_frame& frame) noexcept;
  // Liveness for readers; call at >= 10 Hz even when nothing moves.
  void heartbeat(std::int64_t now_ns) noexcept;
  // The nominal rate advertised in the header, when a reload changes it.
  void set_publish_rate(std::uint32_t rate_hz) noexcept;
  // CLOSED, then remove the segment and drop the lock. Idempotent; the destructor calls it.
  void close() noexcept;

  [[nodiscard]] std::uint64_t generation() const noexcept { return generation_; }
  [[nodiscard]] bool reused_after_crash() const noexcept { return reused_; }
  [[nodiscard]] std::uint64_t frames_published() const noexcept { return next_frame_; }
  [[nodiscard]] const std::string& name() const noexcept { return options_.name; }

 private:
  ShmWriter() = default;
  struct Mapping;
  std::unique_ptr<Mapping> mapping_;
  ShmWriterOptions options_{};
  proprio_shm_header* header_ = nullptr;
  proprio_shm_topology* topology_ = nullptr;
  unsigned char* slots_ = nullptr;
  std::uint32_t slot_size_ = 0;
  std::uint64_t next_frame_ = 0;
  std::uint64_t generation_ = 0;
  int lock_fd_ = -1;
  bool reused_ = false;
  bool closed_ = false;
};

// The segment size for a slot count (header, topology and ring, page-rounded).
[[nodiscard]] std::uint64_t shm_total_size(std::uint32_t slot_count) noexcept;

}  // namespace proprio::daemon
