// The pure protocol-parser interface: one input report (bytes exactly as read() on
// /dev/hidrawN returns them, report ID first) in, zero or more unique IMU samples out.
// No I/O and no allocation per report; the caller owns the output buffer.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "proprio/drivers/imu_sample.hpp"

namespace proprio::drivers {

struct ParserConfig;  // parser_factory.hpp

// Why a report was rejected. Every value has a one-line human explanation (to_string).
enum class ParseError : std::uint8_t {
  none = 0,
  too_short,        // fewer bytes than the report layout needs
  too_long,         // more bytes than any report of this id can have
  wrong_report_id,  // the first byte is not a report id this parser understands
  bad_crc,          // Bluetooth CRC32 does not match
  not_calibrated,   // an IMU report arrived before the calibration the parser needs
  bad_value,        // a field holds a value the protocol forbids
};

[[nodiscard]] const char* to_string(ParseError e) noexcept;

// Non-IMU state carried by the same reports (buttons, sticks, triggers, battery).
struct InputState {
  std::uint32_t buttons = 0;           // device-specific bit layout, documented per parser
  std::array<float, 6> axes{};         // stick x, stick y, trigger, grip, pad x, pad y (-1..1 / 0..1)
  float battery = -1.0f;               // 0..1, or -1 when unknown
  bool valid = false;                  // true when this report carried input state
};

// Counters every parser keeps; surfaced by `proprio devices` and the daemon status.
struct ParseStats {
  std::uint64_t reports = 0;     // reports accepted
  std::uint64_t rejected = 0;    // reports rejected (any ParseError)
  std::uint64_t samples = 0;     // unique samples emitted
  std::uint64_t duplicates = 0;  // samples dropped because they were seen already (ring slots)
  std::uint64_t stale = 0;       // samples dropped from before the stream started (first report)
  std::uint64_t lost = 0;        // samples the sequence numbers say never arrived
};

inline constexpr std::size_t kMaxSamplesPerReport = 4;

struct ParsedReport {
  std::array<ImuSample, kMaxSamplesPerReport> samples{};
  std::size_t count = 0;  // unique new samples in this report, oldest first
  InputState input{};
};

// A stateful parser for one device stream: the state is only what the protocol needs
// across reports (tick unwrapping, sequence de-duplication, calibration).
class ImuParser {
 public:
  virtual ~ImuParser() = default;
  // Parses one report into `out` (cleared first). On error `out.count` is 0 and the
  // parser's state is unchanged, so a bad report loses nothing that came before it.
  virtual ParseError parse(std::span<const std::uint8_t> report, ParsedReport& out) noexcept = 0;
  virtual void reset() noexcept = 0;
  [[nodiscard]] virtual const ParseStats& stats() const noexcept = 0;
  // Late configuration, for replies the session read after streaming began (background
  // start-up steps, protocol.hpp): from the next report on, decode as a parser built with
  // `config` would (make_parser), keeping the stream state (time, sequence, duplicates).
  // False with a one-line `error`, and nothing changed, for a config the parser refuses;
  // parsers that take no config once running keep this default.
  virtual bool reconfigure(const ParserConfig& config, std::string& error) {
    (void)config;
    error = "this decoder takes no configuration once it is running";
    return false;
  }
};

}  // namespace proprio::drivers
