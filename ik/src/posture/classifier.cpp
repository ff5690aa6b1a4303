// PostureClassifier: validation and dispatch to the three modes.
#include "proprio/ik/posture/classifier.hpp"

#include <algorithm>
#include <cmath>

#include "proprio/ik/posture/regions.hpp"

namespace proprio::ik {
namespace {

bool Finite(const glm::vec3& v) noexcept {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Heights outside this range are not a calibrated standing adult or child.
constexpr float kMinStandingHeadHeight_m = 0.5f;
constexpr float kMaxStandingHeadHeight_m = 2.5f;

// Paper modes: a point on a region boundary is a coin toss (0.5); 5 % of h inside it is sure.
float ConfidenceFromMargin(float margin_m, float h_m) noexcept {
  const float scale_m = 0.05f * h_m;
  return 0.5f + 0.5f * std::clamp(margin_m / scale_m, 0.0f, 1.0f);
}

}  // namespace

bool PostureClassifier::Validate(const PostureInput& in) const noexcept {
  const glm::quat& q = in.head_orientation_body;
  const float qn = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
  if (!Finite(in.head_body_m) || !std::isfinite(qn) || qn < 0.25f) return false;
  if (in.hands_valid && (!Finite(in.left_hand_body_m) || !Finite(in.right_hand_body_m))) {
    return false;
  }
  if (in.head_world_valid && (!Finite(in.head_world_m) || !std::isfinite(in.heading_rad))) {
    return false;
  }
  const float h_m = in.standing_head_height_m;
  return std::isfinite(h_m) && h_m >= kMinStandingHeadHeight_m && h_m <= kMaxStandingHeadHeight_m;
}

bool PostureClassifier::Run(const PostureInput& in, PostureOutput& out) noexcept {
  if (!Validate(in)) return false;
  const float h_m = in.standing_head_height_m;
  const glm::vec3& p = in.head_body_m;
  switch (mode_) {
    case PostureMode::paper_exact: {
      // The paper's side section: x forward, its z is our y (up); sideways is ignored.
      const posture::RegionResult r = posture::ClassifyPaperExact(p.x, p.y, h_m);
      out = {r.state, ConfidenceFromMargin(r.margin_m, h_m)};
      return true;
    }
    case PostureMode::paper_sensible: {
      const float d_m = std::hypot(p.x, p.z);  // horizontal distance, any direction
      const posture::RegionResult r = posture::ClassifyPaperSensible(d_m, p.y, h_m);
      out = {r.state, ConfidenceFromMargin(r.margin_m, h_m)};
      return true;
    }
    case PostureMode::improved:
      posture::RunImproved(params_, in, improved_, out);
      return true;
  }
  return false;
}

void PostureClassifier::Reset() noexcept { improved_ = posture::ImprovedState{}; }

}  // namespace proprio::ik
