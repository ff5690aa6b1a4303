// Orientation filter for one IMU (our own implementation of the method published as VQF,
// Laidig & Seel, Information Fusion 91, 2023): strapdown gyro integration into an almost
// inertial frame I, tilt from the accelerometer low-passed *in I* (linear acceleration
// integrates to a bounded velocity change there, so it averages out), rest detection with
// gyro-bias estimation at rest and during motion, and a decoupled scalar heading offset from
// the magnetometer with disturbance rejection. Output: sensor -> ENU (x east, y magnetic
// north, z up). Float throughout; no trig, allocation or exceptions per sample.
#pragma once

#include <cstdint>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "proprio/drivers/imu_sample.hpp"
#include "proprio/fusion/low_pass.hpp"

namespace proprio::fusion {

// One parameter set for every device; see docs/fusion.md for the reasoning behind each.
struct ImuFilterParams {
  float tau_acc_s = 3.0f;  // accelerometer low-pass in I (tilt correction time constant)
  // Heading offset: a scalar Kalman filter. Gyro heading drift grows as a random walk whose
  // intensity rises with rotation rate (scale-factor and misalignment errors), the
  // magnetometer heading carries correlated errors (tilt error x tan(dip), field gradients).
  float head_drift_psd = 1.7e-6f;       // rad^2/s at rest
  float head_drift_per_radps = 0.0f;    // extra drift rate per rad/s of rotation
  float mag_heading_psd = 2.7e-3f;      // rad^2 * s, at rest
  float mag_noise_per_radps = 0.0f;     // relative growth of that noise per rad/s (timing skew)
  float head_sigma_init_rad = 3.2f;     // unknown at start

  // Rest: gyro and accelerometer stay near their own low-pass references for rest_min_s.
  float rest_tau_s = 0.5f;
  float rest_gyr_th_radps = 2.0f * 0.0174532925f;
  float rest_acc_th_mps2 = 0.5f;
  float rest_min_s = 1.5f;

  // Gyro bias (all rad/s), a Kalman filter with a diagonal covariance in the sensor frame.
  // Rest: the raw gyro is bias plus white noise. Motion: the rate of the tilt correction is
  // minus the low-passed R_6d times the bias error (only horizontal axes are observed).
  float gyr_noise_radps = 0.0025f;
  float bias_sigma_init_radps = 0.5f * 0.0174532925f;
  float bias_forget_s = 1000.0f;  // bias uncertainty grows back to sigma_init over this time
  float bias_motion_psd = 2e-3f;  // noise density of the tilt-correction rate, (rad/s)^2 * s
  float bias_clip_radps = 2.0f * 0.0174532925f;
  // Gyro scale-factor error per axis, observed like the bias but through rate x rotation.
  float scale_sigma_init = 0.02f;  // MEMS scale tolerance is ~1-3 %
  float scale_clip = 0.03f;
  float bias_converged_radps = 0.1f * 0.0174532925f;

  // Magnetic disturbance: field norm / dip versus a slowly adapting reference.
  float mag_norm_th = 0.1f;                   // relative
  float mag_dip_th_rad = 10.0f * 0.0174532925f;
  float mag_ref_tau_s = 20.0f;
  float mag_new_field_s = 20.0f;              // matching time before a new field is accepted
  float mag_new_field_first_s = 5.0f;         // ... the first time
  float mag_new_field_min_rate_radps = 20.0f * 0.0174532925f;  // only while rotating
  float mag_gate_sigma = 1e3f;                // heading innovation gate
  float mag_heading_sigma_rad = 2.0f * 0.0174532925f;  // one sample's heading noise
  float mag_max_reject_s = 60.0f;             // then correct anyway, ...
  float mag_reject_gain_factor = 0.5f;        // ... twice as slowly

  float max_gap_s = 0.25f;  // longer gaps restart the low-pass filters (bias is kept)
};

struct ImuFilterFlags {
  bool at_rest = false;
  bool mag_disturbed = false;
  bool bias_converged = false;
  bool heading_from_mag = false;  // the 9D heading has been initialised from the magnetometer
};

class ImuFilter {
 public:
  explicit ImuFilter(const ImuFilterParams& params = {}) noexcept;

  // Feeds one sample (sensor frame, SI). Out-of-order or duplicate timestamps are ignored
  // (returns false). Magnetometer data is used only when sample.has_mag and use_mag.
  bool update(const drivers::ImuSample& sample) noexcept;

  void set_use_mag(bool use) noexcept { use_mag_ = use; }
  void reset() noexcept;

