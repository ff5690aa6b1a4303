// Small helpers the daemon-as-a-process tests share: the clock they compare the ring's stamps
// with, and whole-file reads/writes for logs and configuration files.
#pragma once

#include <gtest/gtest.h>

#include <time.h>

#include <cstdint>
#include <cstdio>
#include <string>

namespace proprio::test {

inline std::int64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// The whole file, or "" when it cannot be read (a log not written yet).
inline std::string read_file(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "r");
  if (!f) return {};
  std::string text;
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
  std::fclose(f);
  return text;
}

inline void write_file(const std::string& path, const std::string& text) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_NE(f, nullptr) << path;
  std::fputs(text.c_str(), f);
  std::fclose(f);
}

}  // namespace proprio::test
