// Lists hidraw nodes with libudev (udev_enumerate on subsystem "hidraw").
#include <cerrno>
#include <cstring>

#include "udev_record.hpp"

namespace proprio::drivers {

std::vector<HidrawUdevRecord> enumerate_hidraw(std::string& error) {
  std::vector<HidrawUdevRecord> out;
  error.clear();
  udev* ctx = udev_new();
  if (ctx == nullptr) {
    error = std::string("cannot use udev: ") + std::strerror(errno);
    return out;
  }
  udev_enumerate* en = udev_enumerate_new(ctx);
  if (en == nullptr || udev_enumerate_add_match_subsystem(en, "hidraw") < 0 ||
      udev_enumerate_scan_devices(en) < 0) {
    error = "cannot list hidraw devices through udev (is /sys mounted?)";
  } else {
    for (udev_list_entry* e = udev_enumerate_get_list_entry(en); e != nullptr; e = udev_list_entry_get_next(e)) {
      udev_device* dev = udev_device_new_from_syspath(ctx, udev_list_entry_get_name(e));
      if (dev == nullptr) continue;  // vanished between scan and read
      out.push_back(detail::record_from_udev(dev));
      udev_device_unref(dev);
    }
  }
  if (en != nullptr) udev_enumerate_unref(en);
  udev_unref(ctx);
  return out;
}

}  // namespace proprio::drivers
