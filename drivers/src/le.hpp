// Internal: little-endian field reads for every parser. Callers check the report size
// before reading, so these take a raw pointer and do no bounds checks of their own.
#pragma once

#include <cstdint>

namespace proprio::drivers::detail {

[[nodiscard]] inline std::uint16_t le_u16(const std::uint8_t* p) noexcept {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
[[nodiscard]] inline std::int16_t le_i16(const std::uint8_t* p) noexcept {
  return static_cast<std::int16_t>(le_u16(p));
}
[[nodiscard]] inline std::uint32_t le_u32(const std::uint8_t* p) noexcept {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
inline void put_le_u16(std::uint8_t* p, std::uint16_t v) noexcept {
  p[0] = static_cast<std::uint8_t>(v & 0xFFu);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}

}  // namespace proprio::drivers::detail
