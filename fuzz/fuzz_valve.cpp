// libFuzzer target: arbitrary bytes into the Valve IMU parsers and the config/range decoders.
// The input is split into reports as [length byte][bytes...] so one run exercises a stream
// (dedupe, unwrap, stale first report); emitted time must never go backwards.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "proprio/drivers/parser_factory.hpp"
#include "report_stream.hpp"
#include "proprio/drivers/valve/valve_config.hpp"

namespace pd = proprio::drivers;
namespace pv = proprio::drivers::valve;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> input(data, size);
  std::string error;
  for (std::string_view name : {"vive-hmd", "index-hmd", "index-controller"}) {
    auto parser = pd::make_parser(name, {}, error);
    if (!parser) __builtin_trap();
    proprio::fuzz::ParseStream(input, *parser, 3);
  }
  pv::ImuCalibration cal;
  pv::ImuPose pose;
  (void)pv::apply_range_report(input, cal);
  (void)pv::apply_config_json(std::string_view(reinterpret_cast<const char*>(data), size), cal, pose, error);
  pv::ConfigReader reader;
  for (std::size_t at = 0; at + 64 <= size; at += 64) (void)reader.add_chunk(input.subspan(at, 64));
  std::string json;
  (void)reader.inflate(json, error);
  return 0;
}
