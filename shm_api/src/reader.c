/* libproprio_shm reader: maps the segment read-only and copies frames with the per-slot
 * seqlock protocol of shm.h. A reader never writes to the segment, so it can neither stall
 * nor corrupt the writer; it detects its own lag, torn copies and writer restarts. */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "reader_internal.h"

enum { kMaxRetries = 64 };
static const int64_t kDefaultMaxAgeNs = 250 * 1000 * 1000;

static int64_t monotonic_ns(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (int64_t)ts.tv_sec * 1000000000 + ts.tv_nsec;
}

static int is_power_of_two(uint32_t v) { return v != 0 && (v & (v - 1)) == 0; }

/* Relaxed 8-byte loads: a data-race-free copy that the seq re-check validates. */
static void copy_words(void* dst, const void* src, size_t bytes) {
  const uint64_t* s = (const uint64_t*)src;
  uint64_t* d = (uint64_t*)dst;
  for (size_t i = 0; i < bytes / 8; ++i) d[i] = __atomic_load_n(&s[i], __ATOMIC_RELAXED);
}

static void unmap(proprio_shm_reader* r) {
  if (r->base) munmap((void*)r->base, r->map_size);
  r->base = NULL;
  r->header = NULL;
  r->map_size = 0;
}

/* Validates a freshly mapped header; returns OK or an error with a one-line message. */
static proprio_shm_status validate(const proprio_shm_header* h, size_t file_size, const char* name,
                                   char* err, size_t len) {
  const uint64_t magic = shm_load_u64_acquire(&h->magic);
  if (magic == 0) {
    return shm_fail(err, len, PROPRIO_SHM_ENOENT,
                    "segment '%s' exists but its writer has not finished creating it; retry", name);
  }
  if (magic != PROPRIO_SHM_MAGIC) {
    return shm_fail(err, len, PROPRIO_SHM_EMAGIC,
                    "segment '%s' is not a proprio segment (magic %016llx, expected %016llx)", name,
                    (unsigned long long)magic, (unsigned long long)PROPRIO_SHM_MAGIC);
  }
  if (h->abi_major != PROPRIO_SHM_ABI_MAJOR) {
    return shm_fail(err, len, PROPRIO_SHM_EABI,
                    "segment '%s' has ABI %u.%u but this reader speaks %u.x: use a libproprio_shm "
                    "built for ABI %u",
                    name, h->abi_major, h->abi_minor, PROPRIO_SHM_ABI_MAJOR, h->abi_major);
  }
  if (h->total_size > file_size) {
    return shm_fail(err, len, PROPRIO_SHM_ETRUNCATED,
                    "segment '%s' is truncated: header says %llu bytes, the object has %zu", name,
                    (unsigned long long)h->total_size, file_size);
  }
  const uint64_t slots_end = (uint64_t)h->slots_offset + (uint64_t)h->slot_count * h->slot_size;
  if (h->header_size < sizeof(proprio_shm_header) || h->slot_size < sizeof(proprio_shm_slot) ||
      h->slot_size % 8 != 0 || h->slots_offset % 64 != 0 ||
      !is_power_of_two(h->slot_count) || h->slot_count < PROPRIO_SHM_MIN_SLOTS ||
      h->topology_size < sizeof(proprio_shm_topology) ||
      (uint64_t)h->topology_offset + h->topology_size > h->slots_offset ||
      h->topology_offset < h->header_size || slots_end > h->total_size ||
      h->joint_count != PROPRIO_SHM_JOINT_COUNT || h->device_count != PROPRIO_SHM_DEVICE_COUNT) {
    return shm_fail(err, len, PROPRIO_SHM_ELAYOUT,
                    "segment '%s' has an inconsistent layout (slots %u x %u B at %u, topology %u B "
                    "at %u, total %llu B)",
                    name, h->slot_count, h->slot_size, h->slots_offset, h->topology_size,
                    h->topology_offset, (unsigned long long)h->total_size);
  }
  return PROPRIO_SHM_OK;
}

