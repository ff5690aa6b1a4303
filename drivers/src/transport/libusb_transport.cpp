// HidTransport over libusb for HID interfaces without a usable hidraw node: claims the
// interface and speaks the HID class requests itself (usb_requests.cpp has the encodings).
#include "proprio/drivers/libusb_transport.hpp"

#include <libusb.h>

namespace proprio::drivers {

namespace {
constexpr unsigned kControlTimeoutMs = 1000;
constexpr std::uint8_t kTransferTypeMask = 0x03;
constexpr std::uint8_t kInterruptTransfer = 0x03;

// The first interrupt-IN endpoint of `interface_number`, or 0.
std::uint8_t find_interrupt_in(libusb_device* dev, int interface_number) {
  libusb_config_descriptor* config = nullptr;
  if (libusb_get_active_config_descriptor(dev, &config) != 0) return 0;
  std::uint8_t found = 0;
  for (int i = 0; i < config->bNumInterfaces && found == 0; ++i) {
    const libusb_interface& intf = config->interface[i];
    if (intf.num_altsetting < 1 || intf.altsetting[0].bInterfaceNumber != interface_number) continue;
    for (int e = 0; e < intf.altsetting[0].bNumEndpoints; ++e) {
      const libusb_endpoint_descriptor& ep = intf.altsetting[0].endpoint[e];
      if ((ep.bEndpointAddress & LIBUSB_ENDPOINT_IN) != 0 && (ep.bmAttributes & kTransferTypeMask) == kInterruptTransfer) {
        found = ep.bEndpointAddress;
        break;
      }
    }
  }
  libusb_free_config_descriptor(config);
  return found;
}

libusb_device_handle* open_at(libusb_context* ctx, int busnum, int devnum, std::uint8_t& in_ep, int interface_number) {
  libusb_device** list = nullptr;
  const ssize_t count = libusb_get_device_list(ctx, &list);
  libusb_device_handle* handle = nullptr;
  for (ssize_t i = 0; i < count && handle == nullptr; ++i) {
    if (libusb_get_bus_number(list[i]) != busnum || libusb_get_device_address(list[i]) != devnum) continue;
    in_ep = find_interrupt_in(list[i], interface_number);
    if (libusb_open(list[i], &handle) != 0) handle = nullptr;
  }
  if (list != nullptr) libusb_free_device_list(list, 1);
  return handle;
}
}  // namespace

LibusbTransport::LibusbTransport(libusb_context* ctx, libusb_device_handle* handle, std::uint8_t in_endpoint,
                                 DeviceIdentity identity) noexcept
    : ctx_(ctx), handle_(handle), in_endpoint_(in_endpoint), identity_(std::move(identity)) {}

LibusbTransport::~LibusbTransport() {
  if (handle_ != nullptr) {
    libusb_release_interface(handle_, identity_.interface_number);
    libusb_close(handle_);  // auto-detach re-attaches the kernel driver here
  }
  if (ctx_ != nullptr) libusb_exit(ctx_);
}

std::unique_ptr<LibusbTransport> LibusbTransport::open(const DeviceIdentity& identity, int busnum, int devnum,
                                                       std::string& error) {
  if (identity.interface_number < 0) {
    error = identity.path + ": libusb needs a USB interface number";
    return nullptr;
  }
  libusb_context* ctx = nullptr;
  if (const int rc = libusb_init(&ctx); rc < 0) {
    error = std::string("cannot initialise libusb: ") + libusb_strerror(rc);
    return nullptr;
  }
  std::uint8_t in_ep = 0;
  libusb_device_handle* handle = open_at(ctx, busnum, devnum, in_ep, identity.interface_number);
  if (handle == nullptr || in_ep == 0) {
    error = "cannot open USB device " + std::to_string(busnum) + ":" + std::to_string(devnum) +
            (handle == nullptr ? " (gone, or no access to /dev/bus/usb)" : " (interface has no interrupt-IN endpoint)");
    if (handle != nullptr) libusb_close(handle);
    libusb_exit(ctx);
    return nullptr;
  }
  libusb_set_auto_detach_kernel_driver(handle, 1);
  if (const int rc = libusb_claim_interface(handle, identity.interface_number); rc < 0) {
    error = "cannot claim USB interface " + std::to_string(identity.interface_number) + ": " + libusb_strerror(rc);
    libusb_close(handle);
    libusb_exit(ctx);
    return nullptr;
  }
  error.clear();
  return std::unique_ptr<LibusbTransport>(new LibusbTransport(ctx, handle, in_ep, identity));
}

IoResult LibusbTransport::result(const char* what, int code) noexcept {
  const IoStatus status = io_status_from_libusb(code);
  if (status != IoStatus::ok && status != IoStatus::timeout) {
    try {
      last_error_ = std::string(what) + " on USB interface " + std::to_string(identity_.interface_number) + ": " +
                    libusb_strerror(code);
    } catch (...) {
      last_error_.clear();
    }
  }
  return {status, code > 0 ? static_cast<std::size_t>(code) : 0};
}

IoResult LibusbTransport::read_input(std::span<std::uint8_t> buffer, int timeout_ms) noexcept {
  int transferred = 0;
  const int rc = libusb_interrupt_transfer(handle_, in_endpoint_, buffer.data(), static_cast<int>(buffer.size()),
                                           &transferred, static_cast<unsigned>(timeout_ms < 0 ? 0 : timeout_ms));
  if (rc < 0) return result("interrupt read", rc);
  return {IoStatus::ok, static_cast<std::size_t>(transferred)};
}

IoResult LibusbTransport::get_feature(std::span<std::uint8_t> buffer) noexcept {
  if (buffer.empty()) return {IoStatus::error, 0};
  const std::uint8_t id = buffer[0];
  const UsbControlSetup s = hid_get_report_setup(HidReportType::feature, id,
                                                 static_cast<std::uint16_t>(identity_.interface_number));
  // Unnumbered reports (id 0) come back without an id byte; keep hidapi's layout (id first).
  std::span<std::uint8_t> data = id == 0 ? buffer.subspan(1) : buffer;
  const int rc = libusb_control_transfer(handle_, s.bmRequestType, s.bRequest, s.wValue, s.wIndex, data.data(),
                                         static_cast<std::uint16_t>(data.size()), kControlTimeoutMs);
  if (rc < 0) return result("GET_REPORT(feature)", rc);
  return {IoStatus::ok, static_cast<std::size_t>(rc) + (id == 0 ? 1u : 0u)};
}

IoResult LibusbTransport::set_report(HidReportType type, std::span<const std::uint8_t> report) noexcept {
  if (report.empty()) return {IoStatus::error, 0};
  const UsbControlSetup s = hid_set_report_setup(type, report[0], static_cast<std::uint16_t>(identity_.interface_number));
  const std::span<const std::uint8_t> data = set_report_payload(report);
  // libusb takes a non-const buffer for both directions; OUT transfers do not write to it.
  const int rc = libusb_control_transfer(handle_, s.bmRequestType, s.bRequest, s.wValue, s.wIndex,
                                         const_cast<unsigned char*>(data.data()),
                                         static_cast<std::uint16_t>(data.size()), kControlTimeoutMs);
  if (rc < 0) return result("SET_REPORT", rc);
  return {IoStatus::ok, report.size()};
}

IoResult LibusbTransport::send_feature(std::span<const std::uint8_t> report) noexcept {
  return set_report(HidReportType::feature, report);
}

IoResult LibusbTransport::write_output(std::span<const std::uint8_t> report) noexcept {
  return set_report(HidReportType::output, report);
}

}  // namespace proprio::drivers
