// Test helpers: reading the real reports of shared/data/hid at run time (never copied into
// the repository) and writing little-endian fields into reports built from documented layouts.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "proprio/drivers/hexfile.hpp"

namespace sony_test {

inline std::string shared_path(const std::string& relative) {
  return std::string(PROPRIO_SHARED_DIR) + "/data/hid/" + relative;
}

// The reports of a .hex file; empty (and `why` set) when the file is missing or unreadable.
inline std::vector<std::vector<std::uint8_t>> load_hex(const std::string& relative, std::string& why) {
  proprio::drivers::HexFile file;
  std::vector<std::vector<std::uint8_t>> out;
  if (!proprio::drivers::read_hex_file(shared_path(relative), file, why)) return out;
  for (auto& r : file.reports) out.push_back(std::move(r.bytes));
  if (out.empty()) why = "no reports in " + shared_path(relative);
  return out;
}

inline bool load_text(const std::string& relative, std::string& text) {
  std::ifstream in(shared_path(relative));
  if (!in) return false;
  std::stringstream ss;
  ss << in.rdbuf();
  text = ss.str();
  return true;
}

inline void put_u16(std::vector<std::uint8_t>& r, std::size_t at, std::uint16_t v) {
  r.at(at) = static_cast<std::uint8_t>(v & 0xFF);
  r.at(at + 1) = static_cast<std::uint8_t>(v >> 8);
}
inline void put_i16(std::vector<std::uint8_t>& r, std::size_t at, int v) {
  put_u16(r, at, static_cast<std::uint16_t>(static_cast<std::int16_t>(v)));
}
inline void put_u32(std::vector<std::uint8_t>& r, std::size_t at, std::uint32_t v) {
  for (std::size_t i = 0; i < 4; ++i) r.at(at + i) = static_cast<std::uint8_t>(v >> (8 * i));
}

constexpr double kG = 9.80665;
constexpr double kPi = 3.14159265358979323846;

}  // namespace sony_test

// Skips (reported as skipped by ctest) only when the shared captures are not on this machine;
// with them present, a capture that is missing, unreadable or empty fails the test.
#define SONY_SKIP_IF_MISSING(reports, why)                                                        \
  do {                                                                                            \
    if ((reports).empty()) {                                                                      \
      if (std::filesystem::exists(sony_test::shared_path(""))) {                                  \
        FAIL() << "real Sony capture unusable although the shared data is here: " << (why);       \
      }                                                                                           \
      GTEST_SKIP() << "SKIPPED: real Sony data not available (" << (why) << ")";                \
    }                                                                                             \
  } while (0)
