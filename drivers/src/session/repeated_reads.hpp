// Internal: feature reads a device answers in several replies. The Lighthouse config
// (feature 0x11) comes back as {0x11, length, payload[length]} chunks until a reply with
// length 0 (libsurvive/Monado; ../shared/data/hid/valve-*/*-config-0x11-chunks.hex).
// protocol.hpp's ControlStep cannot say "repeat", so the rule lives here until it can.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace proprio::drivers::detail {

struct RepeatedRead {
  std::string_view protocol;     // parser/protocol name
  std::uint8_t report_id = 0;
  std::size_t length_byte = 1;   // reply byte holding the payload length; 0 ends the read
  std::size_t max_replies = 0;   // guard against a device that never sends the end chunk
};

const RepeatedRead* find_repeated_read(std::string_view protocol, std::uint8_t report_id) noexcept;

// Devices that answer start-up requests with *input* reports: the Joy-Con replies to every
// output-0x01 subcommand with an input report 0x21 (bluetooth_hid_notes.md), including the
// SPI read of its factory IMU calibration. During start-up waits, and for `settle_ms` after
// the last step, the session reads input reports and keeps those with `reply_id` for the
// parser config; everything else read then (early 0x30 stream reports) is dropped.
struct InputReplies {
  std::string_view protocol;
  std::uint8_t reply_id = 0;
  std::uint32_t settle_ms = 0;
};

const InputReplies* find_input_replies(std::string_view protocol) noexcept;

}  // namespace proprio::drivers::detail
