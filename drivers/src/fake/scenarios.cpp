// The built-in scenarios: each is a Stance curve over one loop period. Every scenario
// except `tpose` starts with the calibration T-pose (2 s still) and lowers the arms over
// 1 s, as a real user would before the loop starts.
#include "proprio/drivers/fake/scenarios.hpp"

#include <array>
#include <cmath>
#include <numbers>

#include "proprio/core/clock.hpp"
#include "scripted_body.hpp"

namespace proprio::drivers::fake {

namespace {

using detail::Stance;
constexpr float kPi = std::numbers::pi_v<float>;
constexpr float kDeg = kPi / 180.0f;

using StanceFn = Stance (*)(const BodyDims&, float t_s);

Stance neutral(const BodyDims& d) {
  Stance s;
  s.left = detail::hand_rest(d, true);
  s.right = detail::hand_rest(d, false);
  return s;
}

Stance tpose(const BodyDims& d, float) {
  Stance s;
  s.left = detail::hand_tpose(d, true);
  s.right = detail::hand_tpose(d, false);
  return s;
}

// Standing still but alive: slow sway, glances, breathing. Every term is a whole number
// of cycles per 4 s and starts and ends at rest, so idle can sit between other segments.
float bump(float f_hz, float t) { return 0.5f * (1.0f - std::cos(2.0f * kPi * f_hz * t)); }

Stance idle(const BodyDims& d, float t) {
  Stance s = neutral(d);
  s.head_offset_m = {0.01f * bump(0.25f, t), -0.003f * bump(0.5f, t), 0.006f * bump(0.25f, t)};
  s.head_yaw_rad = 8.0f * kDeg * bump(0.25f, t);
  s.head_pitch_rad = -3.0f * kDeg * bump(0.5f, t);
  const glm::vec3 breathe{0.0f, 0.005f * bump(0.25f, t), 0.0f};
  s.left.position_m += breathe;
  s.right.position_m += breathe;
  return s;
}

// 6 s: stand, squat down by 0.2 H over 1 s, hold 2.5 s, rise.
Stance crouch(const BodyDims& d, float t) {
  Stance s = neutral(d);
  const float depth = 0.2f * d.height_m * detail::envelope(t, 0.75f, 5.25f, 1.0f);
  s.crouch_m = depth;
  s.lean_rad = 10.0f * kDeg * depth / (0.2f * d.height_m);  // people tip forward to balance
  s.head_pitch_rad = -0.5f * s.lean_rad;
  if (depth > 0.1f * d.height_m) s.posture = Posture::crouch;
  return s;
}

// 6 s: bow forward to 40 degrees and back, knees straight.
Stance lean(const BodyDims& d, float t) {
  Stance s = neutral(d);
  s.lean_rad = 40.0f * kDeg * detail::envelope(t, 0.75f, 5.25f, 1.25f);
  if (s.lean_rad > 25.0f * kDeg) s.posture = Posture::lean;
  return s;
}

// 6 s: one step forward (0.5 m), pause, one step back.
Stance step(const BodyDims& d, float t) {
  Stance s = neutral(d);
  const float fwd = 0.5f * (detail::smoother((t - 0.5f) / 1.0f) - detail::smoother((t - 3.5f) / 1.0f));
  s.travel_m = {0.0f, 0.0f, -fwd};
  s.head_offset_m.y = -0.02f * std::sin(kPi * detail::smoother(t - 0.5f)) -
                      0.02f * std::sin(kPi * detail::smoother(t - 3.5f));
  return s;
}

// Walk one lap of a 2.5 m-radius circle (turning left): stand 0.5 s, speed up to 1.1 m/s
// over 1.5 s, cruise, slow down, stand. Head bob and arm swing follow the steps (0.7 m
// stride per step) and fade with speed, so the loop starts and ends at rest.
constexpr float kWalkRadius = 2.5f;
constexpr float kWalkSpeed = 1.1f;
constexpr float kWalkRamp = 1.5f;
constexpr float kWalkStand = 0.5f;
constexpr float kWalkLap = 2.0f * kPi * kWalkRadius;
constexpr float kWalkCruise = kWalkLap / kWalkSpeed - kWalkRamp;
constexpr float kWalkPeriod = 2.0f * kWalkStand + 2.0f * kWalkRamp + kWalkCruise;

// Integral of the smoother-step: distance covered while speeding up, per unit speed*ramp.
float ramp_distance(float x) { return x * x * x * x * (x * (x - 3.0f) + 2.5f); }

Stance walk(const BodyDims& d, float t) {
  Stance s = neutral(d);
  const float v = kWalkSpeed;
  const float r = kWalkRamp;
  const float u = t - kWalkStand;
  float dist = 0.0f;
  float speed = 0.0f;  // fraction of cruise speed
  if (u <= 0.0f) {
  } else if (u < r) {
    dist = v * r * ramp_distance(u / r);
    speed = detail::smoother(u / r);
  } else if (u < r + kWalkCruise) {
    dist = 0.5f * v * r + v * (u - r);
    speed = 1.0f;
  } else if (u < 2.0f * r + kWalkCruise) {
    const float x = 1.0f - (u - r - kWalkCruise) / r;
    dist = 0.5f * v * r + v * kWalkCruise + v * r * (0.5f - ramp_distance(x));
    speed = detail::smoother(x);
  } else {
    dist = kWalkLap;
  }
  const float theta = dist / kWalkRadius;
  s.travel_m = {-kWalkRadius + kWalkRadius * std::cos(theta), 0.0f, -kWalkRadius * std::sin(theta)};
  s.yaw_rad = theta;
  const float phase = 2.0f * kPi * dist / (0.7f * d.height_m / 1.75f);  // one cycle per step
  s.head_offset_m = {0.015f * speed * std::sin(0.5f * phase), -0.025f * speed * bump(1.0f, phase / (2.0f * kPi)), 0.0f};
  const float swing = 0.12f * (d.height_m / 1.75f) * speed * std::sin(0.5f * phase);
  s.left.position_m.z += swing;
  s.right.position_m.z -= swing;
  return s;
}

// 8 s: turn on the spot 90 degrees left, back, 90 degrees right, back; the head leads.
Stance turn(const BodyDims& d, float t) {
  Stance s = neutral(d);
  s.yaw_rad = 0.5f * kPi * std::sin(2.0f * kPi * t / 8.0f);
  s.head_yaw_rad = 0.3f * s.yaw_rad;  // the head turns further than the trunk
  return s;
}

// 6 s: right arm reaches straight forward, then the left.
Stance reach(const BodyDims& d, float t) {
  Stance s = neutral(d);
  s.right = detail::blend(s.right, detail::hand_reach(d, false), detail::envelope(t, 0.25f, 2.75f, 0.9f));
  s.left = detail::blend(s.left, detail::hand_reach(d, true), detail::envelope(t, 3.25f, 5.75f, 0.9f));
  return s;
}

// 6 s: right hand goes up, waves at 1.5 Hz, comes down.
Stance wave(const BodyDims& d, float t) {
  Stance s = neutral(d);
  const float w = detail::envelope(t, 0.25f, 5.75f, 1.0f);
  const float phase = 2.0f * kPi * 1.5f * (t - 0.25f);  // the blend fades the swing in and out
  s.right = detail::blend(s.right, detail::hand_wave(d, phase), w);
  return s;
}

// The demo loop: idle, crouch, lean, step, wave.
struct Segment {
  StanceFn fn;
  float length_s;
};
constexpr std::array<Segment, 5> kDemo{{{idle, 4.0f}, {crouch, 6.0f}, {lean, 6.0f}, {step, 6.0f}, {wave, 6.0f}}};

Stance demo(const BodyDims& d, float t) {
  for (const Segment& seg : kDemo) {
    if (t < seg.length_s) return seg.fn(d, t);
    t -= seg.length_s;
  }
  return neutral(d);
}

struct ScenarioDef {
  std::string_view name;
  StanceFn fn;
  float period_s;
  bool tpose_first;
};

constexpr std::array<ScenarioDef, 10> kScenarios{{
    {"tpose", tpose, 10.0f, false},
    {"idle", idle, 4.0f, true},
    {"crouch", crouch, 6.0f, true},
    {"lean", lean, 6.0f, true},
    {"step", step, 6.0f, true},
    {"walk", walk, kWalkPeriod, true},
    {"turn", turn, 8.0f, true},
    {"reach", reach, 6.0f, true},
    {"wave", wave, 6.0f, true},
    {"demo", demo, 28.0f, true},
}};

constexpr std::array<std::string_view, kScenarios.size()> kNames = [] {
  std::array<std::string_view, kScenarios.size()> n{};
  for (std::size_t i = 0; i < kScenarios.size(); ++i) n[i] = kScenarios[i].name;
  return n;
}();

constexpr std::int64_t kArmsDownNs = 1'000'000'000;

class ScriptedMotion final : public MotionSource {
 public:
  ScriptedMotion(const ScenarioDef& def, const BodyDims& dims)
      : def_(def), dims_(dims), period_ns_(s_to_ns(static_cast<double>(def.period_s))),
        prefix_ns_(def.tpose_first ? kTposeHoldNs : 0) {}

