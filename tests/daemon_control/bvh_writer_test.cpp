// ik::io BVH writer, read back with our BVH parser (drivers/fake/bvh.hpp): for a rigid
// skeleton (bones at their rest lengths, any rotations) forward kinematics of the file
// reproduces every joint within 1 mm; the hierarchy, channels and frame count are what
// Blender's importer reads.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <string>

#include <glm/gtc/quaternion.hpp>

#include "proprio/daemon/frame_builder.hpp"
#include "proprio/drivers/fake/bvh.hpp"
#include "proprio/ik/io/bvh_writer.hpp"
#include "proprio/ik/skeleton.hpp"
#include "proprio_test/worst.hpp"

namespace proprio {
namespace {

namespace fake = drivers::fake;
using ik::kBoneCount;

std::array<glm::vec3, kBoneCount> RestPositions(const ik::BodyDimensions& body) {
  const auto rest = daemon::rest_pose_model(body);
  std::array<glm::vec3, kBoneCount> out{};
  for (std::size_t i = 0; i < kBoneCount; ++i) out[i] = rest[i].position_m;
  return out;
}

// A random pose of the rigid model: random local rotations, FK from a random hips pose.
std::array<Pose, kBoneCount> RandomPose(const std::array<glm::vec3, kBoneCount>& rest, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::array<Pose, kBoneCount> world{};
  for (std::size_t j = 0; j < kBoneCount; ++j) {
    const glm::vec3 axis = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)) + glm::vec3(1e-3f));
    const glm::quat local = glm::angleAxis(1.2f * u(rng), axis);
    const int parent = ik::kBones[j].parent;
    if (parent < 0) {
      world[j] = Pose{{u(rng), 0.9f + 0.2f * u(rng), u(rng)}, local};
    } else {
      const Pose& p = world[static_cast<std::size_t>(parent)];
      world[j] = Pose{p.transform_point(rest[j] - rest[static_cast<std::size_t>(parent)]), p.orientation * local};
    }
  }
  return world;
}

std::string WriteFile(const std::array<glm::vec3, kBoneCount>& rest, const std::vector<std::array<Pose, kBoneCount>>& frames) {
  char path[] = "/tmp/proprio-bvh-XXXXXX";
  const int fd = ::mkstemp(path);
  std::FILE* out = ::fdopen(fd, "w");
  const long field = ik::io::WriteBvhHeader(out, rest, 1.0 / 90.0);
  EXPECT_GT(field, 0);
  std::array<double, ik::io::kBvhChannelCount> channels{};
  for (const auto& f : frames) {
    ik::io::BvhFrameJob job{&rest, &f, channels};
    EXPECT_TRUE(job.Validate());
    EXPECT_TRUE(job.Run());
    ik::io::WriteBvhFrame(out, channels);
  }
  std::fflush(out);
  const auto count = ik::io::BvhFrameCountField(frames.size());
  EXPECT_EQ(::pwrite(fd, count.data(), count.size(), field), static_cast<ssize_t>(count.size()));
  std::fclose(out);
  return path;
}

