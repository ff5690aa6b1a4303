// Region geometry of both readings of the paper's crouch / lean / step classifier.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>

#include "proprio/ik/posture/regions.hpp"
#include "proprio/ik/posture/regions_svg.hpp"

using proprio::ik::Posture;
namespace pp = proprio::ik::posture;

namespace {
constexpr float kH = 1.6f;  // standing head height used by most cases
}

TEST(PaperExact, FormulasAsPrinted) {
  // z = -x^2 + x + h: through the standing head, vertex at x = 0.5 m, back to h at x = 1 m.
  EXPECT_FLOAT_EQ(pp::ExactParabolaZ_m(0.0f, kH), kH);
  EXPECT_FLOAT_EQ(pp::ExactParabolaZ_m(0.5f, kH), kH + 0.25f);
  EXPECT_FLOAT_EQ(pp::ExactParabolaZ_m(1.0f, kH), kH);
  EXPECT_FLOAT_EQ(pp::ExactParabolaZ_m(-1.0f, kH), kH - 2.0f);
  // x^2 + (z - h)^2 = (h/2)^2: centred on the standing head.
  EXPECT_NEAR(pp::ExactCircleValue_m2(0.8f, kH, kH), 0.0f, 1e-6f);
  EXPECT_NEAR(pp::ExactCircleValue_m2(0.0f, 0.5f * kH, kH), 0.0f, 1e-6f);
  EXPECT_LT(pp::ExactCircleValue_m2(0.0f, kH, kH), 0.0f);
}

TEST(PaperExact, PointsInsideAndOutsideEachRegion) {
  EXPECT_EQ(pp::ClassifyPaperExact(0.0f, kH, kH).state, Posture::stand);
  // Straight down 0.3 m: inside the circle, under the parabola.
  EXPECT_EQ(pp::ClassifyPaperExact(0.0f, kH - 0.3f, kH).state, Posture::crouch);
  // Behind the body the parabola falls fast, so a point above it inside the circle is lean.
  EXPECT_EQ(pp::ClassifyPaperExact(-0.3f, kH - 0.1f, kH).state, Posture::lean);
  // Just inside / just outside the circle of radius h/2 = 0.8 m along +x.
  EXPECT_NE(pp::ClassifyPaperExact(0.79f, kH, kH).state, Posture::step);
  EXPECT_EQ(pp::ClassifyPaperExact(0.81f, kH, kH).state, Posture::step);
  EXPECT_EQ(pp::ClassifyPaperExact(0.0f, 0.45f * kH, kH).state, Posture::step);
  // As printed, a forward bow of 40 deg about a pelvis at h/2 lands in the crouch area:
  // the reason a second reading is needed.
  const float a = 40.0f * 3.14159265f / 180.0f;
  const float r = 0.5f * kH;
  EXPECT_EQ(pp::ClassifyPaperExact(r * std::sin(a), 0.5f * kH + r * std::cos(a), kH).state,
            Posture::crouch);
}

TEST(PaperExact, NotScaleInvariantBecauseItMixesUnits) {
  // The same posture (head 0.2 h forward, 0.14 h above standing) for a 1.2 m and a 1.8 m
  // head height: in units of h the printed parabola is v = 1 + u - h u^2, so it moves with h.
  const float u = 0.2f, v = 1.14f;
  EXPECT_EQ(pp::ClassifyPaperExact(u * 1.2f, v * 1.2f, 1.2f).state, Posture::crouch);
  EXPECT_EQ(pp::ClassifyPaperExact(u * 1.8f, v * 1.8f, 1.8f).state, Posture::lean);
}

TEST(PaperSensible, CircleAboutThePelvisAndScaledParabola) {
  // Circle: centre (0, h/2), radius h/2 -> gap 0 through the standing head and (h/2, h/2).
  EXPECT_NEAR(pp::SensibleCircleGap_m(0.0f, kH, kH), 0.0f, 1e-6f);
  EXPECT_NEAR(pp::SensibleCircleGap_m(0.5f * kH, 0.5f * kH, kH), 0.0f, 1e-6f);
  EXPECT_NEAR(pp::SensibleCircleGap_m(0.0f, 0.5f * kH, kH), -0.5f * kH, 1e-6f);
  // Parabola z/h = 1 - u - u^2, symmetric in the horizontal distance.
  EXPECT_FLOAT_EQ(pp::SensibleParabolaZ_m(0.0f, kH), kH);
  EXPECT_NEAR(pp::SensibleParabolaZ_m(0.5f * kH, kH), 0.25f * kH, 1e-6f);
  EXPECT_FLOAT_EQ(pp::SensibleParabolaZ_m(-0.3f, kH), pp::SensibleParabolaZ_m(0.3f, kH));
}

