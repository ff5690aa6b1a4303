#include "proprio/drivers/sony/sony_crc.hpp"

#include <array>

#include "../le.hpp"

namespace proprio::drivers::sony {

namespace {

// Slice-by-8 tables: kTables[0] is the classic byte table; kTables[k][i] is the CRC of byte
// i followed by k zero bytes, so eight input bytes are folded per step (a BT report is
// ~75 bytes and sits on the per-report hot path).
using Tables = std::array<std::array<std::uint32_t, 256>, 8>;

constexpr Tables make_tables() noexcept {
  Tables t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? (0xEDB88320u ^ (c >> 1)) : (c >> 1);
    t[0][i] = c;
  }
  for (std::size_t k = 1; k < 8; ++k) {
    for (std::size_t i = 0; i < 256; ++i) t[k][i] = (t[k - 1][i] >> 8) ^ t[0][t[k - 1][i] & 0xFFu];
  }
  return t;
}

constexpr Tables kTables = make_tables();

constexpr std::uint32_t step(std::uint32_t crc, std::uint8_t byte) noexcept {
  return kTables[0][(crc ^ byte) & 0xFFu] ^ (crc >> 8);
}

}  // namespace

std::uint32_t crc32_with_seed(std::uint8_t seed, std::span<const std::uint8_t> bytes) noexcept {
  std::uint32_t crc = step(0xFFFFFFFFu, seed);
  const std::uint8_t* p = bytes.data();
  std::size_t n = bytes.size();
  while (n >= 8) {
    const std::uint32_t lo = crc ^ detail::le_u32(p);
    const std::uint32_t hi = detail::le_u32(p + 4);
    crc = kTables[7][lo & 0xFFu] ^ kTables[6][(lo >> 8) & 0xFFu] ^ kTables[5][(lo >> 16) & 0xFFu] ^
          kTables[4][lo >> 24] ^ kTables[3][hi & 0xFFu] ^ kTables[2][(hi >> 8) & 0xFFu] ^
          kTables[1][(hi >> 16) & 0xFFu] ^ kTables[0][hi >> 24];
    p += 8;
    n -= 8;
  }
  while (n-- > 0) crc = step(crc, *p++);
  return crc ^ 0xFFFFFFFFu;
}

bool crc32_matches(std::uint8_t seed, std::span<const std::uint8_t> report) noexcept {
  if (report.size() < 5) return false;
  const std::size_t body = report.size() - 4;
  return crc32_with_seed(seed, report.first(body)) == detail::le_u32(report.data() + body);
}

void crc32_store(std::uint8_t seed, std::span<std::uint8_t> report) noexcept {
  if (report.size() < 5) return;
  const std::size_t body = report.size() - 4;
  const std::uint32_t crc = crc32_with_seed(seed, report.first(body));
  for (std::size_t i = 0; i < 4; ++i) report[body + i] = static_cast<std::uint8_t>(crc >> (8 * i));
}

}  // namespace proprio::drivers::sony
