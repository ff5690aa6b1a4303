// Test helpers: the read-only shared data folder and a python3 that has numpy.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

namespace proprio::test {

inline std::filesystem::path shared_dir() { return std::filesystem::path(PROPRIO_SHARED_DIR); }

// A python3 able to run bvh_eval.py, or "" (PATH's python3 first, then Debian's).
inline std::string python_with_numpy() {
  for (const char* py : {"python3", "/usr/bin/python3"}) {
    const std::string cmd = std::string(py) + " -c 'import numpy' >/dev/null 2>&1";
    if (std::system(cmd.c_str()) == 0) return py;
  }
  return {};
}

}  // namespace proprio::test
