// CRC32 of Sony Bluetooth reports (DualShock 4, DualSense): the standard reflected CRC-32
// (polynomial 0xEDB88320, init and final xor 0xFFFFFFFF) computed over one seed byte and
// then the report bytes, stored little-endian in the report's last four bytes.
// Seeds per Linux hid-playstation.c: 0xA1 input, 0xA2 output, 0xA3 feature reports.
#pragma once

#include <cstdint>
#include <span>

namespace proprio::drivers::sony {

inline constexpr std::uint8_t kCrcSeedInput = 0xA1;
inline constexpr std::uint8_t kCrcSeedOutput = 0xA2;
inline constexpr std::uint8_t kCrcSeedFeature = 0xA3;

// CRC over `seed` followed by `bytes`.
[[nodiscard]] std::uint32_t crc32_with_seed(std::uint8_t seed, std::span<const std::uint8_t> bytes) noexcept;

// True when the last 4 bytes of `report` hold the CRC of `seed` + everything before them.
// A report shorter than 5 bytes is never valid.
[[nodiscard]] bool crc32_matches(std::uint8_t seed, std::span<const std::uint8_t> report) noexcept;

// Writes the CRC of `seed` + report[0 .. size-4) into the last 4 bytes (for encoders/tests).
void crc32_store(std::uint8_t seed, std::span<std::uint8_t> report) noexcept;

}  // namespace proprio::drivers::sony
