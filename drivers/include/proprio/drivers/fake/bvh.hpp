// A BVH motion-capture file (HIERARCHY + MOTION) and its forward kinematics, in the
// file's own units and axes. Format facts: the BVH format as written by Biovision and
// read by bvh_eval.py (../shared/tools): channels compose in the listed order
// (R = R1 R2 R3, column vectors), "End Site" blocks become joints named "<parent>_End".
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

namespace proprio::drivers::fake {

enum class BvhChannel : std::uint8_t { x_position, y_position, z_position, x_rotation, y_rotation, z_rotation };

// How a joint's position channels combine with its OFFSET. Bandai files replace it,
// iClone roots add to it; `automatic` picks per joint as bvh_eval.py does.
enum class BvhPositionMode : std::uint8_t { automatic, replace, add };

struct BvhJoint {
  std::string name;
  int parent = -1;              // index into BvhClip::joints, -1 for the root
  glm::dvec3 offset{0.0};       // in the parent's frame, file units
  std::vector<BvhChannel> channels;
  std::size_t first_channel = 0;  // column of channels[0] in a motion row
  bool is_end_site = false;
};

struct BvhClip {
  std::vector<BvhJoint> joints;
  double frame_time_s = 0.0;
  std::size_t channel_count = 0;
  std::vector<double> motion;  // frames x channel_count, row-major

  [[nodiscard]] std::size_t frame_count() const noexcept {
    return channel_count == 0 ? 0 : motion.size() / channel_count;
  }
  [[nodiscard]] double fps() const noexcept { return frame_time_s > 0.0 ? 1.0 / frame_time_s : 0.0; }
  [[nodiscard]] std::span<const double> frame(std::size_t f) const noexcept {
    return {motion.data() + f * channel_count, channel_count};
  }
};

// nullopt and a one-line reason (with the line number where it helps) for bad input.
[[nodiscard]] std::optional<BvhClip> parse_bvh(std::string_view text, std::string& error);
[[nodiscard]] std::optional<BvhClip> load_bvh_file(const std::string& path, std::string& error);

// Resolves `automatic` per joint with position channels: a root, or a joint whose median
// position is nearer its OFFSET than zero, replaces; otherwise adds (bvh_eval.py's rule).
[[nodiscard]] std::vector<BvhPositionMode> resolve_position_modes(const BvhClip& clip,
                                                                  BvhPositionMode requested);

// World (file-frame) position and rotation of every joint at one frame. `modes` comes from
// resolve_position_modes; the output spans must have joints.size() elements.
void bvh_forward_kinematics(const BvhClip& clip, std::size_t frame, std::span<const BvhPositionMode> modes,
                            std::span<glm::dvec3> position, std::span<glm::dmat3> rotation) noexcept;

}  // namespace proprio::drivers::fake
