// errno -> IoStatus for hidraw, and the node-existence double check.
#include <sys/stat.h>

#include <cerrno>

#include "proprio/drivers/hidapi_transport.hpp"

namespace proprio::drivers {

IoStatus io_status_from_errno(int err) noexcept {
  switch (err) {
    case 0: return IoStatus::ok;
    case ENODEV:
    case EIO:
    case ENXIO:
    case ESHUTDOWN:
    case ENOENT: return IoStatus::disconnected;
    case EAGAIN:
    case EINTR:
    case ETIMEDOUT: return IoStatus::timeout;
    default: return IoStatus::error;
  }
}

bool device_node_gone(const char* path) noexcept {
  if (path == nullptr || *path == '\0') return false;
  struct stat st {};
  return ::stat(path, &st) != 0 && errno == ENOENT;
}

}  // namespace proprio::drivers
