// The Sony family through the public factory: names, configs (real calibration blobs from
// shared/data/hid at run time), errors, and the start-up/keep-alive table.
#include <gtest/gtest.h>

#include "proprio/drivers/parser_factory.hpp"
#include "proprio/drivers/protocol.hpp"
#include "proprio/drivers/sony/ds4_parser.hpp"
#include "sony_test_util.hpp"

using namespace proprio::drivers;

TEST(SonyFactory, EveryNameHasAParserAndAProtocol) {
  for (const char* name : {"ds4-usb", "ds4-bt", "dualsense-usb", "dualsense-bt", "psmove-zcm1", "psmove-zcm2", "psvr"}) {
    std::string error;
    EXPECT_NE(make_parser(name, ParserConfig{}, error), nullptr) << name << ": " << error;
    EXPECT_TRUE(error.empty()) << name;
    const DeviceProtocol* p = find_protocol(name);
    ASSERT_NE(p, nullptr) << name;
    EXPECT_EQ(p->name, name);
    EXPECT_FALSE(p->startup.empty()) << name;
    EXPECT_GT(p->report_size, 0u) << name;
  }
}

TEST(SonyFactory, KeepAliveAndStartupAreTheDocumentedReports) {
  const DeviceProtocol* move = find_protocol("psmove-zcm1");
  ASSERT_NE(move, nullptr);
  ASSERT_EQ(move->keepalive.size(), 1u);
  EXPECT_EQ(move->keepalive[0].kind, ControlKind::write_output);
  EXPECT_EQ(move->keepalive[0].bytes[0], 0x06);  // SetLEDs
  EXPECT_LE(move->keepalive_period_ms, 4000u);   // the sphere times out otherwise
  const DeviceProtocol* ds4bt = find_protocol("ds4-bt");
  ASSERT_NE(ds4bt, nullptr);
  EXPECT_EQ(ds4bt->startup[0].kind, ControlKind::get_feature);
  EXPECT_EQ(ds4bt->startup[0].bytes[0], 0x05);
  EXPECT_EQ(ds4bt->startup[0].bytes.size(), 41u);
  const DeviceProtocol* psvr = find_protocol("psvr");
  ASSERT_NE(psvr, nullptr);
  EXPECT_EQ(psvr->startup[0].bytes[0], 0x17);  // power
  EXPECT_EQ(psvr->startup[1].bytes[0], 0x23);  // VR mode
  for (const ControlStep& s : psvr->startup) EXPECT_EQ(s.bytes[2], 0xAA);  // control magic
}

TEST(SonyFactory, RealCalibrationThroughTheConfig) {
  std::string why;
  const auto reports = sony_test::load_hex("sony-dualshock4/feature-0x05-calibration-bt.hex", why);
  SONY_SKIP_IF_MISSING(reports, why);
  ParserConfig config;
  config.feature_reports = {reports[0]};
  std::string error;
  auto parser = make_parser("ds4-bt", config, error);
  ASSERT_NE(parser, nullptr) << error;
  const auto* ds4 = dynamic_cast<const sony::Ds4Parser*>(parser.get());
  ASSERT_NE(ds4, nullptr);
  EXPECT_TRUE(ds4->has_device_calibration());
  EXPECT_EQ(ds4->calibration().accel[1].bias, -352);
  EXPECT_EQ(parser->stats().reports, 0u);  // config reports are not stream reports
}

TEST(SonyFactory, BadConfigIsAOneLineError) {
  ParserConfig config;
  config.feature_reports = {{0x05, 0x01, 0x02}};
  std::string error;
  EXPECT_EQ(make_parser("ds4-bt", config, error), nullptr);
  EXPECT_NE(error.find("ds4-bt"), std::string::npos) << error;
  EXPECT_NE(error.find("shorter"), std::string::npos) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos);

  ParserConfig partial;  // one of three Move calibration blocks
  std::vector<std::uint8_t> block(49, 0);
  block[0] = 0x10;
  partial.feature_reports = {block};
  EXPECT_EQ(make_parser("psmove-zcm1", partial, error), nullptr);
  EXPECT_NE(error.find("complete"), std::string::npos) << error;
}

TEST(SonyFactory, UnknownNamesAreLeftToOtherFamilies) {
  std::string error;
  EXPECT_EQ(make_parser("ds5-usb", ParserConfig{}, error), nullptr);
  EXPECT_NE(error.find("unknown device"), std::string::npos) << error;
}
