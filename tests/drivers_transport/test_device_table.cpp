// The supported-device table: every entry decodable by a real parser name, unambiguous,
// and matched the way enumeration will see real devices.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>
#include <tuple>

#include "proprio/drivers/device_table.hpp"
#include "proprio/drivers/parser_factory.hpp"
#include "proprio/drivers/protocol.hpp"

namespace pd = proprio::drivers;

namespace {
bool is_parser_name(std::string_view name) {
  const auto names = pd::parser_names();
  return std::find(names.begin(), names.end(), name) != names.end();
}
}  // namespace

TEST(DeviceTable, EveryParserNameIsAFactoryName) {
  for (const auto& e : pd::device_table()) {
    if (e.parser.empty()) {
      EXPECT_FALSE(e.note.empty()) << e.product << ": an entry without parser must say why";
      continue;
    }
    EXPECT_TRUE(is_parser_name(e.parser)) << e.product << " uses unknown parser " << e.parser;
  }
}

TEST(DeviceTable, EveryFactoryNameHasADevice) {
  for (std::string_view name : pd::parser_names()) {
    const auto table = pd::device_table();
    const bool found = std::any_of(table.begin(), table.end(), [&](const auto& e) { return e.parser == name; });
    EXPECT_TRUE(found) << "no device in the table is decoded by " << name;
  }
}

TEST(DeviceTable, NoTwoEntriesMatchTheSameFunction) {
  std::set<std::tuple<int, int, int, int, std::string>> seen;
  for (const auto& e : pd::device_table()) {
    const auto key = std::tuple(int{e.vid}, int{e.pid}, static_cast<int>(e.bus), e.interface_number,
                                std::string(e.product_match));
    EXPECT_TRUE(seen.insert(key).second) << "duplicate entry for " << e.product;
  }
}

TEST(DeviceTable, CatchAllEntriesComeAfterTheirProductSpecificOnes) {
  // match_device returns the first match, so a specific entry after a catch-all is dead.
  const auto table = pd::device_table();
  for (std::size_t i = 0; i < table.size(); ++i) {
    if (!table[i].product_match.empty()) continue;
    for (std::size_t j = i + 1; j < table.size(); ++j) {
      const bool same = table[j].vid == table[i].vid && table[j].pid == table[i].pid &&
                        table[j].bus == table[i].bus && table[j].interface_number == table[i].interface_number;
      EXPECT_FALSE(same) << table[j].product << " is shadowed by " << table[i].product;
    }
  }
}

TEST(DeviceTable, MatchesByIdsBusAndInterface) {
  using pd::Bus;
  const auto* ds4_usb = pd::match_device(0x054c, 0x05c4, Bus::usb, 3, "Sony Interactive Entertainment Wireless Controller");
  const auto* ds4_bt = pd::match_device(0x054c, 0x05c4, Bus::bluetooth, -1, "Wireless Controller");
  ASSERT_NE(ds4_usb, nullptr);
  ASSERT_NE(ds4_bt, nullptr);
  EXPECT_EQ(ds4_usb->parser, "ds4-usb");
  EXPECT_EQ(ds4_bt->parser, "ds4-bt");

  const auto* psvr_sensor = pd::match_device(0x054c, 0x09af, Bus::usb, 4, "Sony PS VR");
  const auto* psvr_control = pd::match_device(0x054c, 0x09af, Bus::usb, 5, "Sony PS VR");
  ASSERT_NE(psvr_sensor, nullptr);
  ASSERT_NE(psvr_control, nullptr);
  EXPECT_EQ(psvr_sensor->parser, "psvr");
  EXPECT_TRUE(psvr_control->parser.empty());
  EXPECT_EQ(pd::match_device(0x054c, 0x09af, Bus::usb, 0, "Sony PS VR"), nullptr) << "audio interface";

  EXPECT_EQ(pd::match_device(0x1532, 0x0300, Bus::usb, 0, "Razer Hydra")->parser, "hydra");
  EXPECT_EQ(pd::match_device(0x057e, 0x2006, Bus::bluetooth, -1, "Joy-Con (L)")->parser, "joycon-left");
  EXPECT_EQ(pd::match_device(0x057e, 0x2006, Bus::usb, 0, "Joy-Con (L)"), nullptr) << "Joy-Cons are Bluetooth";
  EXPECT_EQ(pd::match_device(0x046d, 0xc52b, Bus::usb, 0, "Logitech USB Receiver"), nullptr);
}