TEST(BvhWriter, RigidPosesComeBackWithinAMillimetre) {
  const auto rest = RestPositions(ik::MakeBodyDimensions(1.68f, 1.38f));
  std::mt19937 rng(11);
  std::vector<std::array<Pose, kBoneCount>> frames;
  for (int i = 0; i < 200; ++i) frames.push_back(RandomPose(rest, rng));
  const std::string path = WriteFile(rest, frames);
  std::string error;
  auto clip = fake::load_bvh_file(path, error);
  std::remove(path.c_str());
  ASSERT_TRUE(clip) << error;
  ASSERT_EQ(clip->frame_count(), frames.size());
  EXPECT_NEAR(clip->frame_time_s, 1.0 / 90.0, 1e-9);
  // 22 bones plus the End Sites of head, hands and toes, named as in VRM.
  ASSERT_EQ(clip->joints.size(), kBoneCount + 5);
  std::vector<std::size_t> index(kBoneCount);
  for (std::size_t b = 0; b < kBoneCount; ++b) {
    std::size_t found = clip->joints.size();
    for (std::size_t j = 0; j < clip->joints.size(); ++j) {
      if (clip->joints[j].name == ik::kBones[b].name) found = j;
    }
    ASSERT_LT(found, clip->joints.size()) << ik::kBones[b].name;
    index[b] = found;
    EXPECT_EQ(clip->joints[found].channels.size(), b == 0 ? 6u : 3u);
  }
  const auto modes = fake::resolve_position_modes(*clip, fake::BvhPositionMode::automatic);
  std::vector<glm::dvec3> p(clip->joints.size());
  std::vector<glm::dmat3> r(clip->joints.size());
  double worst_m = 0.0, worst_rot = 0.0;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    fake::bvh_forward_kinematics(*clip, f, modes, p, r);
    for (std::size_t b = 0; b < kBoneCount; ++b) {
      const double e_m = glm::length(p[index[b]] - glm::dvec3(frames[f][b].position_m));
      worst_m = proprio::test::WorseOf(worst_m, e_m);
      // Leaves and single-child bones keep the pose's own rotation (a rigid pose needs no fit).
      const glm::dmat3 want = glm::mat3_cast(glm::dquat(frames[f][b].orientation));
      for (int c = 0; c < 3; ++c) {
        const double e_rot = glm::length(r[index[b]][c] - want[c]);
        worst_rot = proprio::test::WorseOf(worst_rot, e_rot);
      }
    }
  }
  EXPECT_LT(worst_m, 0.001) << "worst joint position error " << worst_m << " m";
  EXPECT_LT(worst_rot, 1e-3) << "worst rotation column error " << worst_rot;
}

// A stretched bone (the solver pins a hand to its controller) is off by its stretch, along
// that bone only: the joints before it stay exact.
TEST(BvhWriter, AStretchedForearmMovesOnlyTheHand) {
  const auto rest = RestPositions(ik::BodyDimensions{});
  std::mt19937 rng(5);
  auto pose = RandomPose(rest, rng);
  const std::size_t hand = ik::index(ik::Bone::rightHand), elbow = ik::index(ik::Bone::rightLowerArm);
  const glm::vec3 dir = glm::normalize(pose[hand].position_m - pose[elbow].position_m);
  pose[hand].position_m += 0.03f * dir;  // 3 cm too long
  const std::string path = WriteFile(rest, {pose});
  std::string error;
  auto clip = fake::load_bvh_file(path, error);
  std::remove(path.c_str());
  ASSERT_TRUE(clip) << error;
  const auto modes = fake::resolve_position_modes(*clip, fake::BvhPositionMode::automatic);
  std::vector<glm::dvec3> p(clip->joints.size());
  std::vector<glm::dmat3> r(clip->joints.size());
  fake::bvh_forward_kinematics(*clip, 0, modes, p, r);
  for (std::size_t b = 0; b < kBoneCount; ++b) {
    std::size_t j = 0;
    while (clip->joints[j].name != ik::kBones[b].name) ++j;
    const double e = glm::length(p[j] - glm::dvec3(pose[b].position_m));
    EXPECT_NEAR(e, b == hand ? 0.03 : 0.0, 0.001) << ik::kBones[b].name;
  }
}

TEST(BvhWriter, FrameCountFieldIsFixedWidthAndJobValidates) {
  const auto field = ik::io::BvhFrameCountField(1234);
  EXPECT_EQ(std::string(field.data(), field.size()), "1234        ");
  std::array<double, 10> too_small{};
  const auto rest = RestPositions(ik::BodyDimensions{});
  std::array<Pose, kBoneCount> pose{};
  ik::io::BvhFrameJob job{&rest, &pose, too_small};
  EXPECT_FALSE(job.Validate());
  EXPECT_FALSE(job.Run());
}

}  // namespace
}  // namespace proprio
