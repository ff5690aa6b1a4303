// libFuzzer target: arbitrary bytes into the Watchman receiver parsers (both message
// generations). The input is split into reports as [length byte][bytes...] so one run exercises
// a stream (dedupe, unwrap, clock-jump splices, accumulated input); a rejected report must emit
// nothing, time must never go backwards and the axes must stay in range.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "proprio/drivers/parser_factory.hpp"

namespace pd = proprio::drivers;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> input(data, size);
  std::string error;
  for (std::string_view name : {"watchman-vive-wand", "watchman-index-controller"}) {
    auto parser = pd::make_parser(name, {}, error);
    if (!parser) __builtin_trap();
    pd::ParsedReport out;
    std::int64_t last_t = INT64_MIN;
    std::size_t at = 0;
    while (at < input.size()) {
      const std::size_t len = input[at++];
      const auto report = input.subspan(at, len < input.size() - at ? len : input.size() - at);
      at += report.size();
      const pd::ParseError e = parser->parse(report, out);
      if (e != pd::ParseError::none && (out.count != 0 || out.input.valid)) __builtin_trap();
      if (out.count > 2) __builtin_trap();  // one sample per message, two messages at most
      for (std::size_t i = 0; i < out.count; ++i) {
        if (out.samples[i].t_ns <= last_t) __builtin_trap();
        last_t = out.samples[i].t_ns;
      }
      for (float a : out.input.axes) {
        if (!(a >= -1.0f && a <= 1.0f)) __builtin_trap();
      }
    }
  }
  return 0;
}
