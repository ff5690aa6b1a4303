// Pelvis placement: an upright body keeps its pelvis under the neck at standing height; a
// bow pushes the hips back behind the feet (balance) while the trunk keeps its length.
#include <cmath>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "proprio/ik/pelvis_placement.hpp"

namespace proprio::ik {
namespace {

PelvisInput Body(const glm::vec3& neck) {
  PelvisInput in;
  in.neck_m = neck;
  in.support_centre_m = {0.0f, 0.0f, 0.0f};
  in.heading_rad = 0.0f;  // facing -Z
  in.standing_pelvis_height_m = 1.0f;
  in.trunk_length_m = 0.5f;
  return in;
}

TEST(Pelvis, UprightStandsUnderTheNeck) {
  const PelvisOutput o = PlacePelvis(PelvisParams{}, Body({0.0f, 1.5f, 0.0f}));
  EXPECT_NEAR(o.pelvis_m.x, 0.0f, 1e-4f);
  EXPECT_NEAR(o.pelvis_m.z, 0.0f, 1e-4f);
  EXPECT_NEAR(o.pelvis_m.y, 1.0f, 1e-4f);
}

TEST(Pelvis, BowPushesTheHipsBackAndKeepsTheTrunk) {
  // Neck 0.35 m in front of the feet and 0.3 m lower: a bow with bent knees (with straight
  // legs the trunk length alone fixes the pelvis).
  const PelvisInput in = Body({0.0f, 1.2f, -0.35f});
  const PelvisOutput o = PlacePelvis(PelvisParams{}, in);
  EXPECT_GT(o.pelvis_m.z, 0.03f) << "hips behind the feet (+z is back)";
  EXPECT_LT(o.pelvis_m.z, 0.3f);
  EXPECT_NEAR(glm::length(in.neck_m - o.pelvis_m), in.trunk_length_m, 2e-3f) << "trunk keeps its length";
  EXPECT_LE(o.pelvis_m.y, 1.0f + 1e-4f) << "legs never get longer";
  PelvisParams no_shift;
  no_shift.lean_back_shift = 0.0f;
  const PelvisOutput plain = PlacePelvis(no_shift, in);
  EXPECT_GT(o.pelvis_m.z, plain.pelvis_m.z + 0.02f) << "the balance shift is what moves the hips back";
  EXPECT_NEAR(glm::length(in.neck_m - plain.pelvis_m), in.trunk_length_m, 2e-3f);
}

// The solver slides the support point from the feet to under the neck as the trunk rights
// itself. With the bend direction taken from that point it swung round to the heading as the
// point reached the neck (here: a crouched neck 6 cm to the side of the feet; the hips
// jumped by the back shift, 4 cm, between blends of 0.999 and 1). From the feet it is
// continuous.
TEST(Pelvis, BendDirectionFromTheFeetIsContinuousAsTheSupportReachesTheNeck) {
  const glm::vec3 neck{0.06f, 1.25f, 0.0f};
  const auto at = [&](float blend, bool from_feet) {
    PelvisInput in = Body(neck);
    in.support_centre_m = glm::vec3(neck.x, 0.0f, neck.z) * blend;
    if (from_feet) in.feet_centre_m = glm::vec3(0.0f);
    return PlacePelvis(PelvisParams{}, in).pelvis_m;
  };
  EXPECT_LT(glm::length(at(0.999f, true) - at(1.0f, true)), 1e-3f);
  EXPECT_GT(glm::length(at(0.999f, false) - at(1.0f, false)), 0.01f) << "the old reading jumps (what this guards)";
  // Both readings agree when the support is the feet (up to the 5 mm of heading that keeps
  // the direction defined with the neck over the feet: 5 deg here).
  EXPECT_LT(glm::length(at(0.0f, true) - at(0.0f, false)), 0.01f);
}

}  // namespace
}  // namespace proprio::ik
