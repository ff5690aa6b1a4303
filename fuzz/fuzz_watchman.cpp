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
#include "report_stream.hpp"

namespace pd = proprio::drivers;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> input(data, size);
  std::string error;
  for (std::string_view name : {"watchman-vive-wand", "watchman-index-controller"}) {
    auto parser = pd::make_parser(name, {}, error);
    if (!parser) __builtin_trap();
    // One sample per message, two messages at most; a rejected report leaves no input state.
    proprio::fuzz::ParseStream(input, *parser, 2, [](pd::ParseError e, const pd::ParsedReport& out) {
      if (e != pd::ParseError::none && out.input.valid) __builtin_trap();
      for (float a : out.input.axes) {
        if (!(a >= -1.0f && a <= 1.0f)) __builtin_trap();
      }
    });
  }
  return 0;
}
