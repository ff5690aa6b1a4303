// HID class request encodings (HID 1.11 section 7.2) and libusb status mapping. The
// captured Index HMD start-up shows the same encoding: SET_REPORT bmRequestType 21,
// bRequest 09, wValue 0304 for feature report 0x04 (../shared/data/hid/valve-index).
#include <libusb.h>

#include "proprio/drivers/libusb_transport.hpp"

namespace proprio::drivers {

namespace {
constexpr std::uint8_t kClassInterfaceIn = 0xA1;   // device-to-host | class | interface
constexpr std::uint8_t kClassInterfaceOut = 0x21;  // host-to-device | class | interface
constexpr std::uint8_t kGetReport = 0x01;
constexpr std::uint8_t kSetReport = 0x09;

std::uint16_t report_value(HidReportType type, std::uint8_t report_id) noexcept {
  return static_cast<std::uint16_t>(static_cast<unsigned>(type) << 8 | report_id);
}
}  // namespace

UsbControlSetup hid_get_report_setup(HidReportType type, std::uint8_t report_id, std::uint16_t interface_number) noexcept {
  return {kClassInterfaceIn, kGetReport, report_value(type, report_id), interface_number};
}

UsbControlSetup hid_set_report_setup(HidReportType type, std::uint8_t report_id, std::uint16_t interface_number) noexcept {
  return {kClassInterfaceOut, kSetReport, report_value(type, report_id), interface_number};
}

std::span<const std::uint8_t> set_report_payload(std::span<const std::uint8_t> report) noexcept {
  if (!report.empty() && report[0] == 0) return report.subspan(1);
  return report;
}

IoStatus io_status_from_libusb(int code) noexcept {
  if (code >= 0) return IoStatus::ok;
  switch (code) {
    case LIBUSB_ERROR_NO_DEVICE:
    case LIBUSB_ERROR_NOT_FOUND:
    case LIBUSB_ERROR_IO: return IoStatus::disconnected;
    case LIBUSB_ERROR_TIMEOUT:
    case LIBUSB_ERROR_INTERRUPTED: return IoStatus::timeout;
    default: return IoStatus::error;  // PIPE (stall), ACCESS, BUSY, OVERFLOW, ...
  }
}

}  // namespace proprio::drivers
