/* proprio_shm_predict: constant-velocity extrapolation of a device pose for renderers.
 * The horizon is clamped so a stale or hung pose never flies off. */
#include <math.h>

#include "reader_internal.h"

static const int64_t kDefaultHorizonNs = 50 * 1000 * 1000;

proprio_shm_status proprio_shm_predict(const proprio_shm_frame* frame, uint32_t device, int64_t t_ns,
                                       int64_t max_horizon_ns, proprio_shm_pose* out) {
  if (!frame || !out || device >= PROPRIO_SHM_DEVICE_COUNT) return PROPRIO_SHM_EINVAL;
  const proprio_shm_device* d = &frame->devices[device];
  if (!(d->status & PROPRIO_SHM_DEV_CONNECTED)) return PROPRIO_SHM_EINVAL;
  if (max_horizon_ns <= 0) max_horizon_ns = kDefaultHorizonNs;
  int64_t dt_ns = t_ns - d->sample_time_ns;
  if (dt_ns < 0) dt_ns = 0; /* never extrapolate backwards */
  if (dt_ns > max_horizon_ns) dt_ns = max_horizon_ns;
  const float dt = (float)((double)dt_ns * 1e-9);

  *out = d->pose;
  for (int i = 0; i < 3; ++i) out->position_m[i] = d->pose.position_m[i] + d->linear_velocity_mps[i] * dt;

  /* q(t) = exp(w dt / 2) * q, with w in the world frame (left multiplication). */
  const float wx = d->angular_velocity_radps[0], wy = d->angular_velocity_radps[1],
              wz = d->angular_velocity_radps[2];
  const float rate = sqrtf(wx * wx + wy * wy + wz * wz);
  const float half = 0.5f * rate * dt;
  if (rate < 1e-9f || half == 0.0f) return PROPRIO_SHM_OK;
  const float s = sinf(half) / rate;
  const float dx = wx * s, dy = wy * s, dz = wz * s, dw = cosf(half);
  const float* q = d->pose.orientation_xyzw;
  const float qx = q[0], qy = q[1], qz = q[2], qw = q[3];
  float r[4] = {dw * qx + dx * qw + dy * qz - dz * qy, dw * qy - dx * qz + dy * qw + dz * qx,
                dw * qz + dx * qy - dy * qx + dz * qw, dw * qw - dx * qx - dy * qy - dz * qz};
  const float n = sqrtf(r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3]);
  if (n > 0.0f) {
    for (int i = 0; i < 4; ++i) out->orientation_xyzw[i] = r[i] / n;
  }
  return PROPRIO_SHM_OK;
}