  // Sensor -> ENU without heading correction (arbitrary but drift-compensated heading).
  [[nodiscard]] glm::quat quat_6d() const noexcept { return q_acc_ * q_gyr_; }
  // Sensor -> ENU with the magnetometer heading (equals quat_6d until a field was seen).
  [[nodiscard]] glm::quat quat_9d() const noexcept;
  // Angular rate of the sensor in its own frame, bias removed, rad/s.
  [[nodiscard]] glm::vec3 angular_rate_radps() const noexcept { return last_rate_radps_; }
  [[nodiscard]] const ImuFilterFlags& flags() const noexcept { return flags_; }

  [[nodiscard]] glm::vec3 bias_radps() const noexcept { return bias_radps_; }
  [[nodiscard]] glm::vec3 scale_error() const noexcept { return scale_err_; }
  [[nodiscard]] float bias_sigma_radps() const noexcept;
  // Restores a stored bias (e.g. from BiasStore) with its uncertainty.
  void set_bias(const glm::vec3& bias_radps, float sigma_radps) noexcept;

 private:
  void start(const drivers::ImuSample& s) noexcept;
  void update_rest(const drivers::ImuSample& s, float dt_s) noexcept;
  void update_bias_motion(const glm::vec3& corr_E, float dt_s) noexcept;
  void update_mag(const glm::vec3& mag_uT, const glm::quat& q6, float dt_s) noexcept;

  ImuFilterParams p_;
  bool use_mag_ = true;
  bool started_ = false;
  std::int64_t last_t_ns_ = 0;
  std::int64_t cached_dt_ns_ = -1;
  float gain_acc_ = 0.0f;   // per-stage low-pass gains for cached_dt_ns_
  float gain_rest_ = 0.0f;
  float gain_mag_ref_ = 0.0f;
  float inv_dt_ = 0.0f;
  float r_motion_ = 0.0f;   // bias_motion_psd / dt
  float r_mag_ = 0.0f;      // mag_heading_psd / dt
  bool settled_ = false;    // tilt low-pass past its running-mean start-up
  float t_since_start_s_ = 0.0f;
  float acc_samples_ = 0.0f;  // running-mean start-up of the tilt low-pass

  glm::quat q_gyr_{1.0f, 0.0f, 0.0f, 0.0f};  // sensor -> I, strapdown
  glm::quat q_acc_{1.0f, 0.0f, 0.0f, 0.0f};  // I -> ENU without heading (tilt correction)
  LowPass2Vec3 acc_lp_I_;                     // accelerometer in I
  // Earth x and y axes seen in the sensor frame (rows of R_6d), low-passed like the
  // accelerometer: the tilt correction responds to bias through this same filter.
  LowPass2Vec3 east_S_lp_;
  LowPass2Vec3 north_S_lp_;
  LowPass2Vec3 east_gyr_lp_;   // the same rows times the raw gyro, for the scale factor
  LowPass2Vec3 north_gyr_lp_;
  glm::vec3 last_rate_radps_{0.0f};

  // Gyro bias, sensor frame, and its variance per axis.
  glm::vec3 bias_radps_{0.0f};
  glm::vec3 bias_var_{0.0f};
  glm::vec3 scale_err_{0.0f};  // gyro reads (1 + scale_err) times the true rate
  glm::vec3 scale_var_{0.0f};

  // Rest detection.
  LowPass2Vec3 rest_gyr_lp_;
  LowPass2Vec3 rest_acc_lp_;
  float rest_time_s_ = 0.0f;

  // Heading offset delta (rotation about ENU z applied after quat_6d) as (cos, sin) of delta/2.
  float head_c_ = 1.0f;
  float head_s_ = 0.0f;
  float head_var_ = 0.0f;          // rad^2
  float mag_ref_norm_ = 0.0f;      // reference field norm, uT (0 = none yet)
  float mag_ref_dip_ = 0.0f;       // reference dip, rad
  float mag_cand_norm_ = 0.0f;     // candidate for a new homogeneous field
  float mag_cand_dip_ = 0.0f;
  float mag_cand_time_s_ = 0.0f;
  float mag_disturbed_s_ = 0.0f;
  float mag_undisturbed_s_ = 0.0f;
  float head_rejected_s_ = 0.0f;
  bool mag_ref_accepted_once_ = false;

  ImuFilterFlags flags_{};
};

// Memory budget from the issue: state <= 1 KiB per IMU.
static_assert(sizeof(ImuFilter) <= 1024, "ImuFilter state must fit in 1 KiB");

}  // namespace proprio::fusion
