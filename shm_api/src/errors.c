/* Status strings and error formatting for libproprio_shm. */
#include <stdarg.h>
#include <stdio.h>

#include "reader_internal.h"

const char* proprio_shm_status_string(proprio_shm_status status) {
  switch (status) {
    case PROPRIO_SHM_OK: return "ok";
    case PROPRIO_SHM_NO_FRAME: return "no new frame yet";
    case PROPRIO_SHM_RESYNCED: return "writer restarted; reader resynchronised";
    case PROPRIO_SHM_BUSY: return "raced the writer on every retry; try again";
    case PROPRIO_SHM_STALE: return "writer heartbeat is stale (writer hung or dead)";
    case PROPRIO_SHM_CLOSED: return "writer closed the segment; reopen";
    case PROPRIO_SHM_ENOENT: return "no such segment (is propriod running?)";
    case PROPRIO_SHM_EACCES: return "permission denied";
    case PROPRIO_SHM_EMAGIC: return "not a proprio segment (wrong magic)";
    case PROPRIO_SHM_EABI: return "ABI major version mismatch";
    case PROPRIO_SHM_ETRUNCATED: return "segment is truncated";
    case PROPRIO_SHM_ELAYOUT: return "segment layout is inconsistent";
    case PROPRIO_SHM_EINVAL: return "invalid argument";
    case PROPRIO_SHM_ESYS: return "system error";
  }
  return "unknown status";
}

proprio_shm_status shm_fail(char* buf, size_t len, proprio_shm_status status, const char* fmt, ...) {
  if (buf && len > 0) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, len, fmt, ap);
    va_end(ap);
  }
  return status;
}
