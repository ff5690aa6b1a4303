// `proprio devices` diagnoses: pure function of enumerated info, access and rule presence.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <fstream>

#include "proprio/drivers/diagnose.hpp"
#include "proprio_test/temp_dir.hpp"

namespace pd = proprio::drivers;

namespace {

pd::EnumeratedDevice index_hmd() {
  pd::HidrawInfo info;
  info.devnode = "/dev/hidraw3";
  info.bus = pd::Bus::usb;
  info.vid = 0x28de;
  info.pid = 0x2300;
  info.interface_number = 0;
  info.hid_name = "Valve Corporation Index HMD";
  info.serial = "LHR-12345678";
  return pd::classify(info);
}

pd::AccessCheck denied() { return {false, false, EACCES}; }
pd::AccessCheck granted() { return {true, true, 0}; }

}  // namespace

TEST(Diagnose, PermissionDeniedWithoutRulesSaysInstallThem) {
  const pd::Diagnosis d = pd::diagnose(index_hmd(), denied(), pd::RuleCheck{}, 1000);
  EXPECT_EQ(d.verdict, pd::Verdict::no_permission);
  EXPECT_EQ(d.line.rfind("hidraw3 is a Valve Index HMD but uid 1000 cannot open it: install udev/70-proprio.rules", 0), 0u)
      << d.line;
  EXPECT_EQ(d.line.find('\n'), std::string::npos);
}

TEST(Diagnose, PermissionDeniedWithRulesInstalledSaysReplugOrTrigger) {
  const pd::Diagnosis d = pd::diagnose(index_hmd(), denied(), pd::RuleCheck{"/etc/udev/rules.d/70-proprio.rules"}, 1001);
  EXPECT_EQ(d.verdict, pd::Verdict::no_permission);
  EXPECT_NE(d.line.find("uid 1001 cannot open it"), std::string::npos) << d.line;
  EXPECT_NE(d.line.find("/etc/udev/rules.d/70-proprio.rules"), std::string::npos) << d.line;
  EXPECT_NE(d.line.find("udevadm trigger"), std::string::npos) << d.line;
  EXPECT_EQ(d.line.find("install udev/"), std::string::npos) << "must not tell to install what is installed";
}

TEST(Diagnose, ReadOnlyAccessIsNotEnough) {
  const pd::Diagnosis d = pd::diagnose(index_hmd(), pd::AccessCheck{true, false, EACCES}, pd::RuleCheck{}, 1000);
  EXPECT_EQ(d.verdict, pd::Verdict::no_permission);
  EXPECT_NE(d.line.find("can only read it"), std::string::npos) << d.line;
}

TEST(Diagnose, ReadyDeviceNamesParserBusAndSerial) {
  const pd::Diagnosis d = pd::diagnose(index_hmd(), granted(), pd::RuleCheck{}, 1000);
  EXPECT_EQ(d.verdict, pd::Verdict::ready);
  EXPECT_EQ(d.line, "hidraw3 is a Valve Index HMD (index-hmd, usb, serial LHR-12345678): ready");
}

TEST(Diagnose, VanishedNodeSaysReplug) {
  const pd::Diagnosis d = pd::diagnose(index_hmd(), pd::AccessCheck{false, false, ENODEV}, pd::RuleCheck{}, 1000);
  EXPECT_EQ(d.verdict, pd::Verdict::gone);
  EXPECT_NE(d.line.find("disappeared"), std::string::npos) << d.line;
}

TEST(Diagnose, RecognisedWithoutDecoderSaysWhy) {
  pd::HidrawInfo info;
  info.devnode = "/dev/hidraw6";
  info.vid = 0x28de;  // 28de:2300 with a product string no entry knows (a tracker?)
  info.pid = 0x2300;
  info.interface_number = 0;
  info.hid_name = "Valve Software Something New";
  const pd::Diagnosis d = pd::diagnose(pd::classify(info), granted(), pd::RuleCheck{}, 1000);
  EXPECT_EQ(d.verdict, pd::Verdict::no_decoder);
  EXPECT_NE(d.line.find("hidraw6 is a Valve Lighthouse device"), std::string::npos) << d.line;
  EXPECT_NE(d.line.find("unrecognised product string"), std::string::npos) << d.line;
}

TEST(Diagnose, OtherInterfaceAndUnsupportedDevices) {
  pd::HidrawInfo info;
  info.devnode = "/dev/hidraw4";
  info.vid = 0x054c;
  info.pid = 0x09af;
  info.interface_number = 0;
  pd::Diagnosis d = pd::diagnose(pd::classify(info), granted(), pd::RuleCheck{}, 1000);
  EXPECT_EQ(d.verdict, pd::Verdict::other_function);
  EXPECT_NE(d.line.find("another function of a Sony PS VR"), std::string::npos) << d.line;
  EXPECT_NE(d.line.find("054c:09af usb interface 0"), std::string::npos) << d.line;

  info.vid = 0x046d;
  info.pid = 0xc52b;
  info.hid_name = "Logitech USB Receiver";
  d = pd::diagnose(pd::classify(info), denied(), pd::RuleCheck{}, 1000);
  EXPECT_EQ(d.verdict, pd::Verdict::unsupported);
  EXPECT_EQ(d.line, "hidraw4 is Logitech USB Receiver (046d:c52b usb interface 0), not a supported device");
}

TEST(Diagnose, ArticleFollowsTheProductName) {
  pd::HidrawInfo info;
  info.devnode = "/dev/hidraw1";
  info.bus = pd::Bus::bluetooth;
  info.vid = 0x057e;
  info.pid = 0x2006;
  const pd::Diagnosis d = pd::diagnose(pd::classify(info), denied(), pd::RuleCheck{}, 1000);
  EXPECT_EQ(d.line.rfind("hidraw1 is a Nintendo Joy-Con (L) but uid 1000", 0), 0u) << d.line;
}

TEST(Diagnose, NoDeviceLine) {
  EXPECT_EQ(pd::no_supported_device_line(0).rfind("no supported device found", 0), 0u);
  EXPECT_NE(pd::no_supported_device_line(3).find("3 other HID devices"), std::string::npos);
}

TEST(Diagnose, FindRulesLooksInEachDirectoryInOrder) {
  const proprio::test::TempDir tmp("proprio-rules");
  const std::filesystem::path root = tmp.path();
  std::filesystem::create_directories(root / "etc");
  std::filesystem::create_directories(root / "lib");
  const std::string etc = (root / "etc").string(), lib = (root / "lib").string();
  const std::string_view dirs[] = {etc, lib};
  EXPECT_TRUE(pd::find_rules(dirs).installed_path.empty());
  std::ofstream(root / "lib" / "70-proprio.rules") << "# test\n";
  EXPECT_EQ(pd::find_rules(dirs).installed_path, (root / "lib" / "70-proprio.rules").string());
  std::ofstream(root / "etc" / "70-proprio.rules") << "# test\n";
  EXPECT_EQ(pd::find_rules(dirs).installed_path, (root / "etc" / "70-proprio.rules").string());
}

TEST(Diagnose, CheckAccessOnFiles) {
  const proprio::test::TempDir tmp("proprio-access");
  const std::filesystem::path path = tmp.file("x");
  std::ofstream(path) << "x";
  pd::AccessCheck a = pd::check_access(path.string());
  EXPECT_TRUE(a.can_read);
  EXPECT_TRUE(a.can_write);
  std::filesystem::remove(path);
  a = pd::check_access(path.string());
  EXPECT_FALSE(a.can_read);
  EXPECT_EQ(a.open_errno, ENOENT);
}
