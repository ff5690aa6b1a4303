// `proprio posture`: draw the paper's posture regions (--svg) and run the three classifiers
// on bvh_eval.py sparse clips (--in), scoring them against the matching .gt.csv (--score).
//
// Scoring harness, documented in docs/posture.md: the body frame is built from the head
// alone (the real solver gives the classifier its own): support centre = the head's floor
// projection at frame 0; heading = head yaw, dragged along once it differs by more than
// 15 deg (the paper's pelvis rule without the hands); after a step the support centre moves
// under the head once the head has been still (< 0.2 m/s) for 0.3 s, as planted feet would.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>

#include "command.hpp"
#include "proprio/ik/posture/classifier.hpp"
#include "proprio/ik/posture/regions_svg.hpp"

namespace {

using proprio::ik::Posture;
using proprio::ik::PostureMode;

struct Frame {
  long frame = 0;
  double time_s = 0.0;
  glm::vec3 head{0.0f}, lhand{0.0f}, rhand{0.0f};
  glm::quat head_q{1.0f, 0.0f, 0.0f, 0.0f};
};

struct Clip {
  float hmd_height_m = 0.0f;
  std::vector<Frame> frames;
};

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  return out;
}

// Reads a bvh_eval.py sparse CSV; on failure returns false with a one-line reason.
bool ReadSparse(const std::string& path, Clip& clip, std::string& error) {
  std::ifstream f(path);
  if (!f) {
    error = "cannot open " + path;
    return false;
  }
  std::string line;
  std::map<std::string, std::size_t> col;
  long line_no = 0;
  while (std::getline(f, line)) {
    ++line_no;
    if (line.empty()) continue;
    if (line[0] == '#') {
      const auto eq = line.find('=');
      if (eq != std::string::npos && line.compare(2, eq - 2, "calib_hmd_height_m") == 0) {
        clip.hmd_height_m = std::strtof(line.c_str() + eq + 1, nullptr);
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
      char* end = nullptr;
      const float v = std::strtof(cells[it->second].c_str(), &end);
      return end == cells[it->second].c_str() ? NAN : v;
    };
    Frame fr;
    fr.frame = static_cast<long>(num("frame"));
    fr.time_s = static_cast<double>(num("time_s"));
    fr.head = {num("head_px"), num("head_py"), num("head_pz")};
    fr.head_q = glm::quat(num("head_qw"), num("head_qx"), num("head_qy"), num("head_qz"));
    fr.lhand = {num("lhand_px"), num("lhand_py"), num("lhand_pz")};
    fr.rhand = {num("rhand_px"), num("rhand_py"), num("rhand_pz")};
    if (!std::isfinite(fr.head.x + fr.head.y + fr.head.z + fr.head_q.w) || !std::isfinite(fr.time_s)) {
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

// Ground-truth `state` per frame number from a bvh_eval.py .gt.csv.
bool ReadGtStates(const std::string& path, std::map<long, std::string>& states,
                  std::string& error) {
  std::ifstream f(path);
  if (!f) {
    error = "cannot open " + path;
    return false;
  }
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
    if (cells.size() > std::max(frame_col, state_col)) {
      states[std::strtol(cells[frame_col].c_str(), nullptr, 10)] = cells[state_col];
    }
  }
  return true;
}

const char* Name(Posture s) {
  switch (s) {
    case Posture::stand: return "stand";
    case Posture::crouch: return "crouch";
    case Posture::lean: return "lean";
    case Posture::step: return "step";
  }
  return "?";
}

float Yaw_rad(const glm::quat& q_world_head) {
  const glm::vec3 f = q_world_head * glm::vec3(0.0f, 0.0f, -1.0f);
  return std::atan2(-f.x, -f.z);  // 0 = facing -Z, positive = turned left (about +Y)
}

float WrapPi(float a) {
  const float two_pi = 2.0f * std::numbers::pi_v<float>;
  while (a > std::numbers::pi_v<float>) a -= two_pi;
  while (a < -std::numbers::pi_v<float>) a += two_pi;
  return a;
}

// The scoring harness's body frame (see the file comment).
class HeadOnlyBodyFrame {
 public:
  proprio::ik::PostureInput Make(const Frame& fr, float h_m, Posture last_state) {
    const float yaw = Yaw_rad(fr.head_q);
    if (!started_) {
      centre_ = {fr.head.x, fr.head.z};
      heading_rad_ = yaw;
      last_ = fr;
      started_ = true;
    }
    const float max_lag = 15.0f * std::numbers::pi_v<float> / 180.0f;
    const float diff = WrapPi(yaw - heading_rad_);
    if (std::abs(diff) > max_lag) heading_rad_ = WrapPi(yaw - std::copysign(max_lag, diff));
    // Re-plant after a step, once the head is still.
    const double dt_s = fr.time_s - last_.time_s;
    if (dt_s > 0.0) {
      const float v = std::hypot(fr.head.x - last_.head.x, fr.head.z - last_.head.z) /
                      static_cast<float>(dt_s);
      still_s_ = v < 0.2f ? still_s_ + static_cast<float>(dt_s) : 0.0f;
    }
    if (last_state == Posture::step && still_s_ >= 0.3f) centre_ = {fr.head.x, fr.head.z};
    last_ = fr;

    // T_world_body: origin on the floor at the centre, rotated by the heading about +Y.
    const glm::quat q_world_body_neg_z = glm::angleAxis(heading_rad_, glm::vec3(0, 1, 0));
    // Body axes: x forward (= world -Z at heading 0), y up, z right (= world +X).
    const glm::quat q_negz_to_body =
        glm::angleAxis(std::numbers::pi_v<float> / 2.0f, glm::vec3(0, 1, 0));  // +X -> -Z
    const glm::quat q_world_body = q_world_body_neg_z * q_negz_to_body;
    const glm::quat q_body_world = glm::conjugate(q_world_body);
    const glm::vec3 origin{centre_.x, 0.0f, centre_.y};
    proprio::ik::PostureInput in;
    in.t_ns = static_cast<std::int64_t>(std::llround(fr.time_s * 1e9));
    in.head_body_m = q_body_world * (fr.head - origin);
    in.head_orientation_body = q_body_world * fr.head_q;
    in.left_hand_body_m = q_body_world * (fr.lhand - origin);
    in.right_hand_body_m = q_body_world * (fr.rhand - origin);
    in.hands_valid = std::isfinite(fr.lhand.y + fr.rhand.y);
    in.standing_head_height_m = h_m;
    return in;
  }

 private:
  bool started_ = false;
  glm::vec2 centre_{0.0f};
  float heading_rad_ = 0.0f;
  float still_s_ = 0.0f;
  Frame last_{};
};

bool ParseMode(const std::string& s, PostureMode& m) {
  if (s == "exact" || s == "paper_exact") m = PostureMode::paper_exact;
  else if (s == "sensible" || s == "paper_sensible") m = PostureMode::paper_sensible;
  else if (s == "improved") m = PostureMode::improved;
  else return false;
  return true;
}

std::vector<Posture> Classify(const Clip& clip, PostureMode mode, std::vector<float>* conf) {
  proprio::ik::PostureClassifier classifier(mode);
  HeadOnlyBodyFrame body;
  std::vector<Posture> states;
  Posture last = Posture::stand;
  for (const Frame& fr : clip.frames) {
    proprio::ik::PostureOutput out{};
    if (!classifier.Run(body.Make(fr, clip.hmd_height_m, last), out)) out = {last, 0.0f};
    last = out.state;
    states.push_back(out.state);
    if (conf) conf->push_back(out.confidence);
  }
  return states;
}

std::string GtPathFor(const std::string& sparse) {
  const std::string suffix = ".sparse.csv";
  if (sparse.size() > suffix.size() &&
      sparse.compare(sparse.size() - suffix.size(), suffix.size(), suffix) == 0) {
    return sparse.substr(0, sparse.size() - suffix.size()) + ".gt.csv";
  }
  return sparse + ".gt.csv";
}

std::string BaseName(const std::string& p) {
  const auto slash = p.find_last_of('/');
  std::string b = slash == std::string::npos ? p : p.substr(slash + 1);
  const auto dot = b.find(".sparse.csv");
  return dot == std::string::npos ? b : b.substr(0, dot);
}

int Score(const std::vector<std::string>& inputs) {
  const PostureMode modes[] = {PostureMode::paper_exact, PostureMode::paper_sensible,
                               PostureMode::improved};
  long total = 0;
  long correct[3] = {0, 0, 0};
  long confusion[4][4] = {};  // improved mode, gt rows x predicted columns
  std::printf("| clip | frames | paper_exact | paper_sensible | improved |\n|---|---|---|---|---|\n");
  for (const auto& path : inputs) {
    Clip clip;
    std::string err;
    std::map<long, std::string> gt;
    if (!ReadSparse(path, clip, err) || !ReadGtStates(GtPathFor(path), gt, err)) {
      std::fprintf(stderr, "proprio posture: %s\n", err.c_str());
      return 1;
    }
    long n = 0;
    long ok[3] = {0, 0, 0};
    for (int m = 0; m < 3; ++m) {
      const auto states = Classify(clip, modes[m], nullptr);
      long nm = 0;
      for (std::size_t i = 0; i < states.size(); ++i) {
        const auto it = gt.find(clip.frames[i].frame);
        if (it == gt.end()) continue;
        ++nm;
        if (it->second == Name(states[i])) ++ok[m];
        if (m == 2) {
          for (int g = 0; g < 4; ++g) {
            if (it->second == Name(static_cast<Posture>(g))) {
              ++confusion[g][static_cast<int>(states[i])];
            }
          }
        }
      }
      n = nm;
      correct[m] += ok[m];
    }
    total += n;
    std::printf("| %s | %ld | %.1f %% | %.1f %% | %.1f %% |\n", BaseName(path).c_str(), n,
                100.0 * static_cast<double>(ok[0]) / static_cast<double>(std::max(n, 1L)),
                100.0 * static_cast<double>(ok[1]) / static_cast<double>(std::max(n, 1L)),
                100.0 * static_cast<double>(ok[2]) / static_cast<double>(std::max(n, 1L)));
  }
  const double t = static_cast<double>(std::max(total, 1L));
  std::printf("| **all, frame-weighted** | %ld | %.1f %% | %.1f %% | %.1f %% |\n", total,
              100.0 * static_cast<double>(correct[0]) / t, 100.0 * static_cast<double>(correct[1]) / t,
              100.0 * static_cast<double>(correct[2]) / t);
  std::printf("\nimproved, confusion (rows gt, cols predicted: stand crouch lean step)\n");
  for (int g = 0; g < 4; ++g) {
    std::printf("%-6s %5ld %5ld %5ld %5ld\n", Name(static_cast<Posture>(g)), confusion[g][0],
                confusion[g][1], confusion[g][2], confusion[g][3]);
  }
  return 0;
}

int RunPosture(int argc, char** argv) {
  CLI::App app{"posture classifier: region drawing and per-frame states on sparse clips"};
  std::string svg_path;
  float svg_h_m = 1.6f;
  std::vector<std::string> inputs;
  std::string mode_name = "improved";
  bool score = false;
  app.add_option("--svg", svg_path, "write the region drawing (both readings) to this file");
  app.add_option("--height", svg_h_m, "standing head height for the drawing [m]")
      ->check(CLI::Range(0.5f, 2.5f));
  app.add_option("--in", inputs, "bvh_eval.py .sparse.csv clip(s)");
  app.add_option("--mode", mode_name, "exact | sensible | improved (per-frame output)");
  app.add_flag("--score", score, "compare all three modes with the clips' .gt.csv states");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (svg_path.empty() && inputs.empty()) {
    std::fprintf(stderr, "proprio posture: give --svg OUT.svg and/or --in CLIP.sparse.csv\n");
    return 2;
  }
  if (!svg_path.empty()) {
    std::ofstream f(svg_path);
    f << proprio::ik::posture::RegionsSvg(svg_h_m);
    if (!f) {
      std::fprintf(stderr, "proprio posture: cannot write %s\n", svg_path.c_str());
      return 1;
    }
  }
  if (inputs.empty()) return 0;
  if (score) return Score(inputs);
  PostureMode mode{};
  if (!ParseMode(mode_name, mode)) {
    std::fprintf(stderr, "proprio posture: unknown --mode '%s' (exact, sensible, improved)\n",
                 mode_name.c_str());
    return 2;
  }
  std::printf("frame,time_s,state,confidence\n");
  for (const auto& path : inputs) {
    Clip clip;
    std::string err;
    if (!ReadSparse(path, clip, err)) {
      std::fprintf(stderr, "proprio posture: %s\n", err.c_str());
      return 1;
    }
    std::vector<float> conf;
    const auto states = Classify(clip, mode, &conf);
    for (std::size_t i = 0; i < states.size(); ++i) {
      std::printf("%ld,%.6f,%s,%.3f\n", clip.frames[i].frame, clip.frames[i].time_s,
                  Name(states[i]), static_cast<double>(conf[i]));
    }
  }
  return 0;
}

}  // namespace

PROPRIO_COMMAND("posture", "posture regions (--svg) and classifier scores on clips (--in)",
                RunPosture);
