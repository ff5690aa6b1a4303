#include "proprio/drivers/fake/imu_synth.hpp"

#include <algorithm>
#include <cmath>

#include "proprio/core/clock.hpp"

namespace proprio::drivers::fake {

namespace {

// Rotation vector (axis * angle) of a unit quaternion, shortest way round.
glm::vec3 rotation_vector(glm::quat q) {
  if (q.w < 0.0f) q = -q;
  const glm::vec3 v{q.x, q.y, q.z};
  const float s = glm::length(v);
  if (s < 1e-7f) return 2.0f * v;
  return v * (2.0f * std::atan2(s, q.w) / s);
}

struct ImuState {
  glm::vec3 position_m;
  glm::quat orientation;  // R_world_imu
};

ImuState imu_state(const BodyTruth& t, BodyPart part, const Pose& T_device_imu) {
  const Pose p = device_pose(t, part) * T_device_imu;
  return {p.position_m, p.orientation};
}

}  // namespace

const Pose& device_pose(const BodyTruth& t, BodyPart part) noexcept {
  switch (part) {
    case BodyPart::left_hand: return t.T_world_left;
    case BodyPart::right_hand: return t.T_world_right;
    case BodyPart::head: break;
  }
  return t.T_world_head;
}

glm::vec3 quantise(const AxisSensor& s, const glm::vec3& v, std::array<std::int32_t, 3>& counts, bool& clipped) noexcept {
  if (s.lsb <= 0.0f) return v;
  glm::vec3 out;
  for (int i = 0; i < 3; ++i) {
    const double c = std::nearbyint(static_cast<double>(v[i]) / static_cast<double>(s.lsb));
    const double lo = s.min_count;
    const double hi = s.max_count;
    if (c < lo || c > hi) clipped = true;
    counts[static_cast<std::size_t>(i)] = static_cast<std::int32_t>(std::clamp(c, lo, hi));
    out[i] = static_cast<float>(counts[static_cast<std::size_t>(i)]) * s.lsb;
  }
  return out;
}

bool ImuSynthJob::Validate() const noexcept {
  return motion != nullptr && model != nullptr && out != nullptr && step_ns > 0 && t_ns >= 0;
}

bool ImuSynthJob::Run() const noexcept {
  if (!Validate()) return false;
  BodyTruth a, b, c;
  if (!motion->sample(t_ns, b)) return false;
  // Central differences where the motion allows, one-sided at its ends.
  std::int64_t ta = t_ns - step_ns;
  std::int64_t tc = t_ns + step_ns;
  if (ta < 0 || !motion->sample(ta, a)) {
    ta = t_ns;
    a = b;
  }
  if (!motion->sample(tc, c)) {
    tc = t_ns;
    c = b;
  }
  const ImuState sa = imu_state(a, part, model->T_device_imu);
  const ImuState sb = imu_state(b, part, model->T_device_imu);
  const ImuState sc = imu_state(c, part, model->T_device_imu);

  // Body-frame angular rate: mean of the two half-step rotations, each in its own frame.
  glm::vec3 omega{0.0f};
  int spans = 0;
  if (tc > t_ns) {
    omega += rotation_vector(glm::conjugate(sb.orientation) * sc.orientation) / static_cast<float>(ns_to_s(tc - t_ns));
    ++spans;
  }
  if (t_ns > ta) {
    omega += rotation_vector(glm::conjugate(sa.orientation) * sb.orientation) / static_cast<float>(ns_to_s(t_ns - ta));
    ++spans;
  }
  if (spans > 0) omega /= static_cast<float>(spans);

  glm::vec3 acc_world{0.0f};
  if (tc > t_ns && t_ns > ta) {
    const float h1 = static_cast<float>(ns_to_s(t_ns - ta));
    const float h2 = static_cast<float>(ns_to_s(tc - t_ns));
    acc_world = 2.0f * ((sc.position_m - sb.position_m) / h2 - (sb.position_m - sa.position_m) / h1) / (h1 + h2);
  }
  const glm::quat q_imu_world = glm::conjugate(sb.orientation);

  SynthSample& s = *out;
  s = SynthSample{};
  s.truth.t_ns = t_ns;
  s.truth.gyr_radps = omega;
  s.truth.acc_mps2 = q_imu_world * (acc_world + kGravity_mps2 * kUp);
  s.truth.has_mag = model->has_mag;
  if (model->has_mag) s.truth.mag_uT = q_imu_world * field.world_uT(sb.position_m);

  auto corrupt = [&](const AxisSensor& sensor, glm::vec3 v) {
    v += sensor.bias;
    if (rng != nullptr && sensor.noise_sigma > 0.0f) {
      std::normal_distribution<float> noise(0.0f, sensor.noise_sigma);
      for (int i = 0; i < 3; ++i) v[i] += noise(*rng);
    }
    return v;
  };
  s.reading = s.truth;
  s.reading.acc_mps2 = quantise(model->acc, corrupt(model->acc, s.truth.acc_mps2), s.acc_counts, s.clipped);
  s.reading.gyr_radps = quantise(model->gyr, corrupt(model->gyr, s.truth.gyr_radps), s.gyr_counts, s.clipped);
  if (model->has_mag)
    s.reading.mag_uT = quantise(model->mag, corrupt(model->mag, s.truth.mag_uT), s.mag_counts, s.clipped);
  return true;
}

}  // namespace proprio::drivers::fake
