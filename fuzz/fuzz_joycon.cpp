// libFuzzer target: arbitrary bytes into the Joy-Con parsers and calibration decoders, split
// into reports as [length byte][bytes...]; emitted time must never go backwards.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "proprio/drivers/nintendo/joycon.hpp"
#include "proprio/drivers/parser_factory.hpp"
#include "report_stream.hpp"

namespace pd = proprio::drivers;
namespace pn = proprio::drivers::nintendo;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> input(data, size);
  pn::ImuFactoryCal cal;
  const bool calibrated = pn::decode_imu_cal_reply(input, cal) == pd::ParseError::none ||
                          pn::decode_imu_cal(input, cal) == pd::ParseError::none;
  for (pn::Side side : {pn::Side::left, pn::Side::right}) {
    pn::JoyconParser parser(side, calibrated ? cal : pn::ImuFactoryCal{});
    proprio::fuzz::ParseStream(input, parser, 3);
  }
  // The factory path with the input as a calibration report.
  pd::ParserConfig config;
  config.feature_reports.emplace_back(data, data + size);
  std::string error;
  (void)pd::make_parser("joycon-left", config, error);
  return 0;
}
