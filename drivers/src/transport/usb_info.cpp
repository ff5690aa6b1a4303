// Reads USB descriptors with libusb: strings and the active configuration's interfaces.
#include <libusb.h>

#include "proprio/drivers/libusb_transport.hpp"

namespace proprio::drivers {

namespace {

std::string read_string(libusb_device_handle* h, std::uint8_t index) {
  if (index == 0) return {};
  unsigned char buf[256];
  const int n = libusb_get_string_descriptor_ascii(h, index, buf, sizeof buf);
  return n > 0 ? std::string(reinterpret_cast<const char*>(buf), static_cast<std::size_t>(n)) : std::string();
}

void read_interfaces(const libusb_config_descriptor& config, UsbDeviceInfo& out) {
  for (int i = 0; i < config.bNumInterfaces; ++i) {
    const libusb_interface& intf = config.interface[i];
    if (intf.num_altsetting < 1) continue;
    const libusb_interface_descriptor& alt = intf.altsetting[0];
    UsbInterfaceInfo info;
    info.number = alt.bInterfaceNumber;
    info.interface_class = alt.bInterfaceClass;
    for (int e = 0; e < alt.bNumEndpoints; ++e) {
      const libusb_endpoint_descriptor& ep = alt.endpoint[e];
      info.endpoints.push_back({ep.bEndpointAddress, ep.bmAttributes, ep.wMaxPacketSize, ep.bInterval});
    }
    out.interfaces.push_back(std::move(info));
  }
}

}  // namespace

bool read_usb_info(int busnum, int devnum, UsbDeviceInfo& out, std::string& error) {
  out = UsbDeviceInfo{};
  libusb_context* ctx = nullptr;
  if (const int rc = libusb_init(&ctx); rc < 0) {
    error = std::string("cannot initialise libusb: ") + libusb_strerror(rc);
    return false;
  }
  libusb_device** list = nullptr;
  const ssize_t count = libusb_get_device_list(ctx, &list);
  libusb_device* found = nullptr;
  for (ssize_t i = 0; i < count; ++i) {
    if (libusb_get_bus_number(list[i]) == busnum && libusb_get_device_address(list[i]) == devnum) found = list[i];
  }
  bool ok = false;
  error = "no USB device at bus " + std::to_string(busnum) + " address " + std::to_string(devnum);
  libusb_device_descriptor desc{};
  if (found != nullptr && libusb_get_device_descriptor(found, &desc) == 0) {
    out.vid = desc.idVendor;
    out.pid = desc.idProduct;
    if (libusb_config_descriptor* config = nullptr; libusb_get_active_config_descriptor(found, &config) == 0) {
      read_interfaces(*config, out);
      libusb_free_config_descriptor(config);
    }
    libusb_device_handle* h = nullptr;
    const int rc = libusb_open(found, &h);
    if (rc == 0) {
      out.manufacturer = read_string(h, desc.iManufacturer);
      out.product = read_string(h, desc.iProduct);
      out.serial = read_string(h, desc.iSerialNumber);
      libusb_close(h);
      ok = true;
      error.clear();
    } else {
      error = "cannot open USB device " + std::to_string(busnum) + ":" + std::to_string(devnum) +
              " to read its strings: " + libusb_strerror(rc);
    }
  }
  if (list != nullptr) libusb_free_device_list(list, 1);
  libusb_exit(ctx);
  return ok;
}

}  // namespace proprio::drivers
