// ImuFilter: see imu_filter.hpp for the method; equations are in docs/fusion.md.
#include "proprio/fusion/imu_filter.hpp"

#include <algorithm>
#include <cmath>

#include "proprio/fusion/fast_math.hpp"

namespace proprio::fusion {

ImuFilter::ImuFilter(const ImuFilterParams& params) noexcept
    : p_(params),
      bias_var_(params.bias_sigma_init_radps * params.bias_sigma_init_radps),
      scale_var_(params.scale_sigma_init * params.scale_sigma_init) {}

namespace {
bool all_below(const glm::vec3& var, float sigma) {
  const float v = sigma * sigma;
  return var.x < v && var.y < v && var.z < v;
}
}  // namespace

void ImuFilter::reset() noexcept {
  const bool use_mag = use_mag_;
  *this = ImuFilter(p_);
  use_mag_ = use_mag;
}

float ImuFilter::bias_sigma_radps() const noexcept {
  return std::sqrt(std::max(bias_var_.x, std::max(bias_var_.y, bias_var_.z)));
}

void ImuFilter::set_bias(const glm::vec3& bias_radps, float sigma_radps) noexcept {
  const float clip = p_.bias_clip_radps;
  bias_radps_ = glm::clamp(bias_radps, glm::vec3(-clip), glm::vec3(clip));
  if (!std::isfinite(bias_radps_.x + bias_radps_.y + bias_radps_.z)) bias_radps_ = glm::vec3(0.0f);
  const float s = std::isfinite(sigma_radps) ? std::max(sigma_radps, 0.0f) : p_.bias_sigma_init_radps;
  bias_var_ = glm::vec3(std::min(s * s, p_.bias_sigma_init_radps * p_.bias_sigma_init_radps));
  flags_.bias_converged = all_below(bias_var_, p_.bias_converged_radps);
}

glm::quat ImuFilter::quat_9d() const noexcept { return quat_about_z(head_c_, head_s_) * quat_6d(); }

void ImuFilter::start(const drivers::ImuSample& s) noexcept {
  started_ = true;
  last_t_ns_ = s.t_ns;
  q_gyr_ = glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
  acc_lp_I_.reset(s.acc_mps2);
  acc_samples_ = 1.0f;
  rest_gyr_lp_.reset(s.gyr_radps);
  rest_acc_lp_.reset(s.acc_mps2);
  rest_time_s_ = 0.0f;
  // Initial tilt straight from the first accelerometer sample (I = sensor frame at t0).
  const float n = glm::length(s.acc_mps2);
  q_acc_ = glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
  if (n > 1e-3f) {
    const glm::vec3 a = s.acc_mps2 / n;
    const float qw = std::sqrt(std::max(0.5f * (a.z + 1.0f), 0.0f));
    q_acc_ = qw > 1e-6f ? glm::quat(qw, 0.5f * a.y / qw, -0.5f * a.x / qw, 0.0f)
                        : glm::quat(0.0f, 1.0f, 0.0f, 0.0f);
  }
  east_S_lp_.reset(glm::conjugate(q_acc_) * glm::vec3(1.0f, 0.0f, 0.0f));
  north_S_lp_.reset(glm::conjugate(q_acc_) * glm::vec3(0.0f, 1.0f, 0.0f));
  east_gyr_lp_.reset(glm::vec3(0.0f));
  north_gyr_lp_.reset(glm::vec3(0.0f));
  if (use_mag_ && s.has_mag) update_mag(s.mag_uT, quat_6d(), 0.0f);
}

bool ImuFilter::update(const drivers::ImuSample& s) noexcept {
  // A non-finite reading (corrupt report) is dropped rather than poisoning the state.
  const float sum = s.gyr_radps.x + s.gyr_radps.y + s.gyr_radps.z + s.acc_mps2.x + s.acc_mps2.y +
                    s.acc_mps2.z;
  if (!std::isfinite(sum)) return false;
  if (!started_) {
    start(s);
    return true;
  }
  const std::int64_t dt_ns = s.t_ns - last_t_ns_;
  if (dt_ns <= 0) return false;  // duplicate or out of order
  last_t_ns_ = s.t_ns;
  float dt_s = static_cast<float>(dt_ns) * 1e-9f;
  const bool gap = dt_s > p_.max_gap_s;
  if (gap) dt_s = p_.max_gap_s;  // hold the rate over at most max_gap, then restart filters
  if (dt_ns != cached_dt_ns_) {  // divisions only when the interval changes
    cached_dt_ns_ = dt_ns;
    gain_acc_ = lp_gain(dt_s, 0.5f * p_.tau_acc_s);
    gain_rest_ = lp_gain(dt_s, 0.5f * p_.rest_tau_s);
    gain_mag_ref_ = lp_gain(dt_s, p_.mag_ref_tau_s);
    inv_dt_ = 1.0f / dt_s;
    r_motion_ = p_.bias_motion_psd * inv_dt_;
    r_mag_ = p_.mag_heading_psd * inv_dt_;
  }
  t_since_start_s_ += dt_s;

  // 1. Strapdown: q_gyr <- q_gyr * exp(omega dt / 2), right-multiplied (body rate).
  const glm::vec3 rate = s.gyr_radps - bias_radps_ - scale_err_ * s.gyr_radps;
  last_rate_radps_ = rate;
  q_gyr_ = renormalized(q_gyr_ * quat_from_rotvec(rate * dt_s));

  // 2. Tilt: accelerometer in I, low-passed there, then rotated by the current correction.
  const glm::vec3 acc_I = q_gyr_ * s.acc_mps2;
  if (gap) {
    acc_lp_I_.reset(acc_I);
    acc_samples_ = 1.0f;
    rest_time_s_ = 0.0f;
    settled_ = false;
  }
  // Start-up: a running mean until the low-pass has seen tau_acc of data.
  float g = gain_acc_;
  if (!settled_) {
    acc_samples_ += 1.0f;
    g = std::max(gain_acc_, 1.0f / acc_samples_);
    settled_ = g == gain_acc_;
  }
  const bool settled = settled_;
  const glm::vec3 acc_E = q_acc_ * acc_lp_I_.step(acc_I, g);
  const float n2 = glm::dot(acc_E, acc_E);
  glm::vec3 corr_E{0.0f};  // rotation vector applied to the tilt this step (earth frame)
  if (n2 > 1e-6f) {
    const glm::vec3 a = acc_E * (1.0f / std::sqrt(n2));
    // Shortest rotation taking a onto +z: axis a x z = (a.y, -a.x, 0).
    const float qw = std::sqrt(std::max(0.5f * (a.z + 1.0f), 0.0f));
    if (qw > 1e-6f) {
      const float h = 0.5f / qw;
      const glm::quat qc(qw, a.y * h, -a.x * h, 0.0f);
      q_acc_ = renormalized(qc * q_acc_);
      corr_E = glm::vec3(2.0f * qc.x, 2.0f * qc.y, 0.0f);
    } else {
      q_acc_ = normalized_or_identity(glm::quat(0.0f, 1.0f, 0.0f, 0.0f) * q_acc_);
    }
  }

  // 3. Rest detection and bias at rest.
  update_rest(s, dt_s);

  // 4. Bias during motion: the tilt correction undoes drift R*(bias error) in the horizontal
  //    plane, so its rate, taken back to the sensor frame, measures the bias error there.
  const glm::quat q6 = quat_6d();
  // Rows 0 and 1 of R(q6): ENU east and north in sensor coordinates.
  const glm::vec3 east_S(1.0f - 2.0f * (q6.y * q6.y + q6.z * q6.z), 2.0f * (q6.x * q6.y - q6.w * q6.z),
                         2.0f * (q6.x * q6.z + q6.w * q6.y));
  const glm::vec3 north_S(2.0f * (q6.x * q6.y + q6.w * q6.z), 1.0f - 2.0f * (q6.x * q6.x + q6.z * q6.z),
                          2.0f * (q6.y * q6.z - q6.w * q6.x));
  east_S_lp_.step(east_S, g);
  north_S_lp_.step(north_S, g);
  east_gyr_lp_.step(east_S * s.gyr_radps, g);
  north_gyr_lp_.step(north_S * s.gyr_radps, g);
  if (!flags_.at_rest && settled) update_bias_motion(corr_E, dt_s);

  // 5. Heading.
  if (use_mag_ && s.has_mag && std::isfinite(s.mag_uT.x + s.mag_uT.y + s.mag_uT.z)) {
    update_mag(s.mag_uT, q6, dt_s);
  }
  return true;
}

void ImuFilter::update_rest(const drivers::ImuSample& s, float dt_s) noexcept {
  const glm::vec3& gyr_lp = rest_gyr_lp_.step(s.gyr_radps, gain_rest_);
  const glm::vec3 dg = s.gyr_radps - gyr_lp;
  const glm::vec3 da = s.acc_mps2 - rest_acc_lp_.step(s.acc_mps2, gain_rest_);
  // The absolute check keeps a steady spin about the vertical (constant gyro and
  // accelerometer) from passing as rest: a resting gyro reads only its bias.
  const bool still = glm::dot(dg, dg) < p_.rest_gyr_th_radps * p_.rest_gyr_th_radps &&
                     glm::dot(da, da) < p_.rest_acc_th_mps2 * p_.rest_acc_th_mps2 &&
                     glm::dot(gyr_lp, gyr_lp) < p_.bias_clip_radps * p_.bias_clip_radps;
  rest_time_s_ = still ? rest_time_s_ + dt_s : 0.0f;
  flags_.at_rest = rest_time_s_ >= p_.rest_min_s;

  // Uncertainty grows back to sigma_init over bias_forget_s (temperature, ageing).
  const float var_init = p_.bias_sigma_init_radps * p_.bias_sigma_init_radps;
  bias_var_ = glm::min(bias_var_ + dt_s * var_init / p_.bias_forget_s, glm::vec3(var_init));
  if (flags_.at_rest) {
    // Kalman update per axis: at rest the raw gyro is bias plus white noise.
    const float r = p_.gyr_noise_radps * p_.gyr_noise_radps;
    const glm::vec3 k = bias_var_ / (bias_var_ + r);
    bias_radps_ += k * (s.gyr_radps - bias_radps_);
    bias_var_ *= 1.0f - k;
    const float clip = p_.bias_clip_radps;
    bias_radps_ = glm::clamp(bias_radps_, glm::vec3(-clip), glm::vec3(clip));
  }
  flags_.bias_converged = all_below(bias_var_, p_.bias_converged_radps);
}

void ImuFilter::update_bias_motion(const glm::vec3& corr_E, float dt_s) noexcept {
  // Measurement y = corr/dt = -(h_b . bias_err + h_s . scale_err) per horizontal earth axis,
  // noise psd/dt; sequential scalar updates with a diagonal covariance.
  const float r = r_motion_;
  const float inv_dt = inv_dt_;
  const float var_s0 = p_.scale_sigma_init * p_.scale_sigma_init;
  scale_var_ = glm::min(scale_var_ + dt_s * var_s0 / p_.bias_forget_s, glm::vec3(var_s0));
  for (int row = 0; row < 2; ++row) {
    const glm::vec3& hb = row == 0 ? east_S_lp_.stage2 : north_S_lp_.stage2;
    const glm::vec3& hs = row == 0 ? east_gyr_lp_.stage2 : north_gyr_lp_.stage2;
    const float y = (row == 0 ? corr_E.x : corr_E.y) * inv_dt;
    const glm::vec3 phb = bias_var_ * hb;
    const glm::vec3 phs = scale_var_ * hs;
    const float inv_s = 1.0f / (glm::dot(phb, hb) + glm::dot(phs, hs) + r);
    bias_radps_ -= phb * (y * inv_s);
    bias_var_ -= phb * phb * inv_s;
    scale_err_ -= phs * (y * inv_s);
    scale_var_ -= phs * phs * inv_s;
  }
  scale_err_ = glm::clamp(scale_err_, glm::vec3(-p_.scale_clip), glm::vec3(p_.scale_clip));
  const float clip = p_.bias_clip_radps;
  bias_radps_ = glm::clamp(bias_radps_, glm::vec3(-clip), glm::vec3(clip));
}

void ImuFilter::update_mag(const glm::vec3& mag_uT, const glm::quat& q6, float dt_s) noexcept {
  const glm::vec3 m = q6 * mag_uT;  // field in the heading-free earth frame
  const float h2 = m.x * m.x + m.y * m.y;
  const float norm = std::sqrt(h2 + m.z * m.z);
  if (!(norm > 1e-3f) || !std::isfinite(norm)) return;
  const float hnorm = std::sqrt(h2);
  const float dip = fast_atan2(-m.z, hnorm);  // positive when the field points down

  // Disturbance: norm or dip away from the reference.
  if (mag_ref_norm_ <= 0.0f) {
    mag_ref_norm_ = mag_cand_norm_ = norm;
    mag_ref_dip_ = mag_cand_dip_ = dip;
  }
  const bool matches_ref = std::fabs(norm - mag_ref_norm_) < p_.mag_norm_th * mag_ref_norm_ &&
                           std::fabs(dip - mag_ref_dip_) < p_.mag_dip_th_rad;
  const float g_ref = gain_mag_ref_;
  if (matches_ref) {
    mag_ref_norm_ += g_ref * (norm - mag_ref_norm_);
    mag_ref_dip_ += g_ref * (dip - mag_ref_dip_);
    mag_disturbed_s_ = 0.0f;
    // The candidate restarts at every undisturbed sample, so its matching time counts
    // disturbed time only.
    mag_cand_norm_ = norm;
    mag_cand_dip_ = dip;
    mag_cand_time_s_ = 0.0f;
    mag_undisturbed_s_ += dt_s;
    if (mag_undisturbed_s_ >= p_.mag_new_field_first_s) mag_ref_accepted_once_ = true;
    flags_.mag_disturbed = false;
  } else {
    mag_disturbed_s_ += dt_s;
    flags_.mag_disturbed = true;
    // A new homogeneous field is accepted once it stays consistent while rotating (rotation
    // exposes a field that moves with the sensor).
    const bool matches_cand = std::fabs(norm - mag_cand_norm_) < p_.mag_norm_th * mag_cand_norm_ &&
                              std::fabs(dip - mag_cand_dip_) < p_.mag_dip_th_rad;
    if (matches_cand) {
      mag_cand_norm_ += g_ref * (norm - mag_cand_norm_);
      mag_cand_dip_ += g_ref * (dip - mag_cand_dip_);
      if (glm::dot(last_rate_radps_, last_rate_radps_) >
          p_.mag_new_field_min_rate_radps * p_.mag_new_field_min_rate_radps) {
        mag_cand_time_s_ += dt_s;
      }
    } else {
      mag_cand_norm_ = norm;
      mag_cand_dip_ = dip;
      mag_cand_time_s_ = 0.0f;
    }
    const float need = mag_ref_accepted_once_ ? p_.mag_new_field_s : p_.mag_new_field_first_s;
    if (mag_cand_time_s_ >= need) {
      mag_ref_norm_ = mag_cand_norm_;
      mag_ref_dip_ = mag_cand_dip_;
      mag_ref_accepted_once_ = true;
      mag_disturbed_s_ = 0.0f;
      flags_.mag_disturbed = false;
    }
  }
  if (!(hnorm > 1e-3f)) return;

  // Heading: rotate the horizontal field by the current delta, steer it onto north (+y).
  if (!flags_.heading_from_mag) {
    const float delta = std::atan2(m.x, m.y);  // once, at initialisation
    head_c_ = std::cos(0.5f * delta);
    head_s_ = std::sin(0.5f * delta);
    flags_.heading_from_mag = true;
    head_var_ = p_.mag_heading_psd / std::max(dt_s, 1e-3f);
    return;
  }
  const float rate2 = glm::dot(last_rate_radps_, last_rate_radps_);
  const float w2 = p_.head_drift_per_radps * p_.head_drift_per_radps * rate2;
  head_var_ += (p_.head_drift_psd + w2) * dt_s;
  float r = r_mag_ * (1.0f + p_.mag_noise_per_radps * p_.mag_noise_per_radps * rate2);
  const float cd = head_c_ * head_c_ - head_s_ * head_s_;
  const float sd = 2.0f * head_c_ * head_s_;
  const float innovation = fast_atan2(cd * m.x - sd * m.y, sd * m.x + cd * m.y);
  // Innovation gate: a heading that disagrees with the gyro-propagated estimate beyond
  // gate_sigma standard deviations is a disturbance the norm/dip test cannot see (a magnet
  // that moves with the sensor or a local field that only turns the horizontal component).
  const float gate = p_.mag_gate_sigma * p_.mag_gate_sigma *
                     (head_var_ + p_.mag_heading_sigma_rad * p_.mag_heading_sigma_rad);
  const bool outlier = innovation * innovation > gate;
  head_rejected_s_ = outlier ? head_rejected_s_ + dt_s : 0.0f;
  if (outlier) flags_.mag_disturbed = true;
  if (flags_.mag_disturbed) {
    if (std::max(mag_disturbed_s_, head_rejected_s_) < p_.mag_max_reject_s) return;
    r /= p_.mag_reject_gain_factor * p_.mag_reject_gain_factor;
  }
  const float k = head_var_ / (head_var_ + r);
  head_var_ *= 1.0f - k;
  const float half = 0.5f * k * innovation;
  const float c = head_c_ - head_s_ * half;
  const float s = head_s_ + head_c_ * half;
  const float n2 = c * c + s * s;
  // Near unit after a small step: one Newton step; large start-up steps: exact.
  const float k_norm = std::fabs(n2 - 1.0f) < 1e-3f ? 1.5f - 0.5f * n2 : 1.0f / std::sqrt(n2);
  head_c_ = c * k_norm;
  head_s_ = s * k_norm;
}

}  // namespace proprio::fusion
