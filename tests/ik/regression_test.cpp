// Regression on the shared mocap clips (../shared/data/mocap): export with bvh_eval.py,
// solve in-process, score MPJPE against the ground truth. Thresholds sit slightly above
// what the solver reaches today (docs/body.md), so a regression fails loudly.
// Skipped, loudly, when the shared data or python3+numpy are absent.
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "proprio/ik/body_solver.hpp"
#include "proprio/ik/io/sparse_csv.hpp"
#include "proprio_test/worst.hpp"

namespace proprio::ik {
namespace {

namespace fs = std::filesystem;

struct GroundTruth {
  std::map<int, std::vector<glm::vec3>> joints;  // frame -> 17 joints (bvh_eval order)
};

bool ReadGt(const std::string& path, GroundTruth& gt) {
  std::ifstream f(path);
  std::string line;
  std::vector<int> col;
  int frame_col = -1;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    if (col.empty()) {
      for (const auto& j : io::kScoredJoints) {
        for (const char* ax : {"_x", "_y", "_z"}) {
          const auto it = std::find(cells.begin(), cells.end(), std::string(j.name) + ax);
          if (it == cells.end()) return false;
          col.push_back(static_cast<int>(it - cells.begin()));
        }
      }
      frame_col = static_cast<int>(std::find(cells.begin(), cells.end(), "frame") - cells.begin());
      continue;
    }
    std::vector<glm::vec3> js(17);
    for (std::size_t k = 0; k < 17; ++k) {
      for (std::size_t a = 0; a < 3; ++a) js[k][static_cast<int>(a)] = std::stof(cells[static_cast<std::size_t>(col[k * 3 + a])]);
    }
    gt.joints[std::stoi(cells[static_cast<std::size_t>(frame_col)])] = js;
  }
  return !gt.joints.empty();
}

TEST(SharedClipRegression, MpjpeStaysWithinThresholds) {
  const fs::path shared = PROPRIO_SHARED_DIR;
  const fs::path tool = shared / "tools" / "bvh_eval.py";
  const fs::path mocap = shared / "data" / "mocap";
  if (!fs::exists(tool) || !fs::is_directory(mocap)) {
    GTEST_SKIP() << "\n*** SKIPPED: shared mocap data not found at " << mocap
                 << " -- the body-solver regression did NOT run ***";
  }
  const char* python = "/usr/bin/python3";
  if (std::system((std::string(python) + " -c 'import numpy' 2>/dev/null").c_str()) != 0) {
    GTEST_SKIP() << "\n*** SKIPPED: " << python
                 << " with numpy is needed to export the clips -- the regression did NOT run ***";
  }
  // A fresh folder per run: exports cached across runs could outlive a change to the tool
  // or the clips and score stale data.
  const fs::path work = fs::temp_directory_path() / ("proprio_ik_regression_" + std::to_string(::getpid()));
  fs::remove_all(work);
  fs::create_directories(work);
  struct RemoveAtExit {
    fs::path dir;
    ~RemoveAtExit() {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  } remove_at_exit{work};
  double sum_all = 0.0, sum_lower = 0.0, sum_hands = 0.0;
  long frames = 0;
  int clips = 0;
  for (const auto& entry : fs::directory_iterator(mocap)) {
    if (entry.path().extension() != ".bvh") continue;
    const std::string name = entry.path().stem().string();
    const fs::path prefix = work / name;
    const std::string cmd = std::string(python) + " " + tool.string() + " export " +
                            entry.path().string() + " --out-prefix " + prefix.string() + " >/dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    io::SparseClip clip;
    std::string err;
    ASSERT_TRUE(io::ReadSparseCsv(prefix.string() + ".sparse.csv", clip, err)) << err;
    GroundTruth gt;
    ASSERT_TRUE(ReadGt(prefix.string() + ".gt.csv", gt)) << name;
    BodySolverConfig cfg;
    BodyProfile profile;
    io::ConfigureFromClip(clip, cfg, profile);
    BodySolver solver(cfg);
    solver.SetProfile(profile, clip.input.front().t_ns);
    BodyOutput out;
    double clip_sum = 0.0;
    long clip_frames = 0;
    std::array<glm::vec3, 2> planted_at{};
    std::array<bool, 2> was_planted{};
    float max_slide_m = 0.0f;
    for (std::size_t i = 0; i < clip.input.size(); ++i) {
      ASSERT_TRUE(solver.Run(clip.input[i], out));
      // Planted-foot sliding: the output ankle's horizontal drift while its foot is planted.
      for (std::size_t s = 0; s < 2; ++s) {
        const glm::vec3 a = out.joints_world[index(s == 0 ? Bone::leftFoot : Bone::rightFoot)].position_m;
        const bool planted = solver.diagnostics().foot_planted[s];
        if (planted && was_planted[s]) {
          max_slide_m = proprio::test::WorseOf(max_slide_m, std::hypot(a.x - planted_at[s].x, a.z - planted_at[s].z));
        } else if (planted) {
          planted_at[s] = a;
        }
        was_planted[s] = planted;
      }
      const auto it = gt.joints.find(clip.frame[i]);
      if (it == gt.joints.end()) continue;
      double all = 0.0, lower = 0.0, hands = 0.0;
      for (std::size_t k = 0; k < 17; ++k) {
        const double e = glm::length(out.joints_world[index(io::kScoredJoints[k].bone)].position_m - it->second[k]);
        all += e;
        const std::string j = io::kScoredJoints[k].name;
        if (j == "pelvis" || j.find("hip") != std::string::npos || j.find("knee") != std::string::npos ||
            j.find("ankle") != std::string::npos) lower += e;
        if (j.find("wrist") != std::string::npos) hands += e;
      }
      sum_all += all / 17.0;
      sum_lower += lower / 7.0;
      sum_hands += hands / 2.0;
      clip_sum += all / 17.0;
      ++frames;
      ++clip_frames;
    }
    ASSERT_GT(clip_frames, 0) << name;
    const double clip_cm = 100.0 * clip_sum / static_cast<double>(clip_frames);
    std::printf("  %-45s MPJPE %5.1f cm (%ld frames)\n", name.c_str(), clip_cm, clip_frames);
    EXPECT_LT(clip_cm, 16.0) << name << ": worse than any clip reaches today (naive is 10-28 cm)";
    EXPECT_LT(max_slide_m, 0.01f) << name << ": a planted foot slid (target <= 1 cm)";
    ++clips;
  }
  ASSERT_EQ(clips, 13) << "expected the 13 shared clips";
  const double all_cm = 100.0 * sum_all / static_cast<double>(frames);
  const double lower_cm = 100.0 * sum_lower / static_cast<double>(frames);
  const double hands_cm = 100.0 * sum_hands / static_cast<double>(frames);
  std::printf("  frame-weighted: MPJPE %.2f cm, lower %.2f cm, hands %.2f cm\n", all_cm, lower_cm, hands_cm);
  EXPECT_LT(all_cm, 6.90);  // today 6.72
  EXPECT_LT(lower_cm, 11.0);  // today 10.78
  EXPECT_LT(hands_cm, 0.5);
}

}  // namespace
}  // namespace proprio::ik