TEST(PaperSensible, PointsInsideAndOutsideEachRegion) {
  const float r = 0.5f * kH;
  EXPECT_EQ(pp::ClassifyPaperSensible(0.0f, kH, kH).state, Posture::stand);
  // A bow: the head on the trunk circle (slightly inside), 30..80 deg, is a lean.
  for (float deg = 30.0f; deg <= 80.0f; deg += 10.0f) {
    const float a = deg * 3.14159265f / 180.0f;
    const float rr = 0.97f * r;
    EXPECT_EQ(pp::ClassifyPaperSensible(rr * std::sin(a), 0.5f * kH + rr * std::cos(a), kH).state,
              Posture::lean)
        << deg << " deg";
  }
  // A squat: the head goes down (and a little forward), under the parabola.
  EXPECT_EQ(pp::ClassifyPaperSensible(0.05f * kH, 0.7f * kH, kH).state, Posture::crouch);
  EXPECT_EQ(pp::ClassifyPaperSensible(0.15f * kH, 0.5f * kH, kH).state, Posture::crouch);
  // Further from the pelvis than the trunk reaches: a step, forward or sideways.
  EXPECT_EQ(pp::ClassifyPaperSensible(0.6f * kH, 0.8f * kH, kH).state, Posture::step);
  EXPECT_EQ(pp::ClassifyPaperSensible(-0.6f * kH, 0.8f * kH, kH).state, Posture::step);
  // Just inside / outside the circle at 45 deg.
  const float c = std::sqrt(0.5f);
  EXPECT_EQ(pp::ClassifyPaperSensible(0.99f * r * c, 0.5f * kH + 0.99f * r * c, kH).state,
            Posture::lean);
  EXPECT_EQ(pp::ClassifyPaperSensible(1.01f * r * c, 0.5f * kH + 1.01f * r * c, kH).state,
            Posture::step);
}

TEST(PaperSensible, ScaleInvariant) {
  // Grid offset from round numbers so that no point sits exactly on a boundary.
  std::array<int, 4> seen{};  // per state: the grid must cross every region, or a classifier
                              // that always answered the same would pass
  for (float u = 0.013f; u <= 0.8f; u += 0.05f) {
    for (float v = 0.037f; v <= 1.3f; v += 0.05f) {
      const Posture small = pp::ClassifyPaperSensible(u * 1.2f, v * 1.2f, 1.2f).state;
      EXPECT_EQ(small, pp::ClassifyPaperSensible(u * 1.9f, v * 1.9f, 1.9f).state) << "u=" << u << " v=" << v;
      ++seen[static_cast<std::size_t>(small)];
    }
  }
  for (std::size_t s = 0; s < seen.size(); ++s) EXPECT_GT(seen[s], 0) << "state " << s << " never on the grid";
}

TEST(Regions, DegenerateInputsAreStandWithNoMargin) {
  for (const auto& r : {pp::ClassifyPaperExact(NAN, 1.0f, kH), pp::ClassifyPaperExact(0, 1, 0),
                        pp::ClassifyPaperSensible(0.1f, INFINITY, kH),
                        pp::ClassifyPaperSensible(0.1f, 1.0f, -1.0f)}) {
    EXPECT_EQ(r.state, Posture::stand);
    EXPECT_EQ(r.margin_m, 0.0f);
  }
}

TEST(Regions, MarginShrinksTowardsABoundary) {
  const float far = pp::ClassifyPaperSensible(0.05f * kH, 0.6f * kH, kH).margin_m;
  const float near = pp::ClassifyPaperSensible(0.0f, 0.935f * kH, kH).margin_m;  // near stand
  EXPECT_GT(far, near);
  EXPECT_GE(near, 0.0f);
}

TEST(RegionsSvg, DrawsBothPanelsWithAllRegionColours) {
  const std::string svg = pp::RegionsSvg(1.6f);
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  for (const char* colour : {"#d9d9d9", "#7fb8e6", "#f2a0a0", "#ffffff"}) {
    EXPECT_NE(svg.find(colour), std::string::npos) << colour;
  }
  EXPECT_NE(svg.find("as printed"), std::string::npos);
  EXPECT_NE(svg.find("sensible"), std::string::npos);
}
