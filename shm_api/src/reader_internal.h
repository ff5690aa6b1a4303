/* Internal to libproprio_shm: the reader handle and the atomic access helpers. */
#ifndef PROPRIO_SHM_READER_INTERNAL_H
#define PROPRIO_SHM_READER_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include "proprio/shm.h"

struct proprio_shm_reader {
  char name[256];
  const unsigned char* base; /* PROT_READ mapping; never written */
  size_t map_size;
  const proprio_shm_header* header;
  uint64_t generation; /* generation this reader is synchronised to */
  uint64_t next_frame; /* read_next cursor */
  char error[256];
};

static inline uint64_t shm_load_u64_acquire(const void* p) {
  return __atomic_load_n((const uint64_t*)p, __ATOMIC_ACQUIRE);
}
static inline uint64_t shm_load_u64_relaxed(const void* p) {
  return __atomic_load_n((const uint64_t*)p, __ATOMIC_RELAXED);
}
static inline uint32_t shm_load_u32_acquire(const void* p) {
  return __atomic_load_n((const uint32_t*)p, __ATOMIC_ACQUIRE);
}

/* Formats into reader->error (or an external buffer) and returns `status`. */
proprio_shm_status shm_fail(char* buf, size_t len, proprio_shm_status status, const char* fmt, ...)
    __attribute__((format(printf, 4, 5)));

#endif
