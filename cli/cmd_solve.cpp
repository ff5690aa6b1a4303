// `proprio solve`: runs the body solver over a bvh_eval sparse CSV, causally (frame t
// sees nothing after t), and writes the 17-joint CSV that `bvh_eval.py score` reads.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "command.hpp"
#include "proprio/daemon/profile_store.hpp"
#include "proprio/ik/body_solver.hpp"
#include "proprio/ik/io/joint_csv.hpp"
#include "proprio/ik/io/sparse_csv.hpp"
#include "proprio/ik/naive_placement.hpp"

namespace {

// The solver's tunable parameters by name, so a sensitivity sweep (docs/body.md) can be
// rerun from the command line: `--param stepper.lift_m=0.09`.
struct NamedParam {
  const char* name;
  float& (*field)(proprio::ik::BodySolverConfig&);
};
#define PROPRIO_PARAM(path) {#path, [](proprio::ik::BodySolverConfig& c) -> float& { return c.path; }}
const NamedParam kParams[] = {
    PROPRIO_PARAM(spine_bend_limit_rad), PROPRIO_PARAM(chest_twist_share), PROPRIO_PARAM(travel_smoothing_s),
    PROPRIO_PARAM(upright_cos_lo), PROPRIO_PARAM(upright_cos_hi), PROPRIO_PARAM(walk_upright_lo_mps),
    PROPRIO_PARAM(walk_upright_hi_mps), PROPRIO_PARAM(walk_upright_max_drop), PROPRIO_PARAM(posture_bias_smoothing_s), PROPRIO_PARAM(support_smoothing_s),
    PROPRIO_PARAM(knee_out_share), PROPRIO_PARAM(stance_hold_share), PROPRIO_PARAM(stance_memory_s),
    PROPRIO_PARAM(stance_hold_max_m), PROPRIO_PARAM(stance_hold_lo_mps), PROPRIO_PARAM(stance_hold_hi_mps),
    PROPRIO_PARAM(heading.turn_threshold_rad), PROPRIO_PARAM(heading.turn_rate_radps), PROPRIO_PARAM(heading.hand_weight),
    PROPRIO_PARAM(heading.gaze_share), PROPRIO_PARAM(heading.anchor_time_s), PROPRIO_PARAM(heading.output_smoothing_s),
    PROPRIO_PARAM(pelvis.crouch_back_shift), PROPRIO_PARAM(pelvis.lean_back_shift), PROPRIO_PARAM(pelvis.classifier_weight),
    PROPRIO_PARAM(pelvis.hip_tilt_share), PROPRIO_PARAM(arm.hand_pole_weight), PROPRIO_PARAM(arm.hand_pole_full_share), PROPRIO_PARAM(arm.elbow_back_share),
    PROPRIO_PARAM(arm.reach_start), PROPRIO_PARAM(arm.max_clavicle_rad), PROPRIO_PARAM(stepper.stance_half_width_m),
    PROPRIO_PARAM(stepper.walk_half_width_m), PROPRIO_PARAM(stepper.ankle_behind_m), PROPRIO_PARAM(stepper.step_threshold_m),
    PROPRIO_PARAM(stepper.walk_threshold_m), PROPRIO_PARAM(stepper.support_radius_m), PROPRIO_PARAM(stepper.turn_threshold_rad),
    PROPRIO_PARAM(stepper.swing_time_s), PROPRIO_PARAM(stepper.lift_m), PROPRIO_PARAM(stepper.lift_full_distance_m), PROPRIO_PARAM(stepper.lift_min_share), PROPRIO_PARAM(stepper.walk_swing_launch), PROPRIO_PARAM(stepper.max_heel_lift_m),
    PROPRIO_PARAM(stepper.walk_speed_mps), PROPRIO_PARAM(stepper.lead_time_s), PROPRIO_PARAM(stepper.bob_min_dip_m),
    PROPRIO_PARAM(stepper.swing_share_of_period), PROPRIO_PARAM(stepper.walk_lead_share_of_period),
    PROPRIO_PARAM(stepper.walk_max_heel_lift_m), PROPRIO_PARAM(stepper.bob_land_phase), PROPRIO_PARAM(stepper.bob_land_s),
    PROPRIO_PARAM(stepper.bob_lift_window_s), PROPRIO_PARAM(stepper.arm_clock_speed_mps), PROPRIO_PARAM(stepper.arm_clock_hold_s),
    PROPRIO_PARAM(stepper.arm_min_swing_m), PROPRIO_PARAM(stepper.clock_rush_s), PROPRIO_PARAM(stepper.sway_min_mps), PROPRIO_PARAM(stepper.sway_average_s),
    PROPRIO_PARAM(leg_soft_reach_share), PROPRIO_PARAM(arm.soft_reach_share),
};
#undef PROPRIO_PARAM

bool SetParam(proprio::ik::BodySolverConfig& cfg, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos) return false;
  const std::string name = assignment.substr(0, eq);
  char* end = nullptr;
  const float value = std::strtof(assignment.c_str() + eq + 1, &end);
  if (end == assignment.c_str() + eq + 1 || *end != '\0' || !std::isfinite(value)) return false;
  for (const NamedParam& p : kParams) {
    if (name == p.name) {
      p.field(cfg) = value;
      return true;
    }
  }
  return false;
}

// `--oracle WHAT`: which of the solver's estimates the ground truth replaces (analysis only).
bool AddOracle(proprio::ik::BodyOracle& oracle, const std::string& what) {
  if (what == "heading") {
    oracle.heading = true;
  } else if (what == "pelvis") {
    oracle.pelvis_xz = oracle.pelvis_y = true;
  } else if (what == "pelvis-xz") {
    oracle.pelvis_xz = true;
  } else if (what == "ankles") {
    oracle.ankles_xz = oracle.ankles_y = true;
  } else if (what == "ankles-xz") {
    oracle.ankles_xz = true;
  } else {
    return false;
  }
  return true;
}