static proprio_shm_status map_segment(proprio_shm_reader* r, char* err, size_t len) {
  char path[300];
  snprintf(path, sizeof path, "/%s", r->name);
  const int fd = shm_open(path, O_RDONLY | O_CLOEXEC, 0);
  if (fd < 0) {
    if (errno == ENOENT) {
      return shm_fail(err, len, PROPRIO_SHM_ENOENT,
                      "no shared-memory segment /dev/shm/%s: is propriod running? "
                      "(systemctl status propriod)",
                      r->name);
    }
    if (errno == EACCES) {
      return shm_fail(err, len, PROPRIO_SHM_EACCES,
                      "permission denied opening /dev/shm/%s: ask for the group the daemon "
                      "publishes to (shm.group in propriod.toml) or a wider shm.mode",
                      r->name);
    }
    return shm_fail(err, len, PROPRIO_SHM_ESYS, "cannot open /dev/shm/%s: %s", r->name,
                    strerror(errno));
  }
  struct stat st;
  if (fstat(fd, &st) != 0) {
    const int e = errno;
    close(fd);
    return shm_fail(err, len, PROPRIO_SHM_ESYS, "cannot stat /dev/shm/%s: %s", r->name, strerror(e));
  }
  const size_t size = (size_t)st.st_size;
  if (size < sizeof(proprio_shm_header)) {
    close(fd);
    return shm_fail(err, len, size == 0 ? PROPRIO_SHM_ENOENT : PROPRIO_SHM_ETRUNCATED,
                    size == 0 ? "segment /dev/shm/%s is empty: its writer is still creating it; retry"
                              : "segment /dev/shm/%s is truncated: %zu bytes, smaller than a header",
                    r->name, size);
  }
  void* base = mmap(NULL, size, PROT_READ, MAP_SHARED | MAP_POPULATE, fd, 0);
  close(fd); /* the mapping keeps the object alive */
  if (base == MAP_FAILED) {
    return shm_fail(err, len, PROPRIO_SHM_ESYS, "cannot map /dev/shm/%s: %s", r->name,
                    strerror(errno));
  }
  const proprio_shm_status st_valid = validate((const proprio_shm_header*)base, size, r->name, err, len);
  if (st_valid != PROPRIO_SHM_OK) {
    munmap(base, size);
    return st_valid;
  }
  r->base = (const unsigned char*)base;
  r->map_size = size;
  r->header = (const proprio_shm_header*)base;
  r->generation = shm_load_u64_acquire(&r->header->generation);
  const uint64_t w = shm_load_u64_acquire(&r->header->write_index);
  r->next_frame = w > 0 ? w - 1 : 0;
  r->error[0] = '\0';
  return PROPRIO_SHM_OK;
}

proprio_shm_status proprio_shm_open(const char* name, proprio_shm_reader** out, char* err, size_t len) {
  if (err && len) err[0] = '\0';
  if (!out) return shm_fail(err, len, PROPRIO_SHM_EINVAL, "proprio_shm_open: out is NULL");
  *out = NULL;
  if (!name) name = PROPRIO_SHM_DEFAULT_NAME;
  if (name[0] == '/') ++name;
  if (name[0] == '\0' || strlen(name) >= sizeof(((proprio_shm_reader*)0)->name) || strchr(name, '/')) {
    return shm_fail(err, len, PROPRIO_SHM_EINVAL,
                    "invalid segment name '%s' (one path component, under 255 characters)", name);
  }
  proprio_shm_reader* r = (proprio_shm_reader*)calloc(1, sizeof *r);
  if (!r) return shm_fail(err, len, PROPRIO_SHM_ESYS, "out of memory");
  strcpy(r->name, name);
  const proprio_shm_status st = map_segment(r, err, len);
  if (st != PROPRIO_SHM_OK) {
    free(r);
    return st;
  }
  *out = r;
  return PROPRIO_SHM_OK;
}

void proprio_shm_close(proprio_shm_reader* r) {
  if (!r) return;
  unmap(r);
  free(r);
}

proprio_shm_status proprio_shm_reopen(proprio_shm_reader* r) {
  if (!r) return PROPRIO_SHM_EINVAL;
  unmap(r);
  return map_segment(r, r->error, sizeof r->error);
}

const proprio_shm_header* proprio_shm_header_of(const proprio_shm_reader* r) {
  return r ? r->header : NULL;
}

const char* proprio_shm_last_error(const proprio_shm_reader* r) { return r ? r->error : ""; }

uint64_t proprio_shm_generation(const proprio_shm_reader* r) { return r ? r->generation : 0; }

static const proprio_shm_slot* slot_of(const proprio_shm_reader* r, uint64_t frame) {
  const proprio_shm_header* h = r->header;
  const uint64_t i = frame & (uint64_t)(h->slot_count - 1);
  return (const proprio_shm_slot*)(r->base + h->slots_offset + i * h->slot_size);
}

/* Writer identity checks shared by every read: CLOSED, or a new generation (resync). */
static proprio_shm_status check_identity(proprio_shm_reader* r) {
  const proprio_shm_header* h = r->header;
  const uint64_t g = shm_load_u64_acquire(&h->generation);
  if (g != r->generation) {
    r->generation = g;
    const uint64_t w = shm_load_u64_acquire(&h->write_index);
    r->next_frame = w > 0 ? w - 1 : 0;
    shm_fail(r->error, sizeof r->error, PROPRIO_SHM_RESYNCED,
             "writer of '%s' restarted (pid %u, new generation): resynchronised", r->name,
             shm_load_u32_acquire(&h->writer_pid));
    return PROPRIO_SHM_RESYNCED;
  }
  if (shm_load_u32_acquire(&h->state) == PROPRIO_SHM_STATE_CLOSED) {
    shm_fail(r->error, sizeof r->error, PROPRIO_SHM_CLOSED,
             "writer closed segment '%s': reopen it (proprio_shm_reopen)", r->name);
    return PROPRIO_SHM_CLOSED;
  }
  return PROPRIO_SHM_OK;
}

/* One seqlock-validated copy of frame f. OK, or BUSY when the slot no longer (or not yet)
 * holds f; RESYNCED when the writer restarted during the copy. */
