// BVH -> canonical frame, following the facts of bvh_eval.py (../shared/tools, the
// project's scorer): joint-name tables, unit detection, floor, heading and pelvis origin.
#include "bvh_canonical.hpp"

#include <array>
#include <cctype>
#include <cmath>
#include <unordered_map>

#include "stats.hpp"

namespace proprio::drivers::fake::detail {

namespace {

using J = CanonicalJoint;
constexpr double kPi = 3.14159265358979323846;

// Candidate BVH names per canonical joint, first match wins (Bandai, CMU/iClone CC_Base,
// cgspeed, Mixamo, Daz and LAFAN1-style names, as bvh_eval.py lists them).
constexpr std::array<std::array<const char*, 8>, kCanonicalJointCount> kNames{{
    {"Hips", "CC_Base_Hip", "hip", "pelvis", "Hip", "root"},
    {"Spine", "CC_Base_Spine01", "abdomen", "spine1", "Spine01", "LowerBack"},
    {"Chest", "Spine1", "CC_Base_Spine02", "chest", "Spine2", "UpperChest", "Spine02"},
    {"Neck", "CC_Base_NeckTwist01", "neck", "Neck1", "NeckTwist01"},
    {"Head", "CC_Base_Head", "head"},
    {"UpperArm_L", "LeftArm", "CC_Base_L_Upperarm", "lShldr", "LeftUpperArm", "l_upperarm", "upperarm_l",
     "LeftShoulder_Arm"},
    {"LowerArm_L", "LeftForeArm", "CC_Base_L_Forearm", "lForeArm", "LeftLowerArm", "l_forearm", "lowerarm_l"},
    {"Hand_L", "LeftHand", "CC_Base_L_Hand", "lHand", "l_hand", "hand_l"},
    {"UpperArm_R", "RightArm", "CC_Base_R_Upperarm", "rShldr", "RightUpperArm", "r_upperarm", "upperarm_r"},
    {"LowerArm_R", "RightForeArm", "CC_Base_R_Forearm", "rForeArm", "RightLowerArm", "r_forearm", "lowerarm_r"},
    {"Hand_R", "RightHand", "CC_Base_R_Hand", "rHand", "r_hand", "hand_r"},
    {"UpperLeg_L", "LeftUpLeg", "CC_Base_L_Thigh", "lThigh", "LeftUpperLeg", "thigh_l"},
    {"LowerLeg_L", "LeftLeg", "CC_Base_L_Calf", "lShin", "LeftLowerLeg", "calf_l"},
    {"Foot_L", "LeftFoot", "CC_Base_L_Foot", "lFoot", "foot_l"},
    {"UpperLeg_R", "RightUpLeg", "CC_Base_R_Thigh", "rThigh", "RightUpperLeg", "thigh_r"},
    {"LowerLeg_R", "RightLeg", "CC_Base_R_Calf", "rShin", "RightLowerLeg", "calf_r"},
    {"Foot_R", "RightFoot", "CC_Base_R_Foot", "rFoot", "foot_r"},
}};
constexpr std::array<const char*, kCanonicalJointCount> kCanonicalNames{
    "pelvis", "spine", "chest", "neck", "head", "l_shoulder", "l_elbow", "l_wrist", "r_shoulder",
    "r_elbow", "r_wrist", "l_hip", "l_knee", "l_ankle", "r_hip", "r_knee", "r_ankle"};

// Units by L = |head - pelvis| + thigh + shank in file units (adults: ~1.1-1.7 m).
struct UnitGuess {
  double metres_per_unit, lo, hi;
};
constexpr std::array<UnitGuess, 5> kUnits{{{1.0, 0.6, 2.0},
                                           {0.0254 / 0.45, 11.0, 36.0},  // CMU ASF units
                                           {0.0254, 36.0, 79.0},
                                           {0.01, 79.0, 200.0},
                                           {0.001, 790.0, 2000.0}}};

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// "mixamorig:Hips" and "a|b|Hips" name the joint "hips".
std::string normalised(const std::string& name) {
  std::string_view n = name;
  if (const auto c = n.rfind(':'); c != std::string_view::npos) n.remove_prefix(c + 1);
  if (const auto b = n.rfind('|'); b != std::string_view::npos) n.remove_prefix(b + 1);
  return lower(n);
}

// Python's round() (half to even), which bvh_eval.py uses for its window lengths.
long round_even(double x) { return std::lround(std::nearbyint(x)); }

std::size_t stand_frames(double fps) { return static_cast<std::size_t>(std::max(1L, round_even(0.5 * fps))); }

double angle_deg(const glm::dvec3& a, const glm::dvec3& b) {
  const double c = glm::dot(a, b) / (glm::length(a) * glm::length(b) + 1e-12);
  return std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / kPi;
}

glm::dquat quat_w_positive(const glm::dmat3& m) {
  glm::dquat q = glm::normalize(glm::quat_cast(m));
  if (q.w < 0.0) q = -q;
  return q;
}

}  // namespace

std::optional<CanonicalClip> canonicalize(const BvhClip& clip, BvhPositionMode mode, std::string& error) {
  const std::size_t F = clip.frame_count();
  const std::size_t NJ = clip.joints.size();
  // Map names -> canonical joints.
  std::unordered_map<std::string, std::size_t> lut;
  for (std::size_t i = 0; i < NJ; ++i)
    if (!clip.joints[i].is_end_site) lut.emplace(normalised(clip.joints[i].name), i);
  std::array<std::size_t, kCanonicalJointCount> map{};
  std::string missing;
  for (std::size_t cj = 0; cj < kCanonicalJointCount; ++cj) {
    bool found = false;
    for (const char* cand : kNames[cj]) {
      if (cand == nullptr) break;
      if (const auto it = lut.find(lower(cand)); it != lut.end()) {
        map[cj] = it->second;
        found = true;
        break;
      }
    }
    if (!found) missing += std::string(missing.empty() ? "" : ", ") + kCanonicalNames[cj];
  }
  if (!missing.empty()) {
    error = "BVH skeleton has no joint for: " + missing + " (names not in the Bandai/CMU/Mixamo tables)";
    return std::nullopt;
  }
  auto idx = [&](J j) { return map[static_cast<std::size_t>(j)]; };

  // Forward kinematics of every frame in file units and axes.
  const std::vector<BvhPositionMode> modes = resolve_position_modes(clip, mode);
  std::vector<glm::dvec3> P(F * NJ);
  std::vector<glm::dmat3> R(F * NJ);
  for (std::size_t f = 0; f < F; ++f)
    bvh_forward_kinematics(clip, f, modes, std::span(P).subspan(f * NJ, NJ), std::span(R).subspan(f * NJ, NJ));
  auto p = [&](std::size_t f, std::size_t j) -> glm::dvec3& { return P[f * NJ + j]; };
  auto r = [&](std::size_t f, std::size_t j) -> glm::dmat3& { return R[f * NJ + j]; };

  // Up axis: the dominant component of median(head - mid-ankle).
  std::vector<double> col(F);
  glm::dvec3 v{0.0};
  for (int a = 0; a < 3; ++a) {
    for (std::size_t f = 0; f < F; ++f)
      col[f] = (p(f, idx(J::head)) - 0.5 * (p(f, idx(J::l_ankle)) + p(f, idx(J::r_ankle))))[a];
    v[a] = median(col);
  }
  int ax = 0;
  for (int a = 1; a < 3; ++a)
    if (std::abs(v[a]) > std::abs(v[ax])) ax = a;
  // Rows of bvh_eval.py's M per up axis (+y, +z, -y, +x, -z, -x); glm takes columns, so transpose.
  glm::dmat3 M(1.0);
  const bool pos = v[ax] > 0.0;
  if (ax == 2) M = pos ? glm::transpose(glm::dmat3(1, 0, 0, 0, 0, 1, 0, -1, 0)) : glm::transpose(glm::dmat3(1, 0, 0, 0, 0, -1, 0, 1, 0));
  if (ax == 1 && !pos) M = glm::transpose(glm::dmat3(1, 0, 0, 0, -1, 0, 0, 0, -1));
  if (ax == 0) M = pos ? glm::transpose(glm::dmat3(0, 1, 0, -1, 0, 0, 0, 0, 1)) : glm::transpose(glm::dmat3(0, -1, 0, 1, 0, 0, 0, 0, 1));
  for (std::size_t i = 0; i < P.size(); ++i) {
    P[i] = M * P[i];
    R[i] = M * R[i];
  }

  // Floor: 1st percentile of the lowest foot point (ankles, toes and their end sites).
  std::vector<bool> is_foot(NJ, false);
  for (std::size_t i = 0; i < NJ; ++i) {
    for (int k = static_cast<int>(i); k >= 0; k = clip.joints[static_cast<std::size_t>(k)].parent) {
      const auto ku = static_cast<std::size_t>(k);
      if (ku == idx(J::l_ankle) || ku == idx(J::r_ankle)) {
        is_foot[i] = true;
        break;
      }
    }
  }
  for (std::size_t f = 0; f < F; ++f) {
    double lowest = 1e300;
    for (std::size_t i = 0; i < NJ; ++i)
      if (is_foot[i]) lowest = std::min(lowest, p(f, i).y);
    col[f] = lowest;
  }
  const double floor_raw = percentile(col, 1.0);

  auto seg = [&](J a, J b) {
    for (std::size_t f = 0; f < F; ++f) col[f] = glm::length(p(f, idx(a)) - p(f, idx(b)));
    return median(col);
  };
  const double L_raw = seg(J::head, J::pelvis) + 0.5 * (seg(J::l_hip, J::l_knee) + seg(J::l_knee, J::l_ankle) +
                                                          seg(J::r_hip, J::r_knee) + seg(J::r_knee, J::r_ankle));
  double s = 0.0;
  for (const UnitGuess& u : kUnits)
    if (L_raw >= u.lo && L_raw < u.hi) {
      s = u.metres_per_unit;
      break;
    }
  if (s == 0.0) {
    error = "cannot guess the BVH units: head-pelvis + leg = " + std::to_string(L_raw) + " file units";
    return std::nullopt;
  }
  for (glm::dvec3& q : P) {
    q *= s;
    q.y -= floor_raw * s;
  }

  // Heading: the body faces -Z at frame 0.
  glm::dvec3 lv = (p(0, idx(J::l_hip)) - p(0, idx(J::r_hip))) + (p(0, idx(J::l_shoulder)) - p(0, idx(J::r_shoulder)));
  lv.y = 0.0;
  lv /= glm::length(lv) + 1e-12;
  const glm::dvec3 fwd = glm::cross(lv, glm::dvec3{0.0, 1.0, 0.0});
  const double yaw = kPi - std::atan2(fwd.x, fwd.z);
  const double c = std::cos(yaw);
  const double sn = std::sin(yaw);
  const glm::dmat3 Ry(c, 0.0, -sn, 0.0, 1.0, 0.0, sn, 0.0, c);  // columns of [[c,0,s],[0,1,0],[-s,0,c]]
  for (std::size_t i = 0; i < P.size(); ++i) {
    P[i] = Ry * P[i];
    R[i] = Ry * R[i];
  }
  glm::dvec3 origin = p(0, idx(J::pelvis));
  origin.y = 0.0;
  for (glm::dvec3& q : P) q -= origin;

  CanonicalClip out;
  out.frame_time_s = clip.frame_time_s;
  out.joints.resize(F * kCanonicalJointCount);
  for (std::size_t f = 0; f < F; ++f)
    for (std::size_t cj = 0; cj < kCanonicalJointCount; ++cj) out.joints[f * kCanonicalJointCount + cj] = p(f, map[cj]);
  auto device = [&](J j, std::vector<glm::dquat>& q) {
    const glm::dmat3 ref_t = glm::transpose(r(0, idx(j)));
    q.resize(F);
    for (std::size_t f = 0; f < F; ++f) q[f] = quat_w_positive(r(f, idx(j)) * ref_t);
  };
  device(J::head, out.head_q);
  device(J::l_wrist, out.left_q);
  device(J::r_wrist, out.right_q);

  // Calibration as bvh_eval.py computes it.
  const double fps = clip.fps();
  const std::size_t nst = std::min(stand_frames(fps), F);
  auto jnt = [&](std::size_t f, J j) { return out.joints[f * kCanonicalJointCount + static_cast<std::size_t>(j)]; };
  auto dist = [&](J a, J b) {
    for (std::size_t f = 0; f < F; ++f) col[f] = glm::length(jnt(f, a) - jnt(f, b));
    return median(col);
  };
  auto first_median = [&](auto value) {
    std::vector<double> w(nst);
    for (std::size_t f = 0; f < nst; ++f) w[f] = value(f);
    return median(w);
  };
  const double upper = 0.5 * (dist(J::l_shoulder, J::l_elbow) + dist(J::r_shoulder, J::r_elbow));
  const double fore = 0.5 * (dist(J::l_elbow, J::l_wrist) + dist(J::r_elbow, J::r_wrist));
  out.calib.head_height_m = first_median([&](std::size_t f) { return jnt(f, J::head).y; });
  out.calib.pelvis_height_m = first_median([&](std::size_t f) { return jnt(f, J::pelvis).y; });
  out.calib.shoulder_height_m =
      first_median([&](std::size_t f) { return 0.5 * (jnt(f, J::l_shoulder).y + jnt(f, J::r_shoulder).y); });
  out.calib.arm_span_m = dist(J::l_shoulder, J::r_shoulder) + 2.0 * (upper + fore);
  out.calib.metres_per_unit = s;
  out.labels = posture_labels(out.joints, fps);
  return out;
}

std::vector<Posture> posture_labels(const std::vector<glm::dvec3>& joints, double fps) {
  const std::size_t F = joints.size() / kCanonicalJointCount;
  auto jnt = [&](std::size_t f, J j) { return joints[f * kCanonicalJointCount + static_cast<std::size_t>(j)]; };
  auto flat = [](glm::dvec3 q) { return glm::dvec3{q.x, 0.0, q.z}; };
  const std::size_t nst = std::min(stand_frames(fps), F);
  std::vector<double> w(nst);
  for (std::size_t f = 0; f < nst; ++f) w[f] = jnt(f, J::pelvis).y;
  const double stand_pelvis = std::max(median(w), 1e-6);

  // |x(t+h) - x(t-h)| / (2h) with clamped edges, h = round(win * fps / 2) frames.
  auto centred_speed = [&](J j, double win_s, std::size_t f) {
    const auto h = static_cast<std::size_t>(std::max(1L, round_even(win_s * fps / 2.0)));
    const std::size_t a = f >= h ? f - h : 0;
    const std::size_t b = std::min(f + h, F - 1);
    const double dt = static_cast<double>(std::max<std::size_t>(b - a, 1)) / fps;
    return glm::length(flat(jnt(b, j)) - flat(jnt(a, j))) / dt;
  };
  std::vector<double> ankle(F);
  for (std::size_t f = 0; f < F; ++f)
    ankle[f] = std::max(centred_speed(J::l_ankle, 0.1, f), centred_speed(J::r_ankle, 0.1, f));
  const auto hold = static_cast<std::size_t>(std::max(1L, round_even(0.25 * fps)));

  std::vector<Posture> labels(F, Posture::stand);
  for (std::size_t f = 0; f < F; ++f) {
    double ankle_speed = 0.0;
    for (std::size_t k = f >= hold ? f - hold : 0; k <= std::min(f + hold, F - 1); ++k) ankle_speed = std::max(ankle_speed, ankle[k]);
    const double ratio = jnt(f, J::pelvis).y / stand_pelvis;
    const double knee = 0.5 * (angle_deg(jnt(f, J::l_knee) - jnt(f, J::l_hip), jnt(f, J::l_ankle) - jnt(f, J::l_knee)) +
                               angle_deg(jnt(f, J::r_knee) - jnt(f, J::r_hip), jnt(f, J::r_ankle) - jnt(f, J::r_knee)));
    const double trunk = angle_deg(jnt(f, J::neck) - jnt(f, J::pelvis), glm::dvec3{0.0, 1.0, 0.0});
    const bool step = centred_speed(J::pelvis, 1.0, f) > 0.45 || (ankle_speed > 0.50 && ratio >= 0.75);
    if (step) labels[f] = Posture::step;
    else if (knee > 45.0 && ratio < 0.90) labels[f] = Posture::crouch;
    else if (trunk > 25.0) labels[f] = Posture::lean;
  }
  return labels;
}

}  // namespace proprio::drivers::fake::detail