// The oracle's values for one frame; false when the ground truth lacks the frame or a joint.
bool OracleFrame(const std::map<int, proprio::ik::io::JointFrame>& truth, int frame, proprio::ik::BodyOracle& oracle) {
  const auto it = truth.find(frame);
  if (it == truth.end()) return false;
  const auto& j = it->second.joint_m;
  const auto pelvis = j.find("pelvis"), left = j.find("l_ankle"), right = j.find("r_ankle");
  const auto l_hip = j.find("l_hip"), r_hip = j.find("r_hip");
  if (pelvis == j.end() || left == j.end() || right == j.end() || l_hip == j.end() || r_hip == j.end()) return false;
  oracle.pelvis_m = pelvis->second;
  oracle.ankle_m = {left->second, right->second};
  // The hips' heading: their left -> right line is the body's +X (0 = facing -Z, +Y yaw).
  const glm::vec3 right_m = r_hip->second - l_hip->second;
  oracle.heading_rad = std::atan2(-right_m.z, right_m.x);
  return true;
}

int RunSolve(int argc, char** argv) {
  CLI::App app{"Solve a full body from head + hand poses (bvh_eval sparse CSV -> joint CSV)", "solve"};
  std::string in_path, out_path, mode = "improved", profile_path;
  float height_m = 0.0f, span_m = 0.0f;
  bool naive = false;
  std::vector<std::string> params, oracles;
  std::string oracle_path;
  app.add_option("--in", in_path, "CLIP.sparse.csv from `bvh_eval.py export`")->required();
  app.add_option("--out", out_path, "JOINTS.csv to write (17 joints, metres, state)")->required();
  app.add_option("--posture-mode", mode, "paper-exact | paper-sensible | improved")
      ->check(CLI::IsMember({"paper-exact", "paper-sensible", "improved"}));
  app.add_option("--profile", profile_path, "body profile file: loaded if present, saved after");
  app.add_option("--height", height_m, "manual stature in m (overrides the measured one)");
  app.add_option("--arm-span", span_m, "manual wrist-to-wrist span in m (overrides)");
  app.add_option("--param", params, "NAME=VALUE: set one solver parameter (e.g. stepper.lift_m=0.09), repeatable");
  app.add_flag("--naive", naive, "use the naive reference placement instead of the solver");
  app.add_option("--oracle-gt", oracle_path, "analysis only: CLIP.gt.csv whose values --oracle hands the solver");
  app.add_option("--oracle", oracles, "analysis only: heading | pelvis | pelvis-xz | ankles | ankles-xz, taken from --oracle-gt (repeatable)");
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
  for (const std::string& p : params) {
    if (!SetParam(cfg, p)) {
      std::fprintf(stderr, "proprio solve: bad --param '%s' (NAME=VALUE, NAME one of:", p.c_str());
      for (const NamedParam& n : kParams) std::fprintf(stderr, " %s", n.name);
      std::fprintf(stderr, ")\n");
      return 2;
    }
  }
  if (!profile_path.empty() && std::filesystem::exists(profile_path)) {
    // A profile that is there but unreadable is an error, never silently replaced by defaults
    // (and then overwritten on save).
    std::string err;
    const auto loaded = proprio::daemon::load_profile_file(profile_path, err);
    if (!loaded) {
      std::fprintf(stderr, "proprio solve: %s\n", err.c_str());
      return 2;
    }
    std::fprintf(stderr, "proprio solve: loaded body profile %s\n", profile_path.c_str());
    profile = *loaded;
  }
  if (height_m > 0.0f) profile.manual_height_m = height_m;
  if (span_m > 0.0f) profile.manual_wrist_span_m = span_m;

  proprio::ik::BodyOracle oracle;
  for (const std::string& w : oracles) {
    if (!AddOracle(oracle, w)) {
      std::fprintf(stderr, "proprio solve: bad --oracle '%s' (one of: heading pelvis pelvis-xz ankles ankles-xz)\n", w.c_str());
      return 2;
    }
  }
  std::map<int, proprio::ik::io::JointFrame> truth;
  if (oracles.empty() != oracle_path.empty()) {
    std::fprintf(stderr, "proprio solve: --oracle and --oracle-gt go together\n");
    return 2;
  }
  if (!oracle_path.empty() && !proprio::ik::io::ReadJointCsv(oracle_path, truth, error)) {
    std::fprintf(stderr, "proprio solve: %s\n", error.c_str());
    return 1;
  }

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
  for (const std::string& w : oracles) std::fprintf(out, "# oracle=%s (ground truth, analysis only)\n", w.c_str());
  proprio::ik::io::WriteJointHeader(out);
  proprio::ik::BodyOutput result;
  std::uint32_t generation = solver->profile().generation;
  std::size_t skipped = 0;
  for (std::size_t i = 0; i < clip.input.size(); ++i) {
    bool ok = false;
    if (naive) {
      proprio::ik::NaivePlacementJob job{&clip.input[i], &body, proprio::ik::HeadJointInDevice(cfg.head, body),
                                         &result};
      ok = job.Run();
    } else {
      const bool with_oracle = !truth.empty() && OracleFrame(truth, clip.frame[i], oracle);
      solver->SetOracle(with_oracle ? &oracle : nullptr);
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
    std::string err;
    if (!proprio::daemon::save_profile_file(profile_path, solver->profile(), err)) {
      std::fprintf(stderr, "proprio solve: %s\n", err.c_str());
      return 1;
    }
  }
  return 0;
}

}  // namespace

PROPRIO_COMMAND("solve", "solve a full body from a bvh_eval sparse CSV (offline)", RunSolve);
