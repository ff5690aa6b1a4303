// Internal: the PS Move's nibble-packed temperature + magnetometer bytes (report 37..42),
// shared by the parser and the encoder so both sides agree bit for bit.
//   37: temp bits 11..4 | 38: temp bits 3..0 (high nibble), mag x bits 11..8 (low nibble)
//   39: mag x bits 7..0 | 40: mag y bits 11..4 | 41: mag y bits 3..0 (high), mag z 11..8 (low)
//   42: mag z bits 7..0
#pragma once

#include <array>
#include <cstdint>

namespace proprio::drivers::sony_detail {

[[nodiscard]] inline int sign_extend_12(unsigned v) noexcept {
  v &= 0xFFFu;
  return (v & 0x800u) ? static_cast<int>(v) - 0x1000 : static_cast<int>(v);
}

[[nodiscard]] inline std::array<int, 3> unpack_mag(const std::uint8_t* p) noexcept {
  return {sign_extend_12((static_cast<unsigned>(p[1] & 0x0Fu) << 8) | p[2]),
          sign_extend_12((static_cast<unsigned>(p[3]) << 4) | (p[4] >> 4)),
          sign_extend_12((static_cast<unsigned>(p[4] & 0x0Fu) << 8) | p[5])};
}

inline void pack_temp_mag(std::uint8_t* p, unsigned temperature, const std::array<int, 3>& mag) noexcept {
  const auto u12 = [](int v) { return static_cast<unsigned>(v) & 0xFFFu; };
  const unsigned t = temperature & 0xFFFu;
  const unsigned x = u12(mag[0]), y = u12(mag[1]), z = u12(mag[2]);
  p[0] = static_cast<std::uint8_t>(t >> 4);
  p[1] = static_cast<std::uint8_t>(((t & 0x0Fu) << 4) | (x >> 8));
  p[2] = static_cast<std::uint8_t>(x & 0xFFu);
  p[3] = static_cast<std::uint8_t>(y >> 4);
  p[4] = static_cast<std::uint8_t>(((y & 0x0Fu) << 4) | (z >> 8));
  p[5] = static_cast<std::uint8_t>(z & 0xFFu);
}

}  // namespace proprio::drivers::sony_detail
