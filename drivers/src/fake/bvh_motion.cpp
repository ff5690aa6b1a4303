// BvhMotionSource: canonical clip frames, a prepended calibration T-pose, and sampling
// between frames (Catmull-Rom positions, slerp orientations) so synthesised
// accelerometers see a smooth trajectory rather than 30 Hz corners.
#include "proprio/drivers/fake/bvh_motion.hpp"

#include <algorithm>
#include <cmath>

#include "bvh_canonical.hpp"
#include "scripted_body.hpp"

namespace proprio::drivers::fake {

namespace {

glm::vec3 catmull_rom(const glm::vec3& p0, const glm::vec3& p1, const glm::vec3& p2, const glm::vec3& p3, float a) {
  const float a2 = a * a;
  const float a3 = a2 * a;
  return 0.5f * (2.0f * p1 + (p2 - p0) * a + (2.0f * p0 - 5.0f * p1 + 4.0f * p2 - p3) * a2 +
                 (3.0f * p1 - p0 - 3.0f * p2 + p3) * a3);
}

}  // namespace

std::unique_ptr<BvhMotionSource> BvhMotionSource::load(const std::string& path, std::string& error,
                                                       const BvhReplayOptions& options) {
  const auto clip = load_bvh_file(path, error);
  if (!clip) return nullptr;
  auto src = from_clip(*clip, error, options);
  if (!src) error = path + ": " + error;
  return src;
}

std::unique_ptr<BvhMotionSource> BvhMotionSource::from_clip(const BvhClip& clip, std::string& error,
                                                            const BvhReplayOptions& options) {
  error.clear();
  if (options.tpose_hold_ns < 0 || options.tpose_blend_ns < 0) {
    error = "T-pose hold and blend times must not be negative";
    return nullptr;
  }
  auto canon = detail::canonicalize(clip, options.position_mode, error);
  if (!canon) return nullptr;
  std::unique_ptr<BvhMotionSource> src(new BvhMotionSource());
  src->options_ = options;
  src->frame_time_s_ = canon->frame_time_s;
  src->calib_ = canon->calib;
  src->joints_ = std::move(canon->joints);
  const std::size_t F = clip.frame_count();
  src->frames_.resize(F);
  auto fq = [](const glm::dquat& q) { return glm::quat(static_cast<float>(q.w), static_cast<float>(q.x),
                                                      static_cast<float>(q.y), static_cast<float>(q.z)); };
  for (std::size_t f = 0; f < F; ++f) {
    BodyTruth& t = src->frames_[f];
    t.T_world_head = {glm::vec3(src->joint(f, CanonicalJoint::head)), fq(canon->head_q[f])};
    t.T_world_left = {glm::vec3(src->joint(f, CanonicalJoint::l_wrist)), fq(canon->left_q[f])};
    t.T_world_right = {glm::vec3(src->joint(f, CanonicalJoint::r_wrist)), fq(canon->right_q[f])};
    t.source_frame = static_cast<std::int64_t>(f);
    t.posture = canon->labels[f];
  }
  // The same person in a T-pose: head at the clip's standing head height above where it
  // starts, level and facing -Z (identity, as every device is at frame 0); wrists at the
  // clip's shoulder height, the calibrated span apart, centred between the shoulders.
  const glm::dvec3 head0 = src->joint(0, CanonicalJoint::head);
  const glm::dvec3 mid0 = 0.5 * (src->joint(0, CanonicalJoint::l_shoulder) + src->joint(0, CanonicalJoint::r_shoulder));
  const double half_span = 0.5 * src->calib_.arm_span_m;
  BodyTruth& tp = src->tpose_;
  tp.T_world_head.position_m = glm::vec3(glm::dvec3{head0.x, src->calib_.head_height_m, head0.z});
  tp.T_world_left.position_m = glm::vec3(glm::dvec3{mid0.x - half_span, src->calib_.shoulder_height_m, mid0.z});
  tp.T_world_right.position_m = glm::vec3(glm::dvec3{mid0.x + half_span, src->calib_.shoulder_height_m, mid0.z});
  tp.source_frame = -1;
  tp.posture = Posture::stand;
  return src;
}

std::int64_t BvhMotionSource::frame_time_ns(std::size_t f) const noexcept {
  return prefix_ns() + static_cast<std::int64_t>(std::llround(static_cast<double>(f) * frame_time_s_ * 1e9));
}

std::int64_t BvhMotionSource::duration_ns() const noexcept { return frame_time_ns(frames_.size() - 1); }

bool BvhMotionSource::sample(std::int64_t t_ns, BodyTruth& out) const noexcept {
  if (t_ns < 0 || t_ns > duration_ns()) return false;
  if (t_ns < options_.tpose_hold_ns) {
    out = tpose_;
    return true;
  }
  if (t_ns < prefix_ns()) {
    // Move from the T-pose onto the clip's own trajectory, extrapolated back from frame 0
    // at its initial velocity, so a clip that starts mid-walk joins without a velocity
    // step (which would spike, and clip, the synthesised accelerometers).
    const double blend_s = static_cast<double>(options_.tpose_blend_ns) * 1e-9;
    const float w = detail::smoother(static_cast<float>(static_cast<double>(t_ns - options_.tpose_hold_ns) * 1e-9 / blend_s));
    const auto before_s = static_cast<float>(static_cast<double>(t_ns - prefix_ns()) * 1e-9);  // <= 0
    const BodyTruth& f0 = frames_.front();
    const BodyTruth& f1 = frames_[std::min<std::size_t>(1, frames_.size() - 1)];
    const auto dt = static_cast<float>(frame_time_s_);
    auto device = [&](Pose BodyTruth::*m) {
      const glm::vec3 v0 = ((f1.*m).position_m - (f0.*m).position_m) / dt;
      const glm::vec3 on_clip = (f0.*m).position_m + v0 * before_s;
      return Pose{(tpose_.*m).position_m + (on_clip - (tpose_.*m).position_m) * w,
                  glm::slerp((tpose_.*m).orientation, (f0.*m).orientation, w)};
    };
    out.T_world_head = device(&BodyTruth::T_world_head);
    out.T_world_left = device(&BodyTruth::T_world_left);
    out.T_world_right = device(&BodyTruth::T_world_right);
    out.source_frame = -1;
    out.posture = Posture::stand;
    return true;
  }
  const double u = static_cast<double>(t_ns - prefix_ns()) * 1e-9 / frame_time_s_;
  const std::size_t last = frames_.size() - 1;
  const auto i = std::min(static_cast<std::size_t>(std::floor(u + 1e-9)), last);
  const float a = i == last ? 0.0f : static_cast<float>(std::clamp(u - static_cast<double>(i), 0.0, 1.0));
  const BodyTruth& f1 = frames_[i];
  const BodyTruth& f2 = frames_[std::min(i + 1, last)];
  const BodyTruth& f0 = frames_[i == 0 ? 0 : i - 1];
  const BodyTruth& f3 = frames_[std::min(i + 2, last)];
  auto device = [&](Pose BodyTruth::*m) {
    Pose p;
    p.position_m = catmull_rom((f0.*m).position_m, (f1.*m).position_m, (f2.*m).position_m, (f3.*m).position_m, a);
    p.orientation = glm::slerp((f1.*m).orientation, (f2.*m).orientation, a);
    return p;
  };
  out.T_world_head = device(&BodyTruth::T_world_head);
  out.T_world_left = device(&BodyTruth::T_world_left);
  out.T_world_right = device(&BodyTruth::T_world_right);
  const BodyTruth& nearest = a < 0.5f ? f1 : f2;
  out.source_frame = nearest.source_frame;
  out.posture = nearest.posture;
  return true;
}

}  // namespace proprio::drivers::fake
