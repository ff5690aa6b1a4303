#include "proprio/drivers/sony/sony_crc.hpp"

#include <array>

#include "le.hpp"

namespace proprio::drivers::sony {

namespace {

constexpr std::array<std::uint32_t, 256> make_table() noexcept {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? (0xEDB88320u ^ (c >> 1)) : (c >> 1);
    table[i] = c;
  }
  return table;
}

constexpr std::array<std::uint32_t, 256> kTable = make_table();

constexpr std::uint32_t step(std::uint32_t crc, std::uint8_t byte) noexcept {
  return kTable[(crc ^ byte) & 0xFFu] ^ (crc >> 8);
}

}  // namespace

std::uint32_t crc32_with_seed(std::uint8_t seed, std::span<const std::uint8_t> bytes) noexcept {
  std::uint32_t crc = step(0xFFFFFFFFu, seed);
  for (const std::uint8_t b : bytes) crc = step(crc, b);
  return crc ^ 0xFFFFFFFFu;
}

bool crc32_matches(std::uint8_t seed, std::span<const std::uint8_t> report) noexcept {
  if (report.size() < 5) return false;
  const std::size_t body = report.size() - 4;
  return crc32_with_seed(seed, report.first(body)) == sony_detail::le_u32(report.data() + body);
}

void crc32_store(std::uint8_t seed, std::span<std::uint8_t> report) noexcept {
  if (report.size() < 5) return;
  const std::size_t body = report.size() - 4;
  const std::uint32_t crc = crc32_with_seed(seed, report.first(body));
  for (std::size_t i = 0; i < 4; ++i) report[body + i] = static_cast<std::uint8_t>(crc >> (8 * i));
}

}  // namespace proprio::drivers::sony
