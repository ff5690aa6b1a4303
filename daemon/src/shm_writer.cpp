// ShmWriter: the writer half of the protocol in shm.h.
#include "proprio/daemon/shm_writer.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/mman.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string_view>

#include <boost/interprocess/exceptions.hpp>
#include <boost/interprocess/mapped_region.hpp>
#include <boost/interprocess/permissions.hpp>
#include <boost/interprocess/shared_memory_object.hpp>

namespace proprio::daemon {

namespace bip = boost::interprocess;

static_assert(std::atomic_ref<std::uint64_t>::is_always_lock_free,
              "the ring needs lock-free 8-byte atomics (readers map it read-only)");
static_assert(std::atomic_ref<std::uint32_t>::is_always_lock_free);

namespace {

constexpr std::uint64_t kPage = 4096;

constexpr std::uint64_t round_up(std::uint64_t v, std::uint64_t a) { return (v + a - 1) / a * a; }

constexpr std::uint32_t kTopologyOffset = PROPRIO_SHM_HEADER_SIZE;
constexpr std::uint32_t kSlotsOffset =
    static_cast<std::uint32_t>(round_up(kTopologyOffset + sizeof(proprio_shm_topology), 128));

template <typename T>
void store_release(T& field, T value) noexcept {
  std::atomic_ref<T>(field).store(value, std::memory_order_release);
}
template <typename T>
void store_relaxed(T& field, T value) noexcept {
  std::atomic_ref<T>(field).store(value, std::memory_order_relaxed);
}
template <typename T>
T load_relaxed(T& field) noexcept {
  return std::atomic_ref<T>(field).load(std::memory_order_relaxed);
}

// Relaxed 8-byte stores: data-race-free against readers' relaxed loads.
void store_words(void* dst, const void* src, std::size_t bytes) noexcept {
  auto* d = static_cast<std::uint64_t*>(dst);
  const auto* s = static_cast<const std::uint64_t*>(src);
  for (std::size_t i = 0; i < bytes / 8; ++i) {
    std::atomic_ref<std::uint64_t>(d[i]).store(s[i], std::memory_order_relaxed);
  }
}

std::uint64_t fresh_generation(std::uint64_t previous) {
  std::random_device rd;
  std::uint64_t g = 0;
  while (g == 0 || g == previous) {
    g = (static_cast<std::uint64_t>(rd()) << 32) ^ rd() ^
        static_cast<std::uint64_t>(::getpid()) << 16;
  }
  return g;
}

bool is_power_of_two(std::uint32_t v) { return v != 0 && (v & (v - 1)) == 0; }

}  // namespace

std::uint64_t shm_total_size(std::uint32_t slot_count) noexcept {
  return round_up(kSlotsOffset + static_cast<std::uint64_t>(slot_count) * sizeof(proprio_shm_slot), kPage);
}

struct ShmWriter::Mapping {
  bip::shared_memory_object object;
  bip::mapped_region region;
};

std::unique_ptr<ShmWriter> ShmWriter::create(const ShmWriterOptions& options, std::string& error) {
  error.clear();
  if (options.name.empty() || options.name.find('/') != std::string::npos || options.name.size() > 200) {
    error = "invalid shm name '" + options.name + "': one path component, at most 200 characters";
    return nullptr;
  }
  if (!is_power_of_two(options.slot_count) || options.slot_count < PROPRIO_SHM_MIN_SLOTS) {
    error = "shm slot count " + std::to_string(options.slot_count) + " must be a power of two >= 64";
    return nullptr;
  }
  std::unique_ptr<ShmWriter> w(new ShmWriter());
  w->options_ = options;

  // One writer per name: an flock in /dev/shm beside the segment; the kernel drops it
  // when the owner dies, so a crash never leaves the name locked.
  const std::string lock_path = "/dev/shm/" + options.name + ".lock";
  w->lock_fd_ = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
  bool lock_writable = w->lock_fd_ >= 0;
  if (w->lock_fd_ < 0 && errno == EACCES) {
    // Another user's lock file, left by their clean stop (the system unit vs the user unit):
    // sticky /dev/shm lets us neither write nor remove it, but flock needs only a descriptor.
    w->lock_fd_ = ::open(lock_path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
  }
  if (w->lock_fd_ < 0) {
    error = "cannot open lock " + lock_path + ": " + std::strerror(errno);
    return nullptr;
  }
  if (::flock(w->lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    char pid_text[32] = {};
    const ssize_t n = ::pread(w->lock_fd_, pid_text, sizeof pid_text - 1, 0);
    // The pid is only a hint: a lock taken through a read-only descriptor could not write it.
    const long pid = n > 0 ? std::strtol(pid_text, nullptr, 10) : 0;
    const bool alive = pid > 0 && (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM);
    error = "another writer" + (alive ? " (pid " + std::to_string(pid) + ")" : std::string()) +
            " already publishes '" + options.name + "': stop it first (systemctl stop propriod)";
    return nullptr;
  }
  if (lock_writable && ::ftruncate(w->lock_fd_, 0) == 0) {
    const std::string pid_text = std::to_string(::getpid());
    [[maybe_unused]] const ssize_t n = ::pwrite(w->lock_fd_, pid_text.data(), pid_text.size(), 0);
  }

  const std::uint64_t total = shm_total_size(options.slot_count);
  std::uint64_t previous_generation = 0;
  try {
    // A segment left by a crashed writer: reuse it when compatible so mapped readers
    // resync on the new generation instead of having to remap.
    try {
      bip::shared_memory_object existing(bip::open_only, options.name.c_str(), bip::read_write);
      bip::offset_t size = 0;
      existing.get_size(size);
      bool compatible = false;
      if (static_cast<std::uint64_t>(size) >= sizeof(proprio_shm_header)) {
        bip::mapped_region region(existing, bip::read_write);
        auto* h = static_cast<proprio_shm_header*>(region.get_address());
        compatible = h->magic == PROPRIO_SHM_MAGIC && h->abi_major == PROPRIO_SHM_ABI_MAJOR &&
                     h->abi_minor == PROPRIO_SHM_ABI_MINOR && h->total_size == total &&
                     static_cast<std::uint64_t>(size) == total && h->slot_count == options.slot_count &&
                     h->slot_size == sizeof(proprio_shm_slot) && h->slots_offset == kSlotsOffset;
        previous_generation = h->generation;
        if (compatible) {
          w->mapping_.reset(new Mapping{std::move(existing), std::move(region)});
          w->reused_ = true;
        } else if (h->magic == PROPRIO_SHM_MAGIC) {
          // Tell readers of the old layout to reopen before the name points elsewhere.
          store_release(h->state, PROPRIO_SHM_STATE_CLOSED);
        }
      }
      if (!compatible) bip::shared_memory_object::remove(options.name.c_str());
    } catch (const bip::interprocess_exception&) {
      // No segment by that name: the normal start.
    }

    if (!w->mapping_) {
      bip::permissions perms(options.mode);  // Boost fchmods: the umask does not apply
      bip::shared_memory_object object(bip::create_only, options.name.c_str(), bip::read_write, perms);
      object.truncate(static_cast<bip::offset_t>(total));
      bip::mapped_region region(object, bip::read_write);
      std::memset(region.get_address(), 0, region.get_size());  // prefault every page
      w->mapping_.reset(new Mapping{std::move(object), std::move(region)});
    }
  } catch (const bip::interprocess_exception& e) {
    error = "cannot create shared memory /dev/shm/" + options.name + ": " + e.what();
    return nullptr;
  }

  const int fd = w->mapping_->object.get_mapping_handle().handle;
  if (::fchmod(fd, options.mode) != 0) {
    error = "cannot set mode of /dev/shm/" + options.name + ": " + std::strerror(errno);
    return nullptr;
  }
  if (options.group && ::fchown(fd, static_cast<uid_t>(-1), *options.group) != 0) {
    error = "cannot give /dev/shm/" + options.name + " to group " + std::to_string(*options.group) +
            ": " + std::strerror(errno);
    return nullptr;
  }
  auto* base = static_cast<unsigned char*>(w->mapping_->region.get_address());
  if (options.lock_memory) ::mlock(base, total);  // best effort: needs CAP_IPC_LOCK or a limit

  w->header_ = reinterpret_cast<proprio_shm_header*>(base);
  w->topology_ = reinterpret_cast<proprio_shm_topology*>(base + kTopologyOffset);
  w->slots_ = base + kSlotsOffset;
  w->slot_size_ = sizeof(proprio_shm_slot);
  w->generation_ = fresh_generation(previous_generation);

  proprio_shm_header& h = *w->header_;
  store_release(h.state, PROPRIO_SHM_STATE_STARTING);
  if (w->reused_) {
    // Empty the ring before announcing the new generation: a reader that still holds the
    // old generation then sees either complete old frames or nothing.
    store_release(h.write_index, std::uint64_t{0});
    for (std::uint32_t i = 0; i < options.slot_count; ++i) {
      auto* slot = reinterpret_cast<proprio_shm_slot*>(w->slots_ + std::size_t{i} * w->slot_size_);
      store_relaxed(slot->seq, std::uint64_t{0});
    }
    std::atomic_thread_fence(std::memory_order_release);
  }
  h.abi_major = PROPRIO_SHM_ABI_MAJOR;
  h.abi_minor = PROPRIO_SHM_ABI_MINOR;
  h.header_size = PROPRIO_SHM_HEADER_SIZE;
  h.total_size = total;
  h.topology_offset = kTopologyOffset;
  h.topology_size = sizeof(proprio_shm_topology);
  h.slots_offset = kSlotsOffset;
  h.slot_size = w->slot_size_;
  h.slot_count = options.slot_count;
  h.joint_count = PROPRIO_SHM_JOINT_COUNT;
  h.device_count = PROPRIO_SHM_DEVICE_COUNT;
  h.clock_id = PROPRIO_SHM_CLOCK_MONOTONIC;
  h.axis_convention = PROPRIO_SHM_AXES_RH_Y_UP_NEG_Z_FWD_M;
  h.publish_rate_hz = options.publish_rate_hz;
  store_release(h.writer_pid, static_cast<std::uint32_t>(::getpid()));
  store_release(h.generation, w->generation_);
  store_release(h.magic, std::uint64_t{PROPRIO_SHM_MAGIC});  // last: the header is complete
  return w;
}

ShmWriter::~ShmWriter() { close(); }

void ShmWriter::set_topology(const proprio_shm_topology& topology) noexcept {
  if (closed_) return;
  const std::uint64_t s = load_relaxed(topology_->seq);
  const std::uint64_t odd = (s | 1u) == s ? s + 2 : s + 1;  // next odd value
  store_relaxed(topology_->seq, odd);
  std::atomic_thread_fence(std::memory_order_release);
  // Word-copy everything after seq; seq itself is the guard.
  constexpr std::size_t kSkip = sizeof(std::uint64_t);
  store_words(reinterpret_cast<unsigned char*>(topology_) + kSkip,
              reinterpret_cast<const unsigned char*>(&topology) + kSkip, sizeof(topology) - kSkip);
  store_release(topology_->seq, odd + 1);
}

void ShmWriter::go_live(std::int64_t now_ns) noexcept {
  if (closed_) return;
  heartbeat(now_ns);
  store_release(header_->state, PROPRIO_SHM_STATE_LIVE);
}

std::uint64_t ShmWriter::publish(proprio_shm_frame& frame) noexcept {
  if (closed_) return 0;
  const std::uint64_t f = next_frame_++;
  frame.frame_number = f;
  auto* slot = reinterpret_cast<proprio_shm_slot*>(
      slots_ + static_cast<std::size_t>(f & (options_.slot_count - 1)) * slot_size_);
  store_relaxed(slot->seq, 2 * f + 1);
  std::atomic_thread_fence(std::memory_order_release);  // odd seq before any payload word
  store_words(&slot->frame, &frame, sizeof frame);
  store_release(slot->seq, 2 * f + 2);
  store_release(header_->write_index, f + 1);
  return f;
}

void ShmWriter::heartbeat(std::int64_t now_ns) noexcept {
  if (closed_) return;
  store_release(header_->heartbeat_ns, now_ns);
}

void ShmWriter::set_publish_rate(std::uint32_t rate_hz) noexcept {
  if (closed_) return;
  store_release(header_->publish_rate_hz, rate_hz);
}

void ShmWriter::close() noexcept {
  if (closed_) return;
  closed_ = true;
  if (header_) store_release(header_->state, PROPRIO_SHM_STATE_CLOSED);
  mapping_.reset();
  bip::shared_memory_object::remove(options_.name.c_str());
  // The lock file stays: unlinking it would let two writers lock different inodes.
  if (lock_fd_ >= 0) {
    ::close(lock_fd_);
    lock_fd_ = -1;
  }
}

}  // namespace proprio::daemon
