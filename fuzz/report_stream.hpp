// What every parser fuzz target checks on a stream: the input split into reports as
// [length byte][bytes...], parsed in turn by one parser, so one run exercises the parser's
// state across reports (dedupe, unwrapping, calibration). A rejected report emits nothing,
// a report emits at most `max_samples` samples, and emitted time never goes backwards.
// `check(error, out)` sees every report's result for the target's own invariants.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "proprio/drivers/parser.hpp"

namespace proprio::fuzz {

template <class Parser, class Check>
void ParseStream(std::span<const std::uint8_t> input, Parser& parser, std::size_t max_samples, Check&& check) {
  drivers::ParsedReport out;
  std::int64_t last_t = INT64_MIN;
  std::size_t at = 0;
  while (at < input.size()) {
    const std::size_t len = input[at++];
    const auto report = input.subspan(at, len < input.size() - at ? len : input.size() - at);
    at += report.size();
    const drivers::ParseError e = parser.parse(report, out);
    if (e != drivers::ParseError::none && out.count != 0) __builtin_trap();
    if (out.count > max_samples) __builtin_trap();
    for (std::size_t i = 0; i < out.count; ++i) {
      if (out.samples[i].t_ns <= last_t) __builtin_trap();
      last_t = out.samples[i].t_ns;
    }
    check(e, out);
  }
}

template <class Parser>
void ParseStream(std::span<const std::uint8_t> input, Parser& parser, std::size_t max_samples) {
  ParseStream(input, parser, max_samples, [](drivers::ParseError, const drivers::ParsedReport&) {});
}

}  // namespace proprio::fuzz
