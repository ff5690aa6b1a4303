// libusb for what hidraw cannot do or describe (docs/devices-transport.md):
//  - USB descriptors: string descriptors (manufacturer, product, iSerial) and the active
//    configuration (interfaces, endpoints, bInterval) — hidraw only exposes the HID report
//    descriptor, HID_NAME and HID_UNIQ;
//  - HID class requests on an interface that has no hidraw node (usbhid unbound or the
//    interface claimed by another kernel driver, or a container that passes /dev/bus/usb
//    but not /dev/hidraw*): LibusbTransport claims the interface and speaks GET/SET_REPORT
//    control transfers and interrupt-IN reads itself.
// The request encodings are pure functions, tested against the captured control transfers.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "proprio/drivers/transport.hpp"

struct libusb_context;
struct libusb_device_handle;

namespace proprio::drivers {

// Negative LIBUSB_ERROR_* code -> IoStatus (NO_DEVICE -> disconnected, TIMEOUT -> timeout).
IoStatus io_status_from_libusb(int code) noexcept;

// HID 1.11 section 7.2 report types (the high byte of wValue).
enum class HidReportType : std::uint8_t { input = 1, output = 2, feature = 3 };

// The SETUP packet of a HID class request on one interface.
struct UsbControlSetup {
  std::uint8_t bmRequestType = 0;
  std::uint8_t bRequest = 0;
  std::uint16_t wValue = 0;
  std::uint16_t wIndex = 0;
};

// GET_REPORT (0xA1, 0x01) / SET_REPORT (0x21, 0x09); wValue = type << 8 | report id.
UsbControlSetup hid_get_report_setup(HidReportType type, std::uint8_t report_id, std::uint16_t interface_number) noexcept;
UsbControlSetup hid_set_report_setup(HidReportType type, std::uint8_t report_id, std::uint16_t interface_number) noexcept;
// The bytes a SET_REPORT carries for a hidapi-style buffer (report id first): devices with
// numbered reports take the id in the data stage; report id 0 means "unnumbered" and the
// placeholder byte is not sent.
std::span<const std::uint8_t> set_report_payload(std::span<const std::uint8_t> report) noexcept;

struct UsbEndpointInfo {
  std::uint8_t address = 0;      // bit 7 set = IN
  std::uint8_t attributes = 0;   // bits 0..1: 3 = interrupt
  std::uint16_t max_packet = 0;
  std::uint8_t interval = 0;     // bInterval (frames / 2^(n-1) microframes)
};

struct UsbInterfaceInfo {
  std::uint8_t number = 0;
  std::uint8_t interface_class = 0;  // 3 = HID
  std::vector<UsbEndpointInfo> endpoints;
};

struct UsbDeviceInfo {
  std::uint16_t vid = 0;
  std::uint16_t pid = 0;
  std::string manufacturer;
  std::string product;
  std::string serial;
  std::vector<UsbInterfaceInfo> interfaces;  // of the active configuration
};

// Reads descriptors of the device at usb bus/address (HidrawInfo::usb_busnum/usb_devnum).
// Needs read access to /dev/bus/usb/BBB/DDD (udev/70-proprio.rules grants it).
bool read_usb_info(int busnum, int devnum, UsbDeviceInfo& out, std::string& error);

class LibusbTransport final : public HidTransport {
 public:
  // Claims identity.interface_number on the device at busnum/devnum (detaching a kernel
  // driver while proprio holds it) and uses its first interrupt-IN endpoint for reports.
  static std::unique_ptr<LibusbTransport> open(const DeviceIdentity& identity, int busnum, int devnum,
                                               std::string& error);
  ~LibusbTransport() override;
  LibusbTransport(const LibusbTransport&) = delete;
  LibusbTransport& operator=(const LibusbTransport&) = delete;

  IoResult read_input(std::span<std::uint8_t> buffer, int timeout_ms) noexcept override;
  IoResult get_feature(std::span<std::uint8_t> buffer) noexcept override;
  IoResult send_feature(std::span<const std::uint8_t> report) noexcept override;
  IoResult write_output(std::span<const std::uint8_t> report) noexcept override;
  [[nodiscard]] const DeviceIdentity& identity() const noexcept override { return identity_; }
  [[nodiscard]] const char* last_error() const noexcept override { return last_error_.c_str(); }

 private:
  LibusbTransport(libusb_context* ctx, libusb_device_handle* handle, std::uint8_t in_endpoint,
                  DeviceIdentity identity) noexcept;
  IoResult result(const char* what, int code) noexcept;
  IoResult set_report(HidReportType type, std::span<const std::uint8_t> report) noexcept;

  libusb_context* ctx_ = nullptr;
  libusb_device_handle* handle_ = nullptr;
  std::uint8_t in_endpoint_ = 0;
  DeviceIdentity identity_;
  std::string last_error_;
};

}  // namespace proprio::drivers
