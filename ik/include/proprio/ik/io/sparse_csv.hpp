// Reader of the sparse-input CSV of `bvh_eval.py export` (docs/body.md) and writer of the
// 17-joint CSV that `bvh_eval.py score` reads. Offline tooling only, not the hot path.
#pragma once

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "proprio/ik/body_io.hpp"
#include "proprio/ik/body_solver.hpp"

namespace proprio::ik::io {

struct SparseClip {
  std::map<std::string, std::string> meta;  // the leading `# key=value` lines
  std::vector<int> frame;
  std::vector<double> time_s;
  std::vector<BodyInput> input;
  [[nodiscard]] double MetaNumber(const std::string& key, double fallback) const;
};

// Returns false with a one-line message in `error` on any malformed input.
bool ReadSparseCsv(const std::string& path, SparseClip& clip, std::string& error);

// Solver configuration and body profile implied by the clip's header: device offsets
// (hmd_offset_m, hand_offset_m) and the calibration values (calib_head_height_m,
// calib_arm_span_m), which stand in for the T-pose the clips do not contain.
void ConfigureFromClip(const SparseClip& clip, BodySolverConfig& config, BodyProfile& profile);

// The 17 scored joints in bvh_eval order and the VRM bone each one reads.
struct ScoredJoint {
  const char* name;
  Bone bone;
};
extern const ScoredJoint kScoredJoints[17];

const char* PostureName(Posture p) noexcept;

// Writes the header row (frame,time_s,<joint>_x.._z...,state,l_planted,r_planted).
void WriteJointHeader(std::FILE* out);
void WriteJointRow(std::FILE* out, int frame, double time_s, const BodyOutput& body,
                   const BodyDiagnostics& diag);

}  // namespace proprio::ik::io
