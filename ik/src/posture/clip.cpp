// Readers for bvh_eval.py's sparse-input and ground-truth CSVs (posture scoring only).
#include "proprio/ik/posture/clip.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace proprio::ik::posture {
namespace {

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  return out;
}

}  // namespace

const char* PostureName(Posture s) noexcept {
  switch (s) {
    case Posture::stand: return "stand";
    case Posture::crouch: return "crouch";
    case Posture::lean: return "lean";
    case Posture::step: return "step";
  }
  return "?";
}

bool ParsePosture(const std::string& name, Posture& out) noexcept {
  for (Posture s : {Posture::stand, Posture::crouch, Posture::lean, Posture::step}) {
    if (name == PostureName(s)) {
      out = s;
      return true;
    }
  }
  return false;
}

bool ReadSparseClip(const std::string& path, Clip& clip, std::string& error) {
  std::ifstream f(path);
  if (!f) {
    error = "cannot open " + path;
    return false;
  }
  clip = Clip{};
  std::string line;
  std::map<std::string, std::size_t> col;
  long line_no = 0;
  const std::string calib_key = "# calib_hmd_height_m=";
  const std::string head_key = "# calib_head_height_m=";
  const std::string offset_key = "# hmd_offset_m=";
  while (std::getline(f, line)) {
    ++line_no;
    if (line.empty()) continue;
    if (line[0] == '#') {
      if (line.rfind(calib_key, 0) == 0) {
        clip.hmd_height_m = std::strtof(line.c_str() + calib_key.size(), nullptr);
      } else if (line.rfind(head_key, 0) == 0) {
        clip.head_joint_height_m = std::strtof(line.c_str() + head_key.size(), nullptr);
      } else if (line.rfind(offset_key, 0) == 0) {
        const auto v = SplitCsv(line.substr(offset_key.size()));
        if (v.size() != 3) {
          error = path + ":" + std::to_string(line_no) + ": hmd_offset_m needs x,y,z";
          return false;
        }
        for (std::size_t i = 0; i < 3; ++i) {
          clip.hmd_offset_m[static_cast<glm::length_t>(i)] = std::strtof(v[i].c_str(), nullptr);
        }
      }
      continue;
    }
    const auto cells = SplitCsv(line);
    if (col.empty()) {
      for (std::size_t i = 0; i < cells.size(); ++i) col[cells[i]] = i;
      for (const char* need : {"frame", "time_s", "head_px", "head_qw", "lhand_py", "rhand_py"}) {
        if (!col.count(need)) {
          error = path + ": header has no column '" + need + "' (is this a .sparse.csv?)";
          return false;
        }
      }
      continue;
    }
    auto num = [&](const char* name) -> float {
      const auto it = col.find(name);
      if (it == col.end() || it->second >= cells.size()) return NAN;
      const char* s = cells[it->second].c_str();
      char* end = nullptr;
      const float v = std::strtof(s, &end);
      return end == s ? NAN : v;
    };
    ClipFrame fr;
    fr.frame = static_cast<long>(num("frame"));
    fr.time_s = static_cast<double>(num("time_s"));
    fr.head_m = {num("head_px"), num("head_py"), num("head_pz")};
    fr.head_q = glm::quat(num("head_qw"), num("head_qx"), num("head_qy"), num("head_qz"));
    fr.left_hand_m = {num("lhand_px"), num("lhand_py"), num("lhand_pz")};
    fr.right_hand_m = {num("rhand_px"), num("rhand_py"), num("rhand_pz")};
    const float check = fr.head_m.x + fr.head_m.y + fr.head_m.z + fr.head_q.w + fr.head_q.x +
                        fr.head_q.y + fr.head_q.z;
    if (!std::isfinite(check) || !std::isfinite(fr.time_s)) {
      error = path + ":" + std::to_string(line_no) + ": row has a missing or non-numeric value";
      return false;
    }
    clip.frames.push_back(fr);
  }
  if (!(clip.hmd_height_m > 0.0f)) {
    error = path + ": no '# calib_hmd_height_m=' line (export it with bvh_eval.py export)";
    return false;
  }
  if (clip.frames.empty()) {
    error = path + ": no frames";
    return false;
  }
  return true;
}

bool ReadGtStates(const std::string& path, std::map<long, Posture>& states, std::string& error) {
  std::ifstream f(path);
  if (!f) {
    error = "cannot open " + path;
    return false;
  }
  states.clear();
  std::string line;
  std::size_t frame_col = 0, state_col = 0;
  bool have_header = false;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto cells = SplitCsv(line);
    if (!have_header) {
      const auto fi = std::find(cells.begin(), cells.end(), "frame");
      const auto si = std::find(cells.begin(), cells.end(), "state");
      if (fi == cells.end() || si == cells.end()) {
        error = path + ": header needs 'frame' and 'state' columns";
        return false;
      }
      frame_col = static_cast<std::size_t>(fi - cells.begin());
      state_col = static_cast<std::size_t>(si - cells.begin());
      have_header = true;
      continue;
    }
    Posture s{};
    if (cells.size() > std::max(frame_col, state_col) && ParsePosture(cells[state_col], s)) {
      states[std::strtol(cells[frame_col].c_str(), nullptr, 10)] = s;
    }
  }
  if (!have_header) {
    error = path + ": empty file";
    return false;
  }
  return true;
}

}  // namespace proprio::ik::posture
