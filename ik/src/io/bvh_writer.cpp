#include "proprio/ik/io/bvh_writer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <glm/gtc/quaternion.hpp>
#include <glm/gtx/quaternion.hpp>
#include <glm/mat3x3.hpp>

namespace proprio::ik::io {
namespace {

constexpr double kRadToDeg = 57.295779513082320876;

// Children of every bone, from the parent table (at most three: hips and upperChest).
struct Children {
  std::array<std::array<int, 3>, kBoneCount> of{};
  std::array<int, kBoneCount> count{};
};

constexpr Children MakeChildren() {
  Children c{};
  for (std::size_t i = 1; i < kBoneCount; ++i) {
    const auto p = static_cast<std::size_t>(kBones[i].parent);
    c.of[p][static_cast<std::size_t>(c.count[p]++)] = static_cast<int>(i);
  }
  return c;
}
constexpr Children kChildren = MakeChildren();

// The pair of children whose difference fixes the twist where a bone has several children.
constexpr int kLeftOf(std::size_t bone) {
  return bone == index(Bone::hips) ? static_cast<int>(index(Bone::leftUpperLeg))
         : bone == index(Bone::upperChest) ? static_cast<int>(index(Bone::leftShoulder))
                                           : -1;
}
constexpr int kRightOf(std::size_t bone) {
  return bone == index(Bone::hips) ? static_cast<int>(index(Bone::rightUpperLeg))
         : bone == index(Bone::upperChest) ? static_cast<int>(index(Bone::rightShoulder))
                                           : -1;
}
constexpr int kPrimaryOf(std::size_t bone) {
  return bone == index(Bone::hips) ? static_cast<int>(index(Bone::spine))
         : bone == index(Bone::upperChest) ? static_cast<int>(index(Bone::neck))
                                           : (kChildren.count[bone] > 0 ? kChildren.of[bone][0] : -1);
}

glm::dvec3 D(const glm::vec3& v) { return glm::dvec3(v); }

// Rotation taking the orthonormal frame built from (a, b) onto the one built from (A, B).
bool Triad(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& A, const glm::dvec3& B, glm::dquat& out) {
  const glm::dvec3 ab = glm::cross(a, b), AB = glm::cross(A, B);
  if (glm::length(a) < 1e-9 || glm::length(A) < 1e-9 || glm::length(ab) < 1e-12 || glm::length(AB) < 1e-12) return false;
  const glm::dvec3 e1 = glm::normalize(a), e2 = glm::normalize(ab), e3 = glm::cross(e1, e2);
  const glm::dvec3 f1 = glm::normalize(A), f2 = glm::normalize(AB), f3 = glm::cross(f1, f2);
  const glm::dmat3 E(e1, e2, e3), F(f1, f2, f3);  // columns
  out = glm::normalize(glm::quat_cast(F * glm::transpose(E)));
  return true;
}

// M = Rz(z) Rx(x) Ry(y): the BVH "Zrotation Xrotation Yrotation" channels, in degrees.
void EulerZXY(const glm::dquat& q, double* zxy) {
  const glm::dmat3 m = glm::mat3_cast(q);  // m[col][row]
  const double sx = std::clamp(m[1][2], -1.0, 1.0);
  zxy[1] = std::asin(sx) * kRadToDeg;
  zxy[0] = std::atan2(-m[1][0], m[1][1]) * kRadToDeg;
  zxy[2] = std::atan2(-m[0][2], m[2][2]) * kRadToDeg;
}

void Indent(std::FILE* out, int depth) {
  for (int i = 0; i < depth; ++i) std::fputs("  ", out);
}

void WriteJoint(std::FILE* out, const std::array<glm::vec3, kBoneCount>& rest, std::size_t bone, int depth) {
  const int parent = kBones[bone].parent;
  const glm::vec3 offset = parent < 0 ? glm::vec3(0.0f) : rest[bone] - rest[static_cast<std::size_t>(parent)];
  Indent(out, depth);
  std::fprintf(out, "%s %.*s\n", parent < 0 ? "ROOT" : "JOINT", static_cast<int>(kBones[bone].name.size()),
               kBones[bone].name.data());
  Indent(out, depth);
  std::fputs("{\n", out);
  Indent(out, depth + 1);
  std::fprintf(out, "OFFSET %.6f %.6f %.6f\n", static_cast<double>(offset.x), static_cast<double>(offset.y),
               static_cast<double>(offset.z));
  Indent(out, depth + 1);
  std::fputs(parent < 0 ? "CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
                        : "CHANNELS 3 Zrotation Xrotation Yrotation\n",
             out);
  if (kChildren.count[bone] == 0) {
    // A short tip so importers can draw the last bone: up for the head, outwards for hands,
    // forwards for toes.
    glm::vec3 tip{0.0f, 0.1f, 0.0f};
    if (bone == index(Bone::leftHand)) tip = {-0.08f, 0.0f, 0.0f};
    if (bone == index(Bone::rightHand)) tip = {0.08f, 0.0f, 0.0f};
    if (bone == index(Bone::leftToes) || bone == index(Bone::rightToes)) tip = {0.0f, 0.0f, -0.05f};
    Indent(out, depth + 1);
    std::fputs("End Site\n", out);
    Indent(out, depth + 1);
    std::fputs("{\n", out);
    Indent(out, depth + 2);
    std::fprintf(out, "OFFSET %.6f %.6f %.6f\n", static_cast<double>(tip.x), static_cast<double>(tip.y),
                 static_cast<double>(tip.z));
    Indent(out, depth + 1);
    std::fputs("}\n", out);
  }
  for (int k = 0; k < kChildren.count[bone]; ++k) {
    WriteJoint(out, rest, static_cast<std::size_t>(kChildren.of[bone][static_cast<std::size_t>(k)]), depth + 1);
  }
  Indent(out, depth);
  std::fputs("}\n", out);
}

}  // namespace

long WriteBvhHeader(std::FILE* out, const std::array<glm::vec3, kBoneCount>& rest_model_m, double frame_time_s) {
  const long start = std::ftell(out);
  std::fputs("HIERARCHY\n", out);
  WriteJoint(out, rest_model_m, 0, 0);
  std::fputs("MOTION\nFrames: ", out);
  const long field = std::ftell(out);
  const auto blank = BvhFrameCountField(0);
  std::fwrite(blank.data(), 1, blank.size(), out);
  const auto time = BvhFrameTimeField(frame_time_s);
  std::fputs("\nFrame Time: ", out);
  std::fwrite(time.data(), 1, time.size(), out);
  std::fputc('\n', out);
  if (std::ferror(out) || start < 0 || field < 0) return -1;
  return field - start;
}

std::array<char, kBvhFrameCountWidth> BvhFrameCountField(std::uint64_t frames) noexcept {
  std::array<char, kBvhFrameCountWidth> field{};
  field.fill(' ');
  char digits[24];
  const int n = std::snprintf(digits, sizeof digits, "%llu", static_cast<unsigned long long>(frames));
  std::memcpy(field.data(), digits, std::min<std::size_t>(static_cast<std::size_t>(n), field.size()));
  return field;
}

std::array<char, kBvhFrameTimeWidth> BvhFrameTimeField(double frame_time_s) noexcept {
  std::array<char, kBvhFrameTimeWidth> field{};
  const double t = std::clamp(frame_time_s, 1e-9, 9.999999999);
  char text[32];
  std::snprintf(text, sizeof text, "%.9f", t);
  std::memcpy(field.data(), text, field.size());
  return field;
}

bool BvhFrameJob::Validate() const noexcept {
  return rest_model_m != nullptr && joints_world != nullptr && channels.size() >= kBvhChannelCount;
}

bool BvhFrameJob::Run() const noexcept {
  if (!Validate()) return false;
  const auto& rest = *rest_model_m;
  const auto& solved = *joints_world;
  std::array<glm::dquat, kBoneCount> world{};  // the rotations FK will use
  std::array<glm::dvec3, kBoneCount> fk{};      // FK positions with those rotations
  fk[0] = D(solved[0].position_m);
  for (std::size_t j = 0; j < kBoneCount; ++j) {
    if (kBones[j].parent >= 0) {
      const auto p = static_cast<std::size_t>(kBones[j].parent);
      fk[j] = fk[p] + world[p] * (D(rest[j]) - D(rest[p]));
    }
    const glm::dquat solved_q = glm::normalize(glm::dquat(solved[j].orientation));
    world[j] = solved_q;
    const int primary = kPrimaryOf(j);
    if (primary < 0) continue;  // a leaf keeps the solver's rotation
    const auto c = static_cast<std::size_t>(primary);
    const glm::dvec3 a = D(rest[c]) - D(rest[j]);
    const glm::dvec3 A = D(solved[c].position_m) - fk[j];
    glm::dquat fit;
    if (kLeftOf(j) >= 0) {
      const auto l = static_cast<std::size_t>(kLeftOf(j)), r = static_cast<std::size_t>(kRightOf(j));
      if (Triad(a, D(rest[l]) - D(rest[r]), A, D(solved[l].position_m) - D(solved[r].position_m), fit)) {
        world[j] = fit;
        continue;
      }
    }
    const glm::dvec3 from = solved_q * a;
    if (glm::length(from) > 1e-9 && glm::length(A) > 1e-9) {
      world[j] = glm::normalize(glm::rotation(glm::normalize(from), glm::normalize(A)) * solved_q);
    }
  }
  double* out = channels.data();
  out[0] = fk[0].x;
  out[1] = fk[0].y;
  out[2] = fk[0].z;
  EulerZXY(world[0], out + 3);
  for (std::size_t j = 1; j < kBoneCount; ++j) {
    const auto p = static_cast<std::size_t>(kBones[j].parent);
    EulerZXY(glm::inverse(world[p]) * world[j], out + 6 + 3 * (j - 1));
  }
  return true;
}

void WriteBvhFrame(std::FILE* out, std::span<const double> channels) {
  for (std::size_t i = 0; i < channels.size(); ++i) {
    std::fprintf(out, i == 0 ? "%.6f" : " %.6f", channels[i]);
  }
  std::fputc('\n', out);
}

}  // namespace proprio::ik::io
