// `proprio posture`: draw the paper's posture regions (--svg) and run the three classifiers
// on bvh_eval.py sparse clips (--in): per-frame states, or (--score) accuracy against the
// clips' .gt.csv. The head-only body frame used for scoring is described in
// ik/include/proprio/ik/posture/clip_eval.hpp and docs/posture.md.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "command.hpp"
#include "proprio/ik/posture/clip_eval.hpp"
#include "proprio/ik/posture/regions_svg.hpp"

namespace {

namespace pp = proprio::ik::posture;
using proprio::ik::Posture;
using proprio::ik::PostureMode;

bool ParseMode(const std::string& s, PostureMode& m) {
  if (s == "exact" || s == "paper_exact") m = PostureMode::paper_exact;
  else if (s == "sensible" || s == "paper_sensible") m = PostureMode::paper_sensible;
  else if (s == "improved") m = PostureMode::improved;
  else return false;
  return true;
}

std::string GtPathFor(const std::string& sparse) {
  const std::string suffix = ".sparse.csv";
  if (sparse.size() > suffix.size() &&
      sparse.compare(sparse.size() - suffix.size(), suffix.size(), suffix) == 0) {
    return sparse.substr(0, sparse.size() - suffix.size()) + ".gt.csv";
  }
  return sparse + ".gt.csv";
}

std::string ClipName(const std::string& p) {
  const auto slash = p.find_last_of('/');
  std::string b = slash == std::string::npos ? p : p.substr(slash + 1);
  const auto dot = b.find(".sparse.csv");
  return dot == std::string::npos ? b : b.substr(0, dot);
}

double Pct(long num, long den) {
  return 100.0 * static_cast<double>(num) / static_cast<double>(std::max(den, 1L));
}

// Markdown table, one row per clip, the three modes side by side, frame-weighted total.
int Score(const std::vector<std::string>& inputs) {
  const PostureMode modes[] = {PostureMode::paper_exact, PostureMode::paper_sensible,
                               PostureMode::improved};
  pp::ClipScore total[3];
  std::printf("| clip | frames | paper_exact | paper_sensible | improved |\n|---|---|---|---|---|\n");
  for (const auto& path : inputs) {
    pp::Clip clip;
    std::map<long, Posture> gt;
    std::string err;
    if (!pp::ReadSparseClip(path, clip, err) || !pp::ReadGtStates(GtPathFor(path), gt, err)) {
      std::fprintf(stderr, "proprio posture: %s\n", err.c_str());
      return 1;
    }
    pp::ClipScore s[3];
    for (int m = 0; m < 3; ++m) {
      s[m] = pp::ScoreClip(clip, gt, modes[m]);
      total[m].frames += s[m].frames;
      total[m].correct += s[m].correct;
      for (std::size_t g = 0; g < 4; ++g) {
        for (std::size_t p = 0; p < 4; ++p) total[m].confusion[g][p] += s[m].confusion[g][p];
      }
    }
    std::printf("| %s | %ld | %.1f %% | %.1f %% | %.1f %% |\n", ClipName(path).c_str(),
                s[2].frames, Pct(s[0].correct, s[0].frames), Pct(s[1].correct, s[1].frames),
                Pct(s[2].correct, s[2].frames));
  }
  std::printf("| **all, frame-weighted** | %ld | %.1f %% | %.1f %% | %.1f %% |\n", total[2].frames,
              Pct(total[0].correct, total[0].frames), Pct(total[1].correct, total[1].frames),
              Pct(total[2].correct, total[2].frames));
  std::printf("\nimproved, confusion (rows gt, cols predicted: stand crouch lean step)\n");
  for (std::size_t g = 0; g < 4; ++g) {
    const auto& row = total[2].confusion[g];
    std::printf("%-6s %5ld %5ld %5ld %5ld\n", pp::PostureName(static_cast<Posture>(g)), row[0],
                row[1], row[2], row[3]);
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
  PostureMode mode{};
  if (!ParseMode(mode_name, mode)) {
    std::fprintf(stderr, "proprio posture: unknown --mode '%s' (exact, sensible, improved)\n",
                 mode_name.c_str());
    return 2;
  }
  if (!svg_path.empty()) {
    std::ofstream f(svg_path);
    f << pp::RegionsSvg(svg_h_m);
    if (!f) {
      std::fprintf(stderr, "proprio posture: cannot write %s\n", svg_path.c_str());
      return 1;
    }
  }
  if (inputs.empty()) return 0;
  if (score) return Score(inputs);
  std::printf("frame,time_s,state,confidence\n");
  for (const auto& path : inputs) {
    pp::Clip clip;
    std::string err;
    if (!pp::ReadSparseClip(path, clip, err)) {
      std::fprintf(stderr, "proprio posture: %s\n", err.c_str());
      return 1;
    }
    const auto states = pp::ClassifyClip(clip, mode);
    for (std::size_t i = 0; i < states.size(); ++i) {
      std::printf("%ld,%.6f,%s,%.3f\n", clip.frames[i].frame, clip.frames[i].time_s,
                  pp::PostureName(states[i].state), static_cast<double>(states[i].confidence));
    }
  }
  return 0;
}

}  // namespace

PROPRIO_COMMAND("posture", "posture regions (--svg) and classifier scores on clips (--in)",
                RunPosture);
