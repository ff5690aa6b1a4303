// Replays a real BVH clip as a MotionSource, with exactly the conventions of
// `bvh_eval.py export` (../shared/docs/body-benchmark.md §3): metres, +Y up, floor y = 0
// at the 1st percentile of the lowest foot point, body facing -Z and pelvis at x = z = 0
// at frame 0; device points are the head and wrist joints (no offsets); device
// orientation q(t) = R_joint(t) R_joint(0)^T. A synthetic calibration T-pose of the same
// person is prepended so calibration runs as for a real user.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "proprio/drivers/fake/bvh.hpp"
#include "proprio/drivers/fake/motion_source.hpp"

namespace proprio::drivers::fake {

// The 17 canonical joints of bvh_eval.py, in its order.
enum class CanonicalJoint : std::uint8_t {
  pelvis, spine, chest, neck, head, l_shoulder, l_elbow, l_wrist, r_shoulder, r_elbow, r_wrist,
  l_hip, l_knee, l_ankle, r_hip, r_knee, r_ankle
};
inline constexpr std::size_t kCanonicalJointCount = 17;

// What the clip says about its person (bvh_eval.py's calib_* values).
struct BvhCalibration {
  double head_height_m = 0.0;    // head joint, median over the first 0.5 s
  double arm_span_m = 0.0;       // T-pose wrist-to-wrist span from bone lengths
  double shoulder_height_m = 0.0;  // mean shoulder joint height, median over the first 0.5 s
  double pelvis_height_m = 0.0;
  double metres_per_unit = 0.0;  // detected file units
};

struct BvhReplayOptions {
  BvhPositionMode position_mode = BvhPositionMode::automatic;
  std::int64_t tpose_hold_ns = 2'000'000'000;   // still T-pose
  std::int64_t tpose_blend_ns = 1'000'000'000;  // smooth move from the T-pose into frame 0
};

class BvhMotionSource final : public MotionSource {
 public:
  // nullptr and a one-line reason for unreadable files, unmappable skeletons or unknown units.
  static std::unique_ptr<BvhMotionSource> load(const std::string& path, std::string& error,
                                               const BvhReplayOptions& options = {});
  static std::unique_ptr<BvhMotionSource> from_clip(const BvhClip& clip, std::string& error,
                                                    const BvhReplayOptions& options = {});

  bool sample(std::int64_t t_ns, BodyTruth& out) const noexcept override;
  std::int64_t duration_ns() const noexcept override;

  [[nodiscard]] std::size_t frame_count() const noexcept { return frames_.size(); }
  [[nodiscard]] double fps() const noexcept { return 1.0 / frame_time_s_; }
  // Device poses (and the ground-truth posture label) of clip frame f, as exported.
  [[nodiscard]] const BodyTruth& frame(std::size_t f) const noexcept { return frames_[f]; }
  // Canonical joint positions of clip frame f (bvh_eval.py's gt.csv).
  [[nodiscard]] glm::dvec3 joint(std::size_t f, CanonicalJoint j) const noexcept {
    return joints_[f * kCanonicalJointCount + static_cast<std::size_t>(j)];
  }
  [[nodiscard]] const BvhCalibration& calibration() const noexcept { return calib_; }
  // Motion time of clip frame f (after the prepended T-pose).
  [[nodiscard]] std::int64_t frame_time_ns(std::size_t f) const noexcept;
  [[nodiscard]] std::int64_t prefix_ns() const noexcept { return options_.tpose_hold_ns + options_.tpose_blend_ns; }
  [[nodiscard]] const BodyTruth& tpose() const noexcept { return tpose_; }

 private:
  BvhMotionSource() = default;
  std::vector<BodyTruth> frames_;
  std::vector<glm::dvec3> joints_;
  BodyTruth tpose_;
  BvhCalibration calib_;
  BvhReplayOptions options_;
  double frame_time_s_ = 1.0 / 30.0;
};

}  // namespace proprio::drivers::fake
