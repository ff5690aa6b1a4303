// Parsing udev's strings about hidraw nodes. The records below are written in the exact
// formats the kernel and udevadm produce (hid-core.c hid_uevent: HID_ID=%04X:%08X:%08X,
// MODALIAS=hid:b%04Xg%04Xv%08Xp%08X; sysfs hid names %04X:%04X:%04X.%04X; usbhid HID_PHYS
// "<path>/input<n>"), with IDs from ../shared/docs/devices.md and the Index controller's
// serial string from its USB capture. They were not dumped from a machine here (CI has no USB).
#include <gtest/gtest.h>

#include "proprio/drivers/enumerate.hpp"

namespace pd = proprio::drivers;

namespace {

// `udevadm info /sys/class/hidraw/hidraw2/device` for a DualShock 4 paired over Bluetooth.
constexpr std::string_view kDs4BtHid =
    "P: /devices/pci0000:00/0000:00:14.0/usb1/1-7/1-7:1.0/bluetooth/hci0/hci0:256/0005:054C:05C4.0004\n"
    "M: 0005:054C:05C4.0004\n"
    "E: DEVPATH=/devices/pci0000:00/0000:00:14.0/usb1/1-7/1-7:1.0/bluetooth/hci0/hci0:256/0005:054C:05C4.0004\n"
    "E: SUBSYSTEM=hid\n"
    "E: DRIVER=playstation\n"
    "E: HID_ID=0005:0000054C:000005C4\n"
    "E: HID_NAME=Wireless Controller\n"
    "E: HID_PHYS=9c:b6:d0:11:22:33\n"
    "E: HID_UNIQ=a4:53:85:aa:bb:cc\n"
    "E: MODALIAS=hid:b0005g0000v0000054Cp000005C4\n";

// The uevent file of the hid parent of an Index controller on a cable (no "E: " prefixes).
constexpr std::string_view kIndexControllerUevent =
    "DRIVER=hid-generic\n"
    "HID_ID=0003:000028DE:00002300\n"
    "HID_NAME=Valve Index Controller\n"
    "HID_PHYS=usb-0000:00:14.0-3/input0\n"
    "HID_UNIQ=LHR-EA80BDA9\n"
    "MODALIAS=hid:b0003g0001v000028DEp00002300\n";

}  // namespace

TEST(UdevProperties, ParsesUdevadmAndUeventText) {
  const pd::UdevProperties bt = pd::parse_udev_properties(kDs4BtHid);
  EXPECT_EQ(pd::find_property(bt, "HID_ID"), "0005:0000054C:000005C4");
  EXPECT_EQ(pd::find_property(bt, "HID_UNIQ"), "a4:53:85:aa:bb:cc");
  EXPECT_EQ(pd::find_property(bt, "DEVPATH").substr(0, 13), "/devices/pci0");
  EXPECT_TRUE(pd::find_property(bt, "P").empty()) << "P:/M: lines are not properties";
  EXPECT_TRUE(pd::find_property(bt, "MISSING").empty());

  const pd::UdevProperties usb = pd::parse_udev_properties(kIndexControllerUevent);
  EXPECT_EQ(pd::find_property(usb, "HID_NAME"), "Valve Index Controller");
  EXPECT_EQ(usb.size(), 6u);
  EXPECT_TRUE(pd::parse_udev_properties("garbage without equals\n=novalue\n\r\n").empty());
}

TEST(UdevProperties, HidIdAndSysnameCarryBusAndIds) {
  pd::Bus bus{};
  std::uint16_t vid = 0, pid = 0;
  ASSERT_TRUE(pd::parse_hid_id("0005:0000054C:000005C4", bus, vid, pid));
  EXPECT_EQ(bus, pd::Bus::bluetooth);
  EXPECT_EQ(vid, 0x054c);
  EXPECT_EQ(pid, 0x05c4);
  ASSERT_TRUE(pd::parse_hid_sysname("0003:28DE:2300.0007", bus, vid, pid));
  EXPECT_EQ(bus, pd::Bus::usb);
  EXPECT_EQ(vid, 0x28de);
  EXPECT_EQ(pid, 0x2300);

  EXPECT_FALSE(pd::parse_hid_id("0018:000004F3:00003195", bus, vid, pid)) << "I2C bus is not supported";
  EXPECT_FALSE(pd::parse_hid_id("0003:0001054C:000005C4", bus, vid, pid)) << "vendor > 16 bit";
  EXPECT_FALSE(pd::parse_hid_id("0003:054C", bus, vid, pid));
  EXPECT_FALSE(pd::parse_hid_id("", bus, vid, pid));
  EXPECT_FALSE(pd::parse_hid_id("0003:zz4C:05C4", bus, vid, pid));
  EXPECT_FALSE(pd::parse_hid_sysname("0003:28DE:2300", bus, vid, pid)) << "no instance suffix";
}

TEST(UdevProperties, InterfaceFromHidPhys) {
  EXPECT_EQ(pd::interface_from_hid_phys("usb-0000:00:14.0-2/input4"), 4);
  EXPECT_EQ(pd::interface_from_hid_phys("usb-0000:00:14.0-2/input12"), 12);
  EXPECT_EQ(pd::interface_from_hid_phys("9c:b6:d0:11:22:33"), -1);
  EXPECT_EQ(pd::interface_from_hid_phys("usb-0000:00:14.0-2/input"), -1);
  EXPECT_EQ(pd::interface_from_hid_phys("usb-0000:00:14.0-2/inputx"), -1);
}