  bool sample(std::int64_t t_ns, BodyTruth& out) const noexcept override {
    if (t_ns < 0) return false;
    Stance s = stance_at(t_ns);
    // Travel speed decides "step" (a person moving over the floor), highest priority.
    const Stance before = stance_at(t_ns > 50 * kNsPerMs ? t_ns - 50 * kNsPerMs : 0);
    const Stance after = stance_at(t_ns + 50 * kNsPerMs);
    const glm::vec3 dv = after.travel_m - before.travel_m;
    const float dt_s = static_cast<float>(ns_to_s(t_ns > 50 * kNsPerMs ? 100 * kNsPerMs : t_ns + 50 * kNsPerMs));
    if (glm::length(glm::vec3{dv.x, 0.0f, dv.z}) / dt_s > 0.3f) s.posture = Posture::step;
    out = detail::truth_from_stance(dims_, s);
    return true;
  }
  std::int64_t duration_ns() const noexcept override { return prefix_ns_ + period_ns_; }
  bool loops() const noexcept override { return true; }

 private:
  Stance stance_at(std::int64_t t_ns) const noexcept {
    if (t_ns < prefix_ns_) return tpose(dims_, 0.0f);
    const std::int64_t local_ns = (t_ns - prefix_ns_) % period_ns_;
    Stance s = def_.fn(dims_, static_cast<float>(ns_to_s(local_ns)));
    if (def_.tpose_first && t_ns - prefix_ns_ < kArmsDownNs) {
      const float w = detail::smoother(static_cast<float>(ns_to_s(t_ns - prefix_ns_)));
      const Stance tp = tpose(dims_, 0.0f);
      s.left = detail::blend(tp.left, s.left, w);
      s.right = detail::blend(tp.right, s.right, w);
    }
    return s;
  }

  ScenarioDef def_;
  BodyDims dims_;
  std::int64_t period_ns_;
  std::int64_t prefix_ns_;
};

}  // namespace

std::span<const std::string_view> scenario_names() noexcept { return kNames; }

std::unique_ptr<MotionSource> make_scenario(std::string_view name, float height_m, std::string& error) {
  error.clear();
  if (!(height_m >= 0.5f && height_m <= 2.5f)) {
    error = "person height " + std::to_string(height_m) + " m is outside 0.5..2.5 m";
    return nullptr;
  }
  for (const ScenarioDef& def : kScenarios) {
    if (def.name == name) return std::make_unique<ScriptedMotion>(def, body_dims_for_height(height_m));
  }
  error = "unknown fake scenario '" + std::string(name) +
          "' (tpose, idle, crouch, lean, step, walk, turn, reach, wave, demo)";
  return nullptr;
}

}  // namespace proprio::drivers::fake
