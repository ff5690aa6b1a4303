// Builds the parser for a device name (the names of `proprio decode --device`).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "proprio/drivers/parser.hpp"

namespace proprio::drivers {

// What a parser may need besides the input stream. Each family documents what it reads:
// Valve: config_json (the zlib-inflated device config) and the 0x01 range feature report;
// Sony: the calibration feature report (0x02 / 0x05 / 0x10 blocks / PSVR 0x86 pages);
// Joy-Con: the 24-byte SPI factory IMU calibration at 0x6020 (from a 0x21 reply or raw).
struct ParserConfig {
  std::string config_json;
  std::vector<std::vector<std::uint8_t>> feature_reports;
};

// nullptr (and a one-line reason in `error`) when the name is unknown or the config is bad.
std::unique_ptr<ImuParser> make_parser(std::string_view device_name, const ParserConfig& config,
                                       std::string& error);

// Every name make_parser accepts, for help texts and tests.
std::span<const std::string_view> parser_names() noexcept;

}  // namespace proprio::drivers
