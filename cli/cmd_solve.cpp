// `proprio solve`: runs the body solver over a bvh_eval sparse CSV, causally (frame t
// sees nothing after t), and writes the 17-joint CSV that `bvh_eval.py score` reads.
#include <cstdio>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "command.hpp"
#include "proprio/ik/body_solver.hpp"
#include "proprio/ik/io/sparse_csv.hpp"
#include "proprio/ik/naive_placement.hpp"

namespace {

int RunSolve(int argc, char** argv) {
  CLI::App app{"Solve a full body from head + hand poses (bvh_eval sparse CSV -> joint CSV)", "solve"};
  std::string in_path, out_path, mode = "improved", profile_path;
  float height_m = 0.0f, span_m = 0.0f;
  bool naive = false;
  app.add_option("--in", in_path, "CLIP.sparse.csv from `bvh_eval.py export`")->required();
  app.add_option("--out", out_path, "JOINTS.csv to write (17 joints, metres, state)")->required();
  app.add_option("--posture-mode", mode, "paper-exact | paper-sensible | improved")
      ->check(CLI::IsMember({"paper-exact", "paper-sensible", "improved"}));
  app.add_option("--profile", profile_path, "body profile file: loaded if present, saved after");
  app.add_option("--height", height_m, "manual stature in m (overrides the measured one)");
  app.add_option("--arm-span", span_m, "manual wrist-to-wrist span in m (overrides)");
  app.add_flag("--naive", naive, "use the naive reference placement instead of the solver");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  proprio::ik::io::SparseClip clip;
  std::string error;
  if (!proprio::ik::io::ReadSparseCsv(in_path, clip, error)) {
    std::fprintf(stderr, "proprio solve: %s\n", error.c_str());
    return 1;
  }
  proprio::ik::BodySolverConfig cfg;
  proprio::ik::BodyProfile profile;
  proprio::ik::io::ConfigureFromClip(clip, cfg, profile);
  cfg.posture_mode = mode == "paper-exact"      ? proprio::ik::PostureMode::paper_exact
                     : mode == "paper-sensible" ? proprio::ik::PostureMode::paper_sensible
                                                : proprio::ik::PostureMode::improved;
  if (!profile_path.empty()) {
    char err[256] = {0};
    proprio::ik::BodyProfile loaded;
    if (proprio::ik::LoadProfile(loaded, profile_path.c_str(), err, sizeof err)) {
      std::fprintf(stderr, "proprio solve: loaded body profile %s\n", profile_path.c_str());
      profile = loaded;
    }
  }
  if (height_m > 0.0f) profile.manual_height_m = height_m;
  if (span_m > 0.0f) profile.manual_wrist_span_m = span_m;

  auto solver = std::make_unique<proprio::ik::BodySolver>(cfg);
  solver->SetProfile(profile, clip.input.front().t_ns);
  const proprio::ik::BodyDimensions body = solver->dimensions();

  std::FILE* out = std::fopen(out_path.c_str(), "w");
  if (out == nullptr) {
    std::fprintf(stderr, "proprio solve: cannot write '%s'\n", out_path.c_str());
    return 1;
  }
  std::fprintf(out, "# format=bvh_eval joints v1\n# solver=%s\n# posture_mode=%s\n# fps=%s\n",
               naive ? "naive_placement" : "proprio BodySolver", mode.c_str(),
               clip.meta.count("fps") ? clip.meta.at("fps").c_str() : "60");
  proprio::ik::io::WriteJointHeader(out);
  proprio::ik::BodyOutput result;
  std::uint32_t generation = solver->profile().generation;
  std::size_t skipped = 0;
  for (std::size_t i = 0; i < clip.input.size(); ++i) {
    bool ok = false;
    if (naive) {
      proprio::ik::NaivePlacementJob job{&clip.input[i], &body, cfg.head_joint_in_headset_m, &result};
      ok = job.Run();
    } else {
      ok = solver->Run(clip.input[i], result);
    }
    if (!ok) {
      ++skipped;
      continue;
    }
    if (result.calibration.generation != generation) {
      generation = result.calibration.generation;
      std::fprintf(stderr, "proprio solve: T-pose recalibration at frame %d: height %.3f m, span %.3f m\n",
                   clip.frame[i], static_cast<double>(result.calibration.height_m),
                   static_cast<double>(result.calibration.arm_span_m));
    }
    proprio::ik::io::WriteJointRow(out, clip.frame[i], clip.time_s[i], result, solver->diagnostics());
  }
  std::fclose(out);
  if (skipped > 0) std::fprintf(stderr, "proprio solve: %zu frames without a valid head pose skipped\n", skipped);
  if (!profile_path.empty()) {
    char err[256] = {0};
    if (!proprio::ik::SaveProfile(solver->profile(), profile_path.c_str(), err, sizeof err)) {
      std::fprintf(stderr, "proprio solve: %s\n", err);
      return 1;
    }
  }
  return 0;
}

}  // namespace

PROPRIO_COMMAND("solve", "solve a full body from a bvh_eval sparse CSV (offline)", RunSolve);
