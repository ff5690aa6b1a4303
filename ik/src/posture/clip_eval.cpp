// Head-only body frame and per-clip scoring of the posture classifier (clip_eval.hpp).
#include "proprio/ik/posture/clip_eval.hpp"

#include <cmath>
#include <numbers>

namespace proprio::ik::posture {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;
constexpr float kHeadingLag_rad = 15.0f * kPi / 180.0f;  // the paper's pelvis turn threshold
constexpr float kStillSpeed_mps = 0.2f;
constexpr float kStillForReplant_s = 0.3f;

float HeadYaw_rad(const glm::quat& q_world_head) {
  const glm::vec3 f = q_world_head * glm::vec3(0.0f, 0.0f, -1.0f);
  return std::atan2(-f.x, -f.z);  // 0 = facing -Z, positive = turned left (about +Y)
}

float WrapPi(float a) { return std::remainder(a, 2.0f * kPi); }

}  // namespace

PostureInput HeadOnlyBodyFrame::Make(const ClipFrame& fr, float h_m, Posture last_state) {
  const float yaw = HeadYaw_rad(fr.head_q);
  if (!started_) {
    centre_m_ = {fr.head_m.x, fr.head_m.z};
    heading_rad_ = yaw;
    last_ = fr;
    started_ = true;
  }
  const float diff = WrapPi(yaw - heading_rad_);
  if (std::abs(diff) > kHeadingLag_rad) {
    heading_rad_ = WrapPi(yaw - std::copysign(kHeadingLag_rad, diff));
  }
  const double dt_s = fr.time_s - last_.time_s;
  if (dt_s > 0.0) {
    const float v_mps = std::hypot(fr.head_m.x - last_.head_m.x, fr.head_m.z - last_.head_m.z) /
                        static_cast<float>(dt_s);
    still_s_ = v_mps < kStillSpeed_mps ? still_s_ + static_cast<float>(dt_s) : 0.0f;
  }
  if (last_state == Posture::step && still_s_ >= kStillForReplant_s) {
    centre_m_ = {fr.head_m.x, fr.head_m.z};
  }
  last_ = fr;

  // Body axes in the world: x forward (-Z turned by the heading), y up, z right.
  const glm::quat q_world_body = glm::angleAxis(heading_rad_, glm::vec3(0, 1, 0)) *
                                 glm::angleAxis(kPi / 2.0f, glm::vec3(0, 1, 0));
  const glm::quat q_body_world = glm::conjugate(q_world_body);
  const glm::vec3 origin{centre_m_.x, 0.0f, centre_m_.y};
  PostureInput in;
  in.t_ns = static_cast<std::int64_t>(std::llround(fr.time_s * 1e9));
  in.head_body_m = q_body_world * (fr.head_m - origin);
  in.head_orientation_body = q_body_world * fr.head_q;
  in.left_hand_body_m = q_body_world * (fr.left_hand_m - origin);
  in.right_hand_body_m = q_body_world * (fr.right_hand_m - origin);
  in.hands_valid = std::isfinite(fr.left_hand_m.y + fr.right_hand_m.y);
  in.standing_head_height_m = h_m;
  // The world head and the heading, as the solver gives them: the improved classifier takes
  // its velocity there, so its scores here and inside the solver agree.
  in.head_world_m = fr.head_m;
  in.heading_rad = heading_rad_;
  in.head_world_valid = true;
  return in;
}

std::vector<PostureOutput> ClassifyClip(const Clip& clip, PostureMode mode) {
  PostureClassifier classifier(mode);
  HeadOnlyBodyFrame body;
  std::vector<PostureOutput> out;
  out.reserve(clip.frames.size());
  // Like the solver, classify the head joint (skull base), not the headset point: a headset
  // in front of the eyes dips and moves forward whenever the user looks down.
  const bool to_joint = clip.head_joint_height_m > 0.0f;
  const float h_m = to_joint ? clip.head_joint_height_m : clip.hmd_height_m;
  PostureOutput last{};
  for (ClipFrame fr : clip.frames) {
    if (to_joint) fr.head_m -= fr.head_q * clip.hmd_offset_m;
    PostureOutput o = last;
    if (!classifier.Run(body.Make(fr, h_m, last.state), o)) o.confidence = 0.0f;
    out.push_back(o);
    last = o;
  }
  return out;
}

ClipScore ScoreClip(const Clip& clip, const std::map<long, Posture>& gt, PostureMode mode) {
  ClipScore score;
  const auto states = ClassifyClip(clip, mode);
  for (std::size_t i = 0; i < states.size(); ++i) {
    const auto it = gt.find(clip.frames[i].frame);
    if (it == gt.end()) continue;
    ++score.frames;
    if (it->second == states[i].state) ++score.correct;
    ++score.confusion[static_cast<std::size_t>(it->second)][static_cast<std::size_t>(states[i].state)];
  }
  return score;
}

}  // namespace proprio::ik::posture
