// The cells of one line of the bvh_eval CSV files (private to ik/src/io): split at `sep`,
// carriage returns dropped so files written on Windows read the same.
#pragma once

#include <string>
#include <vector>

namespace proprio::ik::io {

inline std::vector<std::string> SplitCells(const std::string& line, char sep = ',') {
  std::vector<std::string> out(1);
  for (char c : line) {
    if (c == sep) {
      out.emplace_back();
    } else if (c != '\r') {
      out.back().push_back(c);
    }
  }
  return out;
}

}  // namespace proprio::ik::io
