// The body solver's spine: FABRIK from its rest shape each frame, so a walker's spine is not
// left bowed against the travel by last frame's shape; the bend limit holds between the spine
// bones however far the head goes, the head joint is exactly where the headset (and its
// offset) puts it, and the hands turn the chest by the configured share of their yaw.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "proprio/ik/body_solver.hpp"
#include "proprio/ik/bone_frames.hpp"
#include "marker_config.hpp"
#include "proprio_test/worst.hpp"

namespace proprio::ik {
namespace {

// The solver: a walker at 1.4 m/s keeps the spine and chest joints on the pelvis -> neck
// line. Warm-started from the last frame, they trailed it by 2.5-3.5 cm (mocap walkers: 0-1.3).
TEST(Spine, WalkerSpineStaysOnThePelvisNeckLine) {
  BodySolver solver(MarkerConfig());
  const BodyDimensions& b = solver.dimensions();
  BodyOutput out;
  glm::vec3 head{0.0f, b.head_joint_height_m, 0.0f};
  float worst_m = 0.0f;
  for (int f = 0; f < 360; ++f) {  // 1 s still, then 3 s forward (-z) at 1.4 m/s, 90 Hz
    const float t = static_cast<float>(f) / 90.0f;
    if (t > 1.0f) head.z -= 1.4f / 90.0f;
    BodyInput in;
    in.t_ns = 1'000'000'000 + static_cast<std::int64_t>(f) * 11'111'111;
    in.head = {{head, glm::quat(1, 0, 0, 0)}, true, false};
    const glm::vec3 hand{0.0f, 0.48f * b.height_m - b.head_joint_height_m, 0.0f};
    in.left_hand = {{head + hand + glm::vec3(-0.2f, 0.0f, 0.0f), glm::quat(1, 0, 0, 0)}, true, false};
    in.right_hand = {{head + hand + glm::vec3(0.2f, 0.0f, 0.0f), glm::quat(1, 0, 0, 0)}, true, false};
    ASSERT_TRUE(solver.Run(in, out));
    if (t < 2.0f) continue;  // at speed
    const glm::vec3 pelvis = out.joints_world[index(Bone::hips)].position_m;
    const glm::vec3 neck = out.joints_world[index(Bone::neck)].position_m;
    const glm::vec3 u = glm::normalize(neck - pelvis);
    for (Bone j : {Bone::spine, Bone::chest, Bone::upperChest}) {
      const glm::vec3 d = out.joints_world[index(j)].position_m - pelvis;
      worst_m = proprio::test::WorseOf(worst_m, glm::length(d - u * glm::dot(d, u)));
    }
  }
  EXPECT_LT(worst_m, 0.005f);
}

constexpr float kDeg = 3.14159265f / 180.0f;

BodyInput StillFrame(int f, const glm::vec3& headset_m, const glm::quat& headset_q, const glm::vec3& left_m,
                     const glm::vec3& right_m) {
  BodyInput in;
  in.t_ns = 1'000'000'000 + static_cast<std::int64_t>(f) * 11'111'111;
  in.head = {{headset_m, headset_q}, true, false};
  in.left_hand = {{left_m, glm::quat(1, 0, 0, 0)}, true, false};
  in.right_hand = {{right_m, glm::quat(1, 0, 0, 0)}, true, false};
  return in;
}

// Angles between consecutive spine bones (hips->spine, spine->chest, chest->upperChest,
// upperChest->neck): the largest of the three.
float MaxSpineBend(const BodyOutput& out) {
  const std::array<Bone, 5> chain{Bone::hips, Bone::spine, Bone::chest, Bone::upperChest, Bone::neck};
  float worst = 0.0f;
  for (std::size_t i = 1; i + 1 < chain.size(); ++i) {
    const glm::vec3 a = glm::normalize(out.joints_world[index(chain[i])].position_m - out.joints_world[index(chain[i - 1])].position_m);
    const glm::vec3 c = glm::normalize(out.joints_world[index(chain[i + 1])].position_m - out.joints_world[index(chain[i])].position_m);
    worst = proprio::test::WorseOf(worst, std::acos(std::clamp(glm::dot(a, c), -1.0f, 1.0f)));
  }
  return worst;
}

// Extreme head poses (a deep bow, a bow with the head turned and rolled, a side lean, an arch
// back, a head pulled far down): after 1 s held each, no joint between the spine bones bends
// past the limit, the spine bones keep their lengths, and the head joint is exactly where the
// headset and its offset put it (the default, non-zero offset). At the default 0.45 rad the
// pelvis placement lets the spine follow them within the limit (largest bend ~0.43 rad); with
// `at_limit` set, every pose must drive the chain onto the limit, so the limit, not the poses'
// mildness, is what the first check holds.
void CheckBendLimitAndExactHead(float limit_rad, bool at_limit) {
  BodySolverConfig cfg;
  cfg.auto_tpose = false;
  cfg.spine_bend_limit_rad = limit_rad;
  const BodyDimensions dims = BodySolver(cfg).dimensions();
  const glm::vec3 head_in_headset_m = HeadJointInDevice(cfg.head, dims);
  ASSERT_GT(glm::length(head_in_headset_m), 0.05f) << "the default headset offset is not zero";
  const float h = dims.head_joint_height_m;
  struct Case {
    const char* name;
    glm::vec3 head_m;
    glm::quat q;
  };
  const std::array<Case, 5> cases{{
      {"deep bow", {0.0f, 0.55f * h, -0.55f}, glm::angleAxis(-70.0f * kDeg, glm::vec3(1, 0, 0))},
      {"bow, turned and rolled", {0.15f, 0.65f * h, -0.45f},
       glm::angleAxis(35.0f * kDeg, glm::vec3(0, 1, 0)) * glm::angleAxis(-50.0f * kDeg, glm::vec3(1, 0, 0)) *
           glm::angleAxis(25.0f * kDeg, glm::vec3(0, 0, -1))},
      {"side lean", {0.45f, 0.80f * h, 0.0f}, glm::angleAxis(-40.0f * kDeg, glm::vec3(0, 0, 1))},
      {"arch back", {0.0f, 0.93f * h, 0.30f}, glm::angleAxis(35.0f * kDeg, glm::vec3(1, 0, 0))},
      {"head far down", {0.0f, 0.35f * h, -0.20f}, glm::angleAxis(-80.0f * kDeg, glm::vec3(1, 0, 0))},
  }};
  const std::array<float, 4> spine_len{dims.spine_height_m - dims.pelvis_height_m, dims.chest_height_m - dims.spine_height_m,
                                       dims.upper_chest_height_m - dims.chest_height_m,
                                       dims.neck_height_m - dims.upper_chest_height_m};
  for (const Case& c : cases) {
    BodySolver solver(cfg);
    BodyOutput out;
    // The headset where the head joint (offset in the headset's frame) lands on c.head_m.
    const glm::vec3 headset = c.head_m - c.q * head_in_headset_m;
    float worst_bend = 0.0f, worst_head_m = 0.0f, worst_neck_m = 0.0f, worst_len_m = 0.0f;
    const std::array<Bone, 5> chain{Bone::hips, Bone::spine, Bone::chest, Bone::upperChest, Bone::neck};
    for (int f = 0; f < 180; ++f) {
      // 1 s standing, then 1 s in the pose (hands hanging by the head).
      const bool posed = f >= 90;
      const glm::vec3 hs = posed ? headset : glm::vec3(0.0f, h, 0.0f) - head_in_headset_m;
      const glm::quat q = posed ? c.q : glm::quat(1, 0, 0, 0);
      const glm::vec3 mid{hs.x, 0.5f * dims.height_m, hs.z};
      ASSERT_TRUE(solver.Run(StillFrame(f, hs, q, mid + glm::vec3(-0.2f, 0, 0), mid + glm::vec3(0.2f, 0, 0)), out));
      if (!posed) continue;
      worst_bend = proprio::test::WorseOf(worst_bend, MaxSpineBend(out));
      const glm::vec3 head = out.joints_world[index(Bone::head)].position_m;
      const glm::vec3 want = Pose{hs, glm::normalize(q)}.transform_point(head_in_headset_m);
      worst_head_m = proprio::test::WorseOf(worst_head_m, glm::length(head - want));
      // The neck hangs exactly below the head along the head's up axis: the chain's end is exact.
      const glm::vec3 neck_want = head - q * glm::vec3(0.0f, dims.head_joint_height_m - dims.neck_height_m, 0.0f);
      worst_neck_m = proprio::test::WorseOf(worst_neck_m, glm::length(out.joints_world[index(Bone::neck)].position_m - neck_want));
      for (std::size_t i = 0; i < 4; ++i) {
        const float len = glm::length(out.joints_world[index(chain[i + 1])].position_m - out.joints_world[index(chain[i])].position_m);
        worst_len_m = proprio::test::WorseOf(worst_len_m, std::fabs(len - spine_len[i]));
      }
    }
    std::printf("limit %.2f, %-24s max bend %.3f rad\n", static_cast<double>(limit_rad), c.name,
                static_cast<double>(worst_bend));
    EXPECT_LE(worst_bend, limit_rad + 1e-3f) << c.name << ", limit " << limit_rad;
    if (at_limit) {
      EXPECT_GT(worst_bend, limit_rad - 1e-2f) << c.name << " never needed the limit " << limit_rad;
    }
    EXPECT_LT(worst_head_m, 1e-5f) << c.name << ": the head joint is the headset's";
    EXPECT_LT(worst_neck_m, 1e-4f) << c.name << ": the spine ends exactly at the neck";
    EXPECT_LT(worst_len_m, 1e-3f) << c.name << ": the spine bones keep their lengths";
  }
}

TEST(Spine, BendLimitHoldsAndTheHeadIsExactForPosesBeyondIt) {
  CheckBendLimitAndExactHead(0.45f, false);  // the default
  CheckBendLimitAndExactHead(0.15f, true);   // a stiff spine: every pose here needs more than that
}

// The chest (the clavicle line, which follows the chest frame) turns towards hands held out to
// one side by chest_twist_share (0.3) of their yaw off the heading, not by all of it; the head
// looks ahead and the heading stays (the hands do not turn the hips by default).
float ChestYaw(const BodySolverConfig& cfg, float hands_yaw_rad, float* heading_rad, float* hands_off_rad) {
  BodySolver solver(cfg);
  const BodyDimensions& b = solver.dimensions();
  BodyOutput out;
  const glm::vec3 headset = glm::vec3(0.0f, b.head_joint_height_m, 0.0f) - HeadJointInDevice(cfg.head, b);
  // Controllers 55 cm out from the chest, 15 cm apart, at chest height, in the direction
  // hands_yaw (the wrists 12 cm behind them: far enough in front for the hands' full weight).
  const glm::vec3 dir{-std::sin(hands_yaw_rad), 0.0f, -std::cos(hands_yaw_rad)};
  const glm::vec3 across{std::cos(hands_yaw_rad), 0.0f, -std::sin(hands_yaw_rad)};
  const glm::vec3 mid = glm::vec3(0.0f, b.chest_height_m, 0.0f) + 0.55f * dir;
  for (int f = 0; f < 180; ++f) {
    EXPECT_TRUE(solver.Run(StillFrame(f, headset, glm::quat(1, 0, 0, 0), mid - 0.075f * across, mid + 0.075f * across), out));
  }
  *heading_rad = solver.diagnostics().heading_rad;
  const glm::vec3 pelvis = out.joints_world[index(Bone::hips)].position_m;
  const glm::vec3 wl = out.joints_world[index(Bone::leftHand)].position_m;
  const glm::vec3 wr = out.joints_world[index(Bone::rightHand)].position_m;
  const glm::vec3 m = 0.5f * (wl + wr) - pelvis;
  *hands_off_rad = WrapPi(std::atan2(-m.x, -m.z) - *heading_rad);
  // The hands' part fades in as their midpoint comes 5 -> 20 cm in front of the pelvis.
  const glm::vec3 fwd{-std::sin(*heading_rad), 0.0f, -std::cos(*heading_rad)};
  EXPECT_GT(m.x * fwd.x + m.z * fwd.z, 0.20f) << "the hands count fully";
  const glm::vec3 d = out.joints_world[index(Bone::rightShoulder)].position_m -
                      out.joints_world[index(Bone::leftShoulder)].position_m;
  return std::atan2(-d.z, d.x);  // yaw of the left -> right clavicle line
}

TEST(Spine, HandsToOneSideTurnTheChestByItsShare) {
  BodySolverConfig cfg;
  cfg.auto_tpose = false;
  for (float side : {1.0f, -1.0f}) {
    float heading = 0.0f, off = 0.0f;
    const float yaw = ChestYaw(cfg, side * 45.0f * kDeg, &heading, &off);
    EXPECT_NEAR(heading, 0.0f, 2.0f * kDeg) << "the hands do not turn the hips";
    EXPECT_GT(side * off, 30.0f * kDeg) << "the hands are well to one side";
    EXPECT_NEAR(yaw - heading, cfg.chest_twist_share * off, 1.0f * kDeg)
        << "side " << side << ": the chest turns by the share, towards the hands";
    EXPECT_LT(std::fabs(yaw - heading), 0.5f * std::fabs(off)) << "not by the full amount";
  }
  BodySolverConfig none = cfg;
  none.chest_twist_share = 0.0f;
  float heading = 0.0f, off = 0.0f;
  EXPECT_NEAR(ChestYaw(none, 45.0f * kDeg, &heading, &off) - heading, 0.0f, 0.2f * kDeg)
      << "without the share the chest stays with the hips (the contrast)";
}

}  // namespace
}  // namespace proprio::ik
