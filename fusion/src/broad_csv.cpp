// BROAD CSV reader: zlib's gzopen reads gzip and plain files alike.
#include "proprio/fusion/broad_csv.hpp"

#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string_view>

#include <zlib.h>

namespace proprio::fusion {
namespace {

constexpr std::array<std::string_view, 16> kColumns = {
    "t",     "gyr_x", "gyr_y", "gyr_z", "acc_x", "acc_y", "acc_z",    "mag_x",
    "mag_y", "mag_z", "gt_qw", "gt_qx", "gt_qy", "gt_qz", "gt_valid", "movement"};
constexpr int kRequired = 10;  // t, gyr, acc, mag; the rest is optional

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.remove_suffix(1);
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  return s;
}

struct GzFile {
  gzFile f = nullptr;
  ~GzFile() {
    if (f != nullptr) gzclose(f);
  }
};

}  // namespace

bool read_broad_csv(const std::string& path, BroadTrial* out, std::string* error) {
  *out = BroadTrial{};
  GzFile file{gzopen(path.c_str(), "rb")};
  if (file.f == nullptr) {
    *error = "cannot open '" + path + "': " + std::strerror(errno);
    return false;
  }
  std::array<char, 4096> line{};
  if (gzgets(file.f, line.data(), static_cast<int>(line.size())) == nullptr) {
    *error = "'" + path + "' is empty";
    return false;
  }
  // Map header names to column indices.
  std::array<int, kColumns.size()> col{};
  col.fill(-1);
  int ncols = 0;
  {
    std::string_view rest = trim(line.data());
    while (true) {
      const auto comma = rest.find(',');
      const std::string_view name = trim(rest.substr(0, comma));
      for (std::size_t i = 0; i < kColumns.size(); ++i) {
        if (name == kColumns[i]) col[i] = ncols;
      }
      ++ncols;
      if (comma == std::string_view::npos) break;
      rest.remove_prefix(comma + 1);
    }
  }
  for (int i = 0; i < kRequired; ++i) {
    if (col[i] < 0) {
      *error = "'" + path + "': header lacks column '" + std::string(kColumns[i]) + "'";
      return false;
    }
  }
  const bool has_truth = col[10] >= 0 && col[11] >= 0 && col[12] >= 0 && col[13] >= 0;
  const bool has_eval = has_truth && col[14] >= 0 && col[15] >= 0;
  std::vector<double> v(static_cast<std::size_t>(ncols));
  long line_no = 1;
  while (gzgets(file.f, line.data(), static_cast<int>(line.size())) != nullptr) {
    ++line_no;
    const char* p = line.data();
    if (trim(p).empty()) continue;
    for (int c = 0; c < ncols; ++c) {
      char* end = nullptr;
      v[static_cast<std::size_t>(c)] = std::strtod(p, &end);  // accepts "nan"
      if (end == p) {
        *error = "'" + path + "' line " + std::to_string(line_no) + ": column " +
                 std::to_string(c + 1) + " is not a number";
        return false;
      }
      p = end;
      if (c + 1 < ncols) {
        if (*p != ',') {
          *error = "'" + path + "' line " + std::to_string(line_no) + ": expected " +
                   std::to_string(ncols) + " columns";
          return false;
        }
        ++p;
      }
    }
    auto at = [&](int i) { return v[static_cast<std::size_t>(col[static_cast<std::size_t>(i)])]; };
    auto f = [&](int i) { return static_cast<float>(at(i)); };
    drivers::ImuSample s;
    s.t_ns = std::llround(at(0) * 1e9);
    s.seq = out->samples.size();
    s.gyr_radps = {f(1), f(2), f(3)};
    s.acc_mps2 = {f(4), f(5), f(6)};
    s.mag_uT = {f(7), f(8), f(9)};
    s.has_mag = std::isfinite(s.mag_uT.x + s.mag_uT.y + s.mag_uT.z);
    out->samples.push_back(s);
    if (has_truth) out->truth.emplace_back(f(10), f(11), f(12), f(13));
    if (has_eval) {
      out->evaluated.push_back(at(14) > 0.5 && at(15) > 0.5 && std::isfinite(at(10)));
    }
  }
  if (out->samples.empty()) {
    *error = "'" + path + "' has a header but no samples";
    return false;
  }
  return true;
}

}  // namespace proprio::fusion
