// libFuzzer target: arbitrary bytes into the Joy-Con parsers and calibration decoders, split
// into reports as [length byte][bytes...]; emitted time must never go backwards.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "proprio/drivers/nintendo/joycon.hpp"
#include "proprio/drivers/parser_factory.hpp"

namespace pd = proprio::drivers;
namespace pn = proprio::drivers::nintendo;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> input(data, size);
  pn::ImuFactoryCal cal;
  const bool calibrated = pn::decode_imu_cal_reply(input, cal) == pd::ParseError::none ||
                          pn::decode_imu_cal(input, cal) == pd::ParseError::none;
  for (pn::Side side : {pn::Side::left, pn::Side::right}) {
    pn::JoyconParser parser(side, calibrated ? cal : pn::ImuFactoryCal{});
    pd::ParsedReport out;
    std::int64_t last_t = INT64_MIN;
    std::size_t at = 0;
    while (at < input.size()) {
      const std::size_t len = input[at++];
      const auto report = input.subspan(at, len < input.size() - at ? len : input.size() - at);
      at += report.size();
      const pd::ParseError e = parser.parse(report, out);
      if (e != pd::ParseError::none && out.count != 0) __builtin_trap();
      if (out.count > 3) __builtin_trap();
      for (std::size_t i = 0; i < out.count; ++i) {
        if (out.samples[i].t_ns <= last_t) __builtin_trap();
        last_t = out.samples[i].t_ns;
      }
    }
  }
  // The factory path with the input as a calibration report.
  pd::ParserConfig config;
  config.feature_reports.emplace_back(data, data + size);
  std::string error;
  (void)pd::make_parser("joycon-left", config, error);
  return 0;
}
