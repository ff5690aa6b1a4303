// Renders the region maps of regions.hpp as SVG: coloured grid cells plus boundary curves.
#include "proprio/ik/posture/regions_svg.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "proprio/ik/posture/regions.hpp"

namespace proprio::ik::posture {
namespace {

constexpr int kPanelPx = 360;       // each panel is square
constexpr int kMarginPx = 40;
constexpr int kCells = 180;         // grid resolution per axis
constexpr float kExtentFrac = 1.6f; // x in [-0.8h, 0.8h], z in [0, 1.6h]

const char* Colour(Posture s) {
  switch (s) {
    case Posture::stand: return "#d9d9d9";
    case Posture::crouch: return "#7fb8e6";  // the paper's blue crouch area
    case Posture::lean: return "#f2a0a0";    // the paper's red circle
    case Posture::step: return "#ffffff";
  }
  return "#000000";
}

void Append(std::string& s, const char* fmt, double a = 0, double b = 0, double c = 0,
            double d = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, a, b, c, d);
  s += buf;
}

struct Panel {
  double left_px;
  float h_m;
  [[nodiscard]] double Px(double x_m) const {
    return left_px + (x_m / (kExtentFrac * h_m) + 0.5) * kPanelPx;
  }
  [[nodiscard]] double Py(double z_m) const {
    return kMarginPx + (1.0 - z_m / (kExtentFrac * h_m)) * kPanelPx;
  }
};

template <typename Classify, typename Parabola, typename Circle>
void DrawPanel(std::string& s, const Panel& p, const char* title, Classify classify,
               Parabola parabola_z, Circle circle_point) {
  const float h = p.h_m;
  const double cell_m = kExtentFrac * h / kCells;
  // One rect per run of equal cells along a row keeps the file small.
  const double cell_px = cell_m / (kExtentFrac * h) * kPanelPx;
  for (int j = 0; j < kCells; ++j) {
    const double z = (j + 0.5) * cell_m;
    int run_start = 0;
    Posture run_state = Posture::stand;
    for (int i = 0; i <= kCells; ++i) {
      const double x = -0.5 * kExtentFrac * h + (i + 0.5) * cell_m;
      const Posture st = i < kCells ? classify(static_cast<float>(x), static_cast<float>(z), h)
                                    : run_state;
      if (i == 0) run_state = st;
      if (i < kCells && st == run_state) continue;
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"%s\"/>\n",
                    p.Px(-0.5 * kExtentFrac * h + run_start * cell_m), p.Py(z + 0.5 * cell_m),
                    (i - run_start) * cell_px + 0.3, cell_px + 0.3, Colour(run_state));
      s += buf;
      run_start = i;
      run_state = st;
    }
  }
  // Boundary curves, clipped to the panel.
  s += "<polyline fill=\"none\" stroke=\"#1f5f99\" stroke-width=\"1.5\" points=\"";
  for (int k = 0; k <= 200; ++k) {
    const double x = (-0.5 + k / 200.0) * kExtentFrac * h;
    const double z = parabola_z(static_cast<float>(x), h);
    if (z < 0.0 || z > kExtentFrac * h) continue;
    Append(s, "%.1f,%.1f ", p.Px(x), p.Py(z));
  }
  s += "\"/>\n<polyline fill=\"none\" stroke=\"#a11\" stroke-width=\"1.5\" points=\"";
  for (int k = 0; k <= 200; ++k) {
    double x = 0.0;
    double z = 0.0;
    circle_point(2.0 * std::numbers::pi * k / 200.0, h, x, z);
    Append(s, "%.1f,%.1f ", p.Px(x), p.Py(z));
  }
  s += "\"/>\n";
  // The paper's dots: red = calibrated (standing head) height, green = pelvis at h/2.
  Append(s, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"4\" fill=\"#d00\"/>\n", p.Px(0), p.Py(h));
  Append(s, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"4\" fill=\"#0a0\"/>\n", p.Px(0), p.Py(0.5 * h));
  Append(s, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.0f\" height=\"%.0f\" fill=\"none\" stroke=\"#333\"/>\n",
         p.left_px, kMarginPx, kPanelPx, kPanelPx);
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "<text x=\"%.1f\" y=\"%d\" font-size=\"13\" font-family=\"sans-serif\">%s</text>\n",
                p.left_px, kMarginPx - 12, title);
  s += buf;
  Append(s, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"11\" font-family=\"sans-serif\">"
            "x forward &#8594;</text>\n", p.left_px + kPanelPx - 80, kMarginPx + kPanelPx + 14);
}

}  // namespace

std::string RegionsSvg(float h_m) {
  if (!(h_m > 0.0f) || !std::isfinite(h_m)) h_m = 1.6f;
  std::string s;
  const int width = 3 * kMarginPx + 2 * kPanelPx;
  const int height = 2 * kMarginPx + kPanelPx + 40;
  char head[256];
  std::snprintf(head, sizeof head,
                "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" height=\"%d\">\n"
                "<rect width=\"100%%\" height=\"100%%\" fill=\"#fff\"/>\n", width, height);
  s += head;
  const Panel exact{kMarginPx, h_m};
  DrawPanel(
      s, exact, "as printed: z = -x\u00b2 + x + h ; x\u00b2 + (z - h)\u00b2 = (h/2)\u00b2",
      [](float x, float z, float h) { return ClassifyPaperExact(x, z, h).state; },
      [](float x, float h) { return ExactParabolaZ_m(x, h); },
      [](double a, float h, double& x, double& z) {
        x = 0.5 * h * std::cos(a);
        z = h + 0.5 * h * std::sin(a);
      });
  const Panel sensible{2.0 * kMarginPx + kPanelPx, h_m};
  DrawPanel(
      s, sensible, "sensible: z/h = 1 - |x|/h - (x/h)\u00b2 ; circle about the pelvis, r = h/2",
      [](float x, float z, float h) { return ClassifyPaperSensible(x, z, h).state; },
      [](float x, float h) { return SensibleParabolaZ_m(x, h); },
      [](double a, float h, double& x, double& z) {
        x = 0.5 * h * std::cos(a);
        z = 0.5 * h + 0.5 * h * std::sin(a);
      });
  char legend[512];
  std::snprintf(legend, sizeof legend,
                "<text x=\"%d\" y=\"%d\" font-size=\"12\" font-family=\"sans-serif\">h = %.2f m. "
                "grey: stand (head within %.0f %% of h of the red dot), blue: crouch, red: lean, "
                "white: step. Red dot: standing head; green: pelvis at h/2.</text>\n",
                kMarginPx, kMarginPx + kPanelPx + 34, static_cast<double>(h_m),
                100.0 * static_cast<double>(kStandRadiusFrac));
  s += legend;
  s += "</svg>\n";
  return s;
}

}  // namespace proprio::ik::posture
