// A tiny in-test protocol and parser for session/hotplug tests, so they check the session
// logic itself, independent of any family's parser. Report 0x42, 8 bytes:
// {0x42, seq u8, acc x/y/z int16 LE (1 LSB = 0.01 m/s^2)} -> one sample.
#pragma once

#include <array>
#include <memory>
#include <string>

#include "proprio/drivers/device_session.hpp"

namespace proprio::test {

inline constexpr std::array<std::uint8_t, 5> kEnable{0x04, 0x01, 0x00, 0x00, 0x00};
inline constexpr std::array<std::uint8_t, 8> kConfigRequest{0x10};
inline constexpr std::array<std::uint8_t, 3> kLed{0x07, 0x03, 0x00};
inline constexpr std::array<std::uint8_t, 2> kPing{0x08, 0x01};

inline constexpr std::array kTestStartup{
    drivers::ControlStep{drivers::ControlKind::send_feature, kEnable, 0, "enable IMU (feature 0x04)"},
    drivers::ControlStep{drivers::ControlKind::wait_ms, {}, 25, "let the IMU settle"},
    drivers::ControlStep{drivers::ControlKind::get_feature, kConfigRequest, 0, "read calibration (feature 0x10)"},
    drivers::ControlStep{drivers::ControlKind::write_output, kLed, 0, "light the LED (output 0x07)"},
};
inline constexpr std::array kTestKeepalive{
    drivers::ControlStep{drivers::ControlKind::send_feature, kPing, 0, "keep streaming (feature 0x08)"},
};
inline constexpr drivers::DeviceProtocol kTestProtocol{"test-imu", kTestStartup, kTestKeepalive, 1000, 8};

class TestParser final : public drivers::ImuParser {
 public:
  drivers::ParseError parse(std::span<const std::uint8_t> r, drivers::ParsedReport& out) noexcept override {
    out.count = 0;
    if (r.size() < 8) return reject(drivers::ParseError::too_short);
    if (r[0] != 0x42) return reject(drivers::ParseError::wrong_report_id);
    auto i16 = [&](std::size_t at) { return static_cast<std::int16_t>(r[at] | r[at + 1] << 8); };
    drivers::ImuSample& s = out.samples[0];
    s.seq = r[1];
    s.t_ns = static_cast<std::int64_t>(r[1]) * 1'000'000;
    s.acc_mps2 = {0.01f * i16(2), 0.01f * i16(4), 0.01f * i16(6)};
    out.count = 1;
    ++stats_.reports;
    ++stats_.samples;
    return drivers::ParseError::none;
  }
  void reset() noexcept override { stats_ = {}; }
  const drivers::ParseStats& stats() const noexcept override { return stats_; }

 private:
  drivers::ParseError reject(drivers::ParseError e) {
    ++stats_.rejected;
    return e;
  }
  drivers::ParseStats stats_;
};

inline std::vector<std::uint8_t> test_report(std::uint8_t seq, std::int16_t ax, std::int16_t ay, std::int16_t az) {
  auto lo = [](std::int16_t v) { return static_cast<std::uint8_t>(static_cast<std::uint16_t>(v) & 0xff); };
  auto hi = [](std::int16_t v) { return static_cast<std::uint8_t>(static_cast<std::uint16_t>(v) >> 8); };
  return {0x42, seq, lo(ax), hi(ax), lo(ay), hi(ay), lo(az), hi(az)};
}

// Deps that use the test protocol and parser and record (not perform) sleeps. `configs`
// receives the ParserConfig each parser was built with.
struct TestDeps {
  std::shared_ptr<std::vector<std::uint32_t>> sleeps = std::make_shared<std::vector<std::uint32_t>>();
  std::shared_ptr<std::vector<drivers::ParserConfig>> configs = std::make_shared<std::vector<drivers::ParserConfig>>();

  drivers::SessionDeps deps() const {
    drivers::SessionDeps d;
    d.protocol = &kTestProtocol;
    auto cfgs = configs;
    d.make_parser = [cfgs](std::string_view name, const drivers::ParserConfig& config,
                           std::string& error) -> std::unique_ptr<drivers::ImuParser> {
      cfgs->push_back(config);
      if (name != "test-imu") {
        error = "unknown device '" + std::string(name) + "'";
        return nullptr;
      }
      return std::make_unique<TestParser>();
    };
    auto sl = sleeps;
    d.sleep_ms = [sl](std::uint32_t ms) { sl->push_back(ms); };
    return d;
  }
};

}  // namespace proprio::test
