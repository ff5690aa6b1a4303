// The only decisions inside the thin hidapi/libusb transports: how OS and libusb errors map
// to IoStatus, and how HID class requests are encoded for libusb control transfers.
#include <gtest/gtest.h>

#include <libusb.h>

#include <array>
#include <cerrno>

#include "proprio/drivers/hidapi_transport.hpp"
#include "proprio/drivers/libusb_transport.hpp"

namespace pd = proprio::drivers;

TEST(TransportMapping, ErrnoFromHidraw) {
  // hidraw returns EIO on reads after an unplug and ENODEV on a stale fd (hidraw.c).
  EXPECT_EQ(pd::io_status_from_errno(EIO), pd::IoStatus::disconnected);
  EXPECT_EQ(pd::io_status_from_errno(ENODEV), pd::IoStatus::disconnected);
  EXPECT_EQ(pd::io_status_from_errno(ENXIO), pd::IoStatus::disconnected);
  EXPECT_EQ(pd::io_status_from_errno(EAGAIN), pd::IoStatus::timeout);
  EXPECT_EQ(pd::io_status_from_errno(EINTR), pd::IoStatus::timeout);
  EXPECT_EQ(pd::io_status_from_errno(EPIPE), pd::IoStatus::error) << "a stall is retried, not a disconnect";
  EXPECT_EQ(pd::io_status_from_errno(EACCES), pd::IoStatus::error);
  EXPECT_EQ(pd::io_status_from_errno(0), pd::IoStatus::ok);
}

TEST(TransportMapping, LibusbCodes) {
  EXPECT_EQ(pd::io_status_from_libusb(LIBUSB_ERROR_NO_DEVICE), pd::IoStatus::disconnected);
  EXPECT_EQ(pd::io_status_from_libusb(LIBUSB_ERROR_TIMEOUT), pd::IoStatus::timeout);
  EXPECT_EQ(pd::io_status_from_libusb(LIBUSB_ERROR_PIPE), pd::IoStatus::error);
  EXPECT_EQ(pd::io_status_from_libusb(LIBUSB_ERROR_ACCESS), pd::IoStatus::error);
  EXPECT_EQ(pd::io_status_from_libusb(12), pd::IoStatus::ok) << "positive = bytes transferred";
}

TEST(TransportMapping, NodeGoneCheck) {
  EXPECT_TRUE(pd::device_node_gone("/dev/hidraw-does-not-exist-42"));
  EXPECT_FALSE(pd::device_node_gone("/dev/null"));
  EXPECT_FALSE(pd::device_node_gone(""));
  EXPECT_FALSE(pd::device_node_gone(nullptr));
}

TEST(TransportMapping, HidClassRequestsMatchTheCapturedIndexStartup) {
  // ../shared/data/hid/valve-index/index-hmd-28de-2300-control.txt:
  //   OUT bmRequestType=21 bRequest=09 wValue=0304 wIndex=0000 (SET_REPORT feature 0x04)
  //   IN  bmRequestType=a1 bRequest=01 wValue=0310 wIndex=0000 (GET_REPORT feature 0x10)
  const pd::UsbControlSetup set = pd::hid_set_report_setup(pd::HidReportType::feature, 0x04, 0);
  EXPECT_EQ(set.bmRequestType, 0x21);
  EXPECT_EQ(set.bRequest, 0x09);
  EXPECT_EQ(set.wValue, 0x0304);
  EXPECT_EQ(set.wIndex, 0x0000);
  const pd::UsbControlSetup get = pd::hid_get_report_setup(pd::HidReportType::feature, 0x10, 0);
  EXPECT_EQ(get.bmRequestType, 0xa1);
  EXPECT_EQ(get.bRequest, 0x01);
  EXPECT_EQ(get.wValue, 0x0310);
  // Output report 0x23 to the PS VR control interface 5.
  const pd::UsbControlSetup out = pd::hid_set_report_setup(pd::HidReportType::output, 0x23, 5);
  EXPECT_EQ(out.wValue, 0x0223);
  EXPECT_EQ(out.wIndex, 5);
}

TEST(TransportMapping, UnnumberedReportsDropThePlaceholderId) {
  const std::array<std::uint8_t, 4> numbered{0x04, 0x00, 0x00, 0x00};
  EXPECT_EQ(pd::set_report_payload(numbered).size(), 4u);
  const std::array<std::uint8_t, 4> unnumbered{0x00, 0x01, 0x02, 0x03};  // Hydra's report id 0
  const auto payload = pd::set_report_payload(unnumbered);
  ASSERT_EQ(payload.size(), 3u);
  EXPECT_EQ(payload[0], 0x01);
  EXPECT_TRUE(pd::set_report_payload({}).empty());
}

TEST(TransportOpen, MissingHidrawNodeGivesOneLineError) {
  pd::DeviceIdentity id;
  id.path = "/dev/hidraw-proprio-test-missing";
  std::string error;
  EXPECT_EQ(pd::HidapiTransport::open(id, error), nullptr);
  EXPECT_EQ(error.rfind("cannot open /dev/hidraw-proprio-test-missing: ", 0), 0u) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
}

TEST(TransportOpen, LibusbRefusesBadTargetsWithOneLineErrors) {
  pd::DeviceIdentity id;
  id.path = "/dev/hidraw-proprio-test";
  std::string error;
  EXPECT_EQ(pd::LibusbTransport::open(id, 1, 1, error), nullptr) << "no interface number";
  EXPECT_EQ(error, "/dev/hidraw-proprio-test: libusb needs a USB interface number");
  id.interface_number = 0;
  EXPECT_EQ(pd::LibusbTransport::open(id, 250, 250, error), nullptr);  // bus 250 does not exist
  EXPECT_FALSE(error.empty());
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  pd::UsbDeviceInfo info;
  EXPECT_FALSE(pd::read_usb_info(250, 250, info, error));
  EXPECT_FALSE(error.empty());
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
}
