// Test helpers: locate a real capture in shared/data/hid and read it (or skip loudly).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "proprio/drivers/hexfile.hpp"

namespace proprio::test {

inline std::filesystem::path hid_data(const std::string& relative) {
  return std::filesystem::path(PROPRIO_SHARED_DIR) / "data/hid" / relative;
}

inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace proprio::test

// Skips the test (reported as skipped by ctest) when the shared data is not on this machine.
#define PROPRIO_REQUIRE_CAPTURE(path)                                                         \
  do {                                                                                         \
    if (!std::filesystem::exists(path)) {                                                      \
      GTEST_SKIP() << "SKIPPED: real capture " << (path)                                       \
                   << " is missing (shared data absent); this test checks nothing here";       \
    }                                                                                          \
  } while (0)
