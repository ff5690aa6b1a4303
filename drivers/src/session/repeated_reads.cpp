#include "repeated_reads.hpp"

#include <array>

namespace proprio::drivers::detail {

namespace {
// 1024 chunks x 62 bytes = 63 KiB of compressed config; real configs are 30 chunks (the
// wired Index controller capture), so hitting the guard means the device misbehaves.
constexpr std::array kRepeatedReads{
    RepeatedRead{"vive-hmd", 0x11, 1, 1024},
    RepeatedRead{"index-hmd", 0x11, 1, 1024},
    RepeatedRead{"index-controller", 0x11, 1, 1024},
    RepeatedRead{"watchman-vive-wand", 0x11, 1, 1024},  // 33 chunks in the capture
    RepeatedRead{"watchman-index-controller", 0x11, 1, 1024},  // 29
};
// 100 ms: the subcommand replies in the capture follow their request within a few 15 ms
// report periods; hid-nintendo waits up to 1 s per reply, so a reply may still be missed
// on a busy radio, and then the parser falls back to nominal coefficients.
constexpr std::array kInputReplies{
    InputReplies{"joycon-left", 0x21, 100},
    InputReplies{"joycon-right", 0x21, 100},
};
}  // namespace

const InputReplies* find_input_replies(std::string_view protocol) noexcept {
  for (const InputReplies& r : kInputReplies) {
    if (r.protocol == protocol) return &r;
  }
  return nullptr;
}

const RepeatedRead* find_repeated_read(std::string_view protocol, std::uint8_t report_id) noexcept {
  for (const RepeatedRead& r : kRepeatedReads) {
    if (r.protocol == protocol && r.report_id == report_id) return &r;
  }
  return nullptr;
}

}  // namespace proprio::drivers::detail
