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

}  // namespace proprio::drivers::detail