static proprio_shm_status copy_frame(proprio_shm_reader* r, uint64_t f, proprio_shm_frame* out) {
  const proprio_shm_slot* s = slot_of(r, f);
  const uint64_t expect = 2 * f + 2;
  const uint64_t s0 = shm_load_u64_acquire(&s->seq);
  if (s0 != expect) return PROPRIO_SHM_BUSY;
  copy_words(out, &s->frame, sizeof *out);
  __atomic_thread_fence(__ATOMIC_ACQUIRE);
  const uint64_t s1 = shm_load_u64_acquire(&s->seq);
  if (s1 != s0) return PROPRIO_SHM_BUSY;
  if (shm_load_u64_relaxed(&r->header->generation) != r->generation) return check_identity(r);
  return PROPRIO_SHM_OK;
}

proprio_shm_status proprio_shm_read_latest(proprio_shm_reader* r, proprio_shm_frame* out) {
  if (!r || !r->header || !out) return PROPRIO_SHM_EINVAL;
  for (int attempt = 0; attempt < kMaxRetries; ++attempt) {
    const proprio_shm_status id = check_identity(r);
    if (id != PROPRIO_SHM_OK) return id;
    const uint64_t w = shm_load_u64_acquire(&r->header->write_index);
    if (w == 0) return PROPRIO_SHM_NO_FRAME;
    const proprio_shm_status st = copy_frame(r, w - 1, out);
    if (st != PROPRIO_SHM_BUSY) return st;
  }
  return PROPRIO_SHM_BUSY;
}

proprio_shm_status proprio_shm_read_next(proprio_shm_reader* r, proprio_shm_frame* out, uint64_t* lost) {
  if (lost) *lost = 0;
  if (!r || !r->header || !out) return PROPRIO_SHM_EINVAL;
  uint64_t skipped = 0;
  for (int attempt = 0; attempt < kMaxRetries; ++attempt) {
    const proprio_shm_status id = check_identity(r);
    if (id != PROPRIO_SHM_OK) return id;
    const uint64_t w = shm_load_u64_acquire(&r->header->write_index);
    if (r->next_frame > w) r->next_frame = w; /* cannot happen within one generation */
    if (r->next_frame == w) {
      if (lost) *lost = skipped;
      return PROPRIO_SHM_NO_FRAME;
    }
    /* The slot of frame w (being written now) is the slot of w - slot_count, so only the
     * newest slot_count - 1 complete frames are safe to read. */
    const uint64_t window = r->header->slot_count - 1u;
    const uint64_t oldest = w > window ? w - window : 0;
    if (r->next_frame < oldest) {
      skipped += oldest - r->next_frame;
      r->next_frame = oldest;
    }
    const proprio_shm_status st = copy_frame(r, r->next_frame, out);
    if (st == PROPRIO_SHM_OK) {
      ++r->next_frame;
      if (lost) *lost = skipped;
      return PROPRIO_SHM_OK;
    }
    if (st != PROPRIO_SHM_BUSY) return st;
  }
  if (lost) *lost = skipped;
  return PROPRIO_SHM_BUSY;
}

proprio_shm_status proprio_shm_read_topology(proprio_shm_reader* r, proprio_shm_topology* out) {
  if (!r || !r->header || !out) return PROPRIO_SHM_EINVAL;
  const proprio_shm_topology* t =
      (const proprio_shm_topology*)(r->base + r->header->topology_offset);
  for (int attempt = 0; attempt < kMaxRetries; ++attempt) {
    const proprio_shm_status id = check_identity(r);
    if (id != PROPRIO_SHM_OK) return id;
    const uint64_t s0 = shm_load_u64_acquire(&t->seq);
    if (s0 & 1u) continue; /* being written */
    copy_words(out, t, sizeof *out);
    __atomic_thread_fence(__ATOMIC_ACQUIRE);
    if (shm_load_u64_acquire(&t->seq) == s0) return PROPRIO_SHM_OK;
  }
  return PROPRIO_SHM_BUSY;
}

proprio_shm_status proprio_shm_check_writer(proprio_shm_reader* r, int64_t now_ns, int64_t max_age_ns) {
  if (!r || !r->header) return PROPRIO_SHM_EINVAL;
  const proprio_shm_status id = check_identity(r);
  if (id != PROPRIO_SHM_OK) return id;
  if (max_age_ns <= 0) max_age_ns = kDefaultMaxAgeNs;
  if (now_ns == 0) now_ns = monotonic_ns();
  const uint32_t state = shm_load_u32_acquire(&r->header->state);
  const int64_t beat = (int64_t)shm_load_u64_acquire(&r->header->heartbeat_ns);
  if (state != PROPRIO_SHM_STATE_LIVE || now_ns - beat > max_age_ns) {
    shm_fail(r->error, sizeof r->error, PROPRIO_SHM_STALE,
             "writer of '%s' (pid %u) is %s: last heartbeat %.0f ms ago", r->name,
             shm_load_u32_acquire(&r->header->writer_pid),
             state == PROPRIO_SHM_STATE_LIVE ? "not responding" : "still starting",
             (double)(now_ns - beat) / 1e6);
    return PROPRIO_SHM_STALE;
  }
  return PROPRIO_SHM_OK;
}
