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
};
}  // namespace

const RepeatedRead* find_repeated_read(std::string_view protocol, std::uint8_t report_id) noexcept {
  for (const RepeatedRead& r : kRepeatedReads) {
    if (r.protocol == protocol && r.report_id == report_id) return &r;
  }
  return nullptr;
}

}  // namespace proprio::drivers::detail
