#include "proprio/ik/io/joint_csv.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <vector>

#include "csv_cells.hpp"

namespace proprio::ik::io {
namespace {

bool ParseNumber(const std::string& s, double& v) {
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end != s.c_str() && *end == '\0' && std::isfinite(v);
}

}  // namespace

bool ReadJointCsv(const std::string& path, std::map<int, JointFrame>& frames, std::string& error) {
  std::ifstream f(path);
  if (!f) {
    error = "cannot open '" + path + "'";
    return false;
  }
  frames.clear();
  std::vector<std::string> header;
  int frame_col = -1;
  std::map<std::string, std::size_t> x_col;  // joint -> column of its _x (then _y, _z)
  std::string line;
  int line_no = 0;
  while (std::getline(f, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> cells = SplitCells(line);
    if (header.empty()) {
      header = cells;
      for (std::size_t i = 0; i < header.size(); ++i) {
        const std::string& h = header[i];
        if (h == "frame") frame_col = static_cast<int>(i);
        if (h.size() > 2 && h.compare(h.size() - 2, 2, "_x") == 0) {
          const std::string joint = h.substr(0, h.size() - 2);
          if (i + 2 >= header.size() || header[i + 1] != joint + "_y" || header[i + 2] != joint + "_z") {
            error = path + ": joint '" + joint + "' needs _x, _y, _z columns side by side";
            return false;
          }
          x_col[joint] = i;
        }
      }
      if (frame_col < 0) {
        error = path + ": header has no 'frame' column (is this a bvh_eval joint CSV?)";
        return false;
      }
      if (x_col.empty()) {
        error = path + ": header has no <joint>_x/_y/_z columns";
        return false;
      }
      continue;
    }
    if (cells.size() != header.size()) {
      error = path + ":" + std::to_string(line_no) + ": expected " + std::to_string(header.size()) +
              " cells, found " + std::to_string(cells.size());
      return false;
    }
    double frame = 0.0;
    if (!ParseNumber(cells[static_cast<std::size_t>(frame_col)], frame)) {
      error = path + ":" + std::to_string(line_no) + ": 'frame' is not a number";
      return false;
    }
    JointFrame& jf = frames[static_cast<int>(frame)];
    for (const auto& [joint, col] : x_col) {
      glm::vec3 p{0.0f};
      for (std::size_t k = 0; k < 3; ++k) {
        double v = 0.0;
        if (!ParseNumber(cells[col + k], v)) {
          error = path + ":" + std::to_string(line_no) + ": '" + header[col + k] + "' is not a number";
          return false;
        }
        p[static_cast<glm::length_t>(k)] = static_cast<float>(v);
      }
      jf.joint_m[joint] = p;
    }
  }
  if (header.empty()) {
    error = path + ": no header row found";
    return false;
  }
  if (frames.empty()) {
    error = path + ": no frames";
    return false;
  }
  return true;
}

}  // namespace proprio::ik::io
