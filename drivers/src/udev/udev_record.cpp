// Thin libudev glue: copies strings out of udev_device objects; no decisions here.
#include "udev_record.hpp"

namespace proprio::drivers::detail {

namespace {
std::string str(const char* s) { return s != nullptr ? std::string(s) : std::string(); }
}  // namespace

HidrawUdevRecord record_from_udev(udev_device* hidraw) {
  HidrawUdevRecord r;
  r.devnode = str(udev_device_get_devnode(hidraw));
  r.syspath = str(udev_device_get_syspath(hidraw));
  // Parents are owned by the child device; they must not be unref'd.
  if (udev_device* hid = udev_device_get_parent_with_subsystem_devtype(hidraw, "hid", nullptr)) {
    r.hid_sysname = str(udev_device_get_sysname(hid));
    for (udev_list_entry* e = udev_device_get_properties_list_entry(hid); e != nullptr;
         e = udev_list_entry_get_next(e)) {
      r.hid.emplace_back(str(udev_list_entry_get_name(e)), str(udev_list_entry_get_value(e)));
    }
  }
  if (udev_device* intf = udev_device_get_parent_with_subsystem_devtype(hidraw, "usb", "usb_interface")) {
    r.usb_interface_number = str(udev_device_get_sysattr_value(intf, "bInterfaceNumber"));
  }
  if (udev_device* usb = udev_device_get_parent_with_subsystem_devtype(hidraw, "usb", "usb_device")) {
    r.usb_serial = str(udev_device_get_sysattr_value(usb, "serial"));
    r.usb_busnum = str(udev_device_get_sysattr_value(usb, "busnum"));
    r.usb_devnum = str(udev_device_get_sysattr_value(usb, "devnum"));
  }
  return r;
}

}  // namespace proprio::drivers::detail