TEST(DeviceTable, Lighthouse2300IsToldApartByProductString) {
  using pd::Bus;
  // usbhid names a USB HID "<manufacturer> <product>"; "Valve"/"Index Controller" are the
  // string descriptors in the Index-controller capture's control transfers.
  EXPECT_EQ(pd::match_device(0x28de, 0x2300, Bus::usb, 0, "Valve Index Controller")->parser, "index-controller");
  EXPECT_EQ(pd::match_device(0x28de, 0x2300, Bus::usb, 0, "Valve Corporation Index HMD")->parser, "index-hmd");
  EXPECT_EQ(pd::match_device(0x28de, 0x2300, Bus::usb, 0, "HTC VIVE Pro")->parser, "vive-hmd");
  const auto* other = pd::match_device(0x28de, 0x2300, Bus::usb, 0, "Valve VIVE Tracker");
  ASSERT_NE(other, nullptr);
  EXPECT_TRUE(other->parser.empty()) << "an unknown 2300 product must not be guessed";
  EXPECT_EQ(pd::match_device(0x28de, 0x2300, Bus::usb, 1, "Valve Index HMD"), nullptr) << "lightcap interface";
}

TEST(DeviceTable, WatchmanReceiversDecodeTheirRadioReports) {
  using pd::Bus;
  const auto* wand = pd::match_device(0x28de, 0x2101, Bus::usb, 0, "Valve Software Watchman Dongle");
  const auto* index = pd::match_device(0x28de, 0x2102, Bus::usb, 0, "Valve Software Watchman Dongle");
  ASSERT_NE(wand, nullptr);
  ASSERT_NE(index, nullptr);
  EXPECT_EQ(wand->parser, "watchman-vive-wand");
  EXPECT_EQ(index->parser, "watchman-index-controller");
  EXPECT_TRUE(index->caps.has_inputs);
  // Three radio commands, then range and config reads played in the background.
  const auto& steps = pd::find_protocol(index->parser)->startup;
  ASSERT_EQ(steps.size(), 6u);
  for (std::size_t i = 0; i < steps.size(); ++i) EXPECT_EQ(steps[i].background, i >= 3) << i;
}

TEST(DeviceTable, KnownIdsIncludeNonStreamingFunctions) {
  EXPECT_TRUE(pd::is_known_vendor_product(0x28de, 0x2102));
  EXPECT_TRUE(pd::is_known_vendor_product(0x054c, 0x09af));
  EXPECT_FALSE(pd::is_known_vendor_product(0x054c, 0x0268)) << "Sixaxis is not supported";
}

TEST(DeviceTable, CapabilitiesConvertToSi) {
  const auto* joycon = pd::match_device(0x057e, 0x2007, pd::Bus::bluetooth, -1, "");
  ASSERT_NE(joycon, nullptr);
  const pd::DeviceCapabilities caps = pd::to_capabilities(joycon->caps);
  EXPECT_NEAR(caps.accel_range_mps2, 8.0f * 9.80665f, 1e-3f);
  EXPECT_NEAR(caps.gyro_range_radps, 2000.0f * 3.14159265f / 180.0f, 1e-3f);
  EXPECT_FLOAT_EQ(caps.imu_rate_hz, 200.0f);
  EXPECT_EQ(joycon->role_hint, pd::DeviceRole::right_hand);
  const auto* zcm1 = pd::match_device(0x054c, 0x03d5, pd::Bus::bluetooth, -1, "");
  const auto* zcm2 = pd::match_device(0x054c, 0x0c5e, pd::Bus::bluetooth, -1, "");
  ASSERT_TRUE(zcm1 && zcm2);
  EXPECT_TRUE(zcm1->caps.has_magnetometer);
  EXPECT_FALSE(zcm2->caps.has_magnetometer);
  EXPECT_TRUE(pd::match_device(0x1532, 0x0300, pd::Bus::usb, 0, "")->caps.has_position);
}
