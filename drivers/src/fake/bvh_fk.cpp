// Forward kinematics of a BvhClip, and the per-joint choice of how position channels apply.
#include <algorithm>
#include <cmath>

#include "proprio/drivers/fake/bvh.hpp"
#include "stats.hpp"

namespace proprio::drivers::fake {

namespace {

// Right-handed rotation about one axis by `deg` degrees (column vectors).
glm::dmat3 axis_rotation(int axis, double deg) {
  const double a = deg * (3.14159265358979323846 / 180.0);
  const double c = std::cos(a);
  const double s = std::sin(a);
  glm::dmat3 r(1.0);  // glm is column-major: r[col][row]
  const int i = (axis + 1) % 3;
  const int j = (axis + 2) % 3;
  r[i][i] = c;
  r[j][j] = c;
  r[j][i] = -s;  // row i, column j
  r[i][j] = s;   // row j, column i
  return r;
}

bool has_position(const BvhJoint& j) {
  return std::any_of(j.channels.begin(), j.channels.end(),
                     [](BvhChannel c) { return static_cast<int>(c) < 3; });
}

}  // namespace

std::vector<BvhPositionMode> resolve_position_modes(const BvhClip& clip, BvhPositionMode requested) {
  std::vector<BvhPositionMode> modes(clip.joints.size(), BvhPositionMode::add);
  std::vector<double> column(clip.frame_count());
  for (std::size_t ji = 0; ji < clip.joints.size(); ++ji) {
    const BvhJoint& j = clip.joints[ji];
    if (!has_position(j)) continue;
    if (requested != BvhPositionMode::automatic) {
      modes[ji] = requested;
      continue;
    }
    if (j.parent < 0) {  // for a root the choice only shifts the clip
      modes[ji] = BvhPositionMode::replace;
      continue;
    }
    glm::dvec3 med{0.0};
    for (std::size_t k = 0; k < j.channels.size(); ++k) {
      const int c = static_cast<int>(j.channels[k]);
      if (c >= 3) continue;
      for (std::size_t f = 0; f < column.size(); ++f) column[f] = clip.frame(f)[j.first_channel + k];
      med[c] = detail::median(column);
    }
    modes[ji] = glm::length(med - j.offset) <= glm::length(med) ? BvhPositionMode::replace : BvhPositionMode::add;
  }
  return modes;
}

void bvh_forward_kinematics(const BvhClip& clip, std::size_t frame, std::span<const BvhPositionMode> modes,
                            std::span<glm::dvec3> position, std::span<glm::dmat3> rotation) noexcept {
  const std::span<const double> row = clip.frame(frame);
  for (std::size_t ji = 0; ji < clip.joints.size(); ++ji) {
    const BvhJoint& j = clip.joints[ji];
    glm::dmat3 r_local(1.0);
    glm::dvec3 pos{0.0};
    bool has_pos = false;
    for (std::size_t k = 0; k < j.channels.size(); ++k) {
      const int c = static_cast<int>(j.channels[k]);
      const double v = row[j.first_channel + k];
      if (c >= 3) {
        r_local = r_local * axis_rotation(c - 3, v);
      } else {
        pos[c] = v;
        has_pos = true;
      }
    }
    glm::dvec3 t_local = j.offset;
    if (has_pos) t_local = modes[ji] == BvhPositionMode::replace ? pos : j.offset + pos;
    if (j.parent < 0) {
      rotation[ji] = r_local;
      position[ji] = t_local;
    } else {
      const auto p = static_cast<std::size_t>(j.parent);
      rotation[ji] = rotation[p] * r_local;
      position[ji] = position[p] + rotation[p] * t_local;
    }
  }
}

}  // namespace proprio::drivers::fake
