// The solved 22-bone skeleton as a BVH file (Biovision hierarchy + motion) that Blender's
// importer and bvh_eval.py read. Units are metres, axes the world's (+Y up, -Z forward).
//
// HIERARCHY: ROOT hips (OFFSET 0 0 0, Xposition Yposition Zposition Zrotation Xrotation
// Yrotation), every other VRM bone a JOINT with Zrotation Xrotation Yrotation and its OFFSET
// from the T-pose rest model (rest orientation identity, as in the shm topology); leaves end in
// an End Site. Channels compose in the listed order, R = Rz Rx Ry, degrees.
//
// BvhFrameJob turns one solved frame into channel values. The offsets are fixed, so it picks
// every rotation such that forward kinematics from the hips points each bone exactly at the
// solved child joint (two-vector fit where a joint has several children): positions are
// reproduced exactly wherever the solved bone has its rest length; a stretched bone (the
// solver pins hands to the controllers) is off by its stretch, and only along that bone.
#pragma once

#include <array>
#include <cstdint>
#include <cstdio>
#include <span>

#include <glm/vec3.hpp>

#include "proprio/core/pose.hpp"
#include "proprio/ik/bones.hpp"

namespace proprio::ik::io {

inline constexpr std::size_t kBvhChannelCount = 6 + 3 * (kBoneCount - 1);
// Width of the frame-count field written by WriteBvhHeader (filled in later with pwrite).
inline constexpr std::size_t kBvhFrameCountWidth = 12;

// The frame time (seconds, "%.9f", below 10 s) is a fixed-width field too, this many bytes
// after the start of the frame-count field, so a recorder can write the measured one at the end.
inline constexpr std::size_t kBvhFrameTimeOffset = kBvhFrameCountWidth + 13;  // "\nFrame Time: "
inline constexpr std::size_t kBvhFrameTimeWidth = 11;

// Writes HIERARCHY and the MOTION preamble with a blank frame-count field. Returns the byte
// offset of that field from the start of what this call wrote (-1 on a write error).
long WriteBvhHeader(std::FILE* out, const std::array<glm::vec3, kBoneCount>& rest_model_m, double frame_time_s);

// The frame-count field: the number left-aligned, padded with spaces to kBvhFrameCountWidth.
[[nodiscard]] std::array<char, kBvhFrameCountWidth> BvhFrameCountField(std::uint64_t frames) noexcept;
// The frame-time field ("%.9f", clamped to 0 < t < 10 s).
[[nodiscard]] std::array<char, kBvhFrameTimeWidth> BvhFrameTimeField(double frame_time_s) noexcept;

struct BvhFrameJob {
  // Inputs.
  const std::array<glm::vec3, kBoneCount>* rest_model_m = nullptr;  // the header's rest pose
  const std::array<Pose, kBoneCount>* joints_world = nullptr;       // solved bones (world)
  // Output: kBvhChannelCount values in HIERARCHY order (root position m, then degrees).
  std::span<double> channels;

  [[nodiscard]] bool Validate() const noexcept;
  bool Run() const noexcept;  // false when Validate() fails; no allocation
};

// One MOTION row (space-separated, newline-terminated).
void WriteBvhFrame(std::FILE* out, std::span<const double> channels);

}  // namespace proprio::ik::io