TEST(UdevProperties, BluetoothRecordBecomesADs4Bt) {
  pd::HidrawUdevRecord r;
  r.devnode = "/dev/hidraw2";
  r.hid_sysname = "0005:054C:05C4.0004";
  r.hid = pd::parse_udev_properties(kDs4BtHid);
  pd::HidrawInfo info;
  std::string error;
  ASSERT_TRUE(pd::parse_hidraw_record(r, info, error)) << error;
  EXPECT_EQ(info.bus, pd::Bus::bluetooth);
  EXPECT_EQ(info.interface_number, -1);
  EXPECT_EQ(info.serial, "a4:53:85:aa:bb:cc");
  EXPECT_EQ(info.usb_busnum, -1);

  const pd::EnumeratedDevice dev = pd::classify(info);
  ASSERT_NE(dev.entry, nullptr);
  EXPECT_EQ(dev.entry->parser, "ds4-bt");
  const pd::DeviceIdentity id = pd::make_identity(dev);
  EXPECT_EQ(id.name, "ds4-bt");
  EXPECT_EQ(id.path, "/dev/hidraw2");
  EXPECT_EQ(id.serial, "a4:53:85:aa:bb:cc");
  EXPECT_EQ(id.bus, pd::Bus::bluetooth);
}

TEST(UdevProperties, UsbRecordUsesInterfaceAttributeAndUsbSerialFallback) {
  pd::HidrawUdevRecord r;
  r.devnode = "/dev/hidraw5";
  r.hid_sysname = "0003:28DE:2300.0009";
  r.hid = pd::parse_udev_properties(kIndexControllerUevent);
  r.usb_interface_number = "00";
  r.usb_busnum = "1";
  r.usb_devnum = "14";
  pd::HidrawInfo info;
  std::string error;
  ASSERT_TRUE(pd::parse_hidraw_record(r, info, error)) << error;
  EXPECT_EQ(info.interface_number, 0);
  EXPECT_EQ(info.usb_busnum, 1);
  EXPECT_EQ(info.usb_devnum, 14);
  EXPECT_EQ(info.serial, "LHR-EA80BDA9");
  EXPECT_EQ(pd::classify(info).entry->parser, "index-controller");

  // No HID_UNIQ: the usb_device serial attribute is used; bInterfaceNumber is hex ("0a").
  r.hid = {{"HID_ID", "0003:0000054C:000009AF"}, {"HID_NAME", "Sony PS VR"}, {"HID_PHYS", "usb-x/input9"}};
  r.usb_serial = "PSVR0001";
  r.usb_interface_number = "04";
  ASSERT_TRUE(pd::parse_hidraw_record(r, info, error)) << error;
  EXPECT_EQ(info.serial, "PSVR0001");
  EXPECT_EQ(info.interface_number, 4) << "sysfs attribute wins over HID_PHYS";
  EXPECT_EQ(pd::classify(info).entry->parser, "psvr");
  r.usb_interface_number = "0a";
  ASSERT_TRUE(pd::parse_hidraw_record(r, info, error));
  EXPECT_EQ(info.interface_number, 10);
  r.usb_interface_number.clear();
  ASSERT_TRUE(pd::parse_hidraw_record(r, info, error));
  EXPECT_EQ(info.interface_number, 9) << "falls back to HID_PHYS";
}

TEST(UdevProperties, RecordWithoutIdsIsRejectedWithAReason) {
  pd::HidrawUdevRecord r;
  r.devnode = "/dev/hidraw9";
  r.hid_sysname = "not-a-hid-name";
  pd::HidrawInfo info;
  std::string error;
  EXPECT_FALSE(pd::parse_hidraw_record(r, info, error));
  EXPECT_NE(error.find("/dev/hidraw9"), std::string::npos) << error;
  EXPECT_NE(error.find("not-a-hid-name"), std::string::npos) << error;

  // HID_ID unusable but the sysname is fine: the sysname is used.
  r.hid = {{"HID_ID", "garbage"}};
  r.hid_sysname = "0005:057E:2006.000A";
  ASSERT_TRUE(pd::parse_hidraw_record(r, info, error)) << error;
  EXPECT_EQ(pd::classify(info).entry->parser, "joycon-left");
}

TEST(UdevProperties, StableKeyPrefersSerialThenPhysicalPath) {
  pd::HidrawInfo info;
  info.vid = 0x054c;
  info.pid = 0x05c4;
  info.devnode = "/dev/hidraw3";
  info.hid_phys = "usb-0000:00:14.0-2/input3";
  info.interface_number = 3;
  EXPECT_EQ(pd::stable_key(info), "054c:05c4/usb-0000:00:14.0-2/input3/if3");
  info.serial = "a4:53:85:aa:bb:cc";
  EXPECT_EQ(pd::stable_key(info), "054c:05c4/a4:53:85:aa:bb:cc/if3");
  info.devnode = "/dev/hidraw7";
  EXPECT_EQ(pd::stable_key(info), "054c:05c4/a4:53:85:aa:bb:cc/if3") << "node number must not matter";
}
