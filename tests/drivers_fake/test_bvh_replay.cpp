// BVH replay must give the body benchmark's exact device poses: for real clips, every
// frame's head and hand pose equals what `bvh_eval.py export` writes to .sparse.csv.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include <unistd.h>

#include "proprio/drivers/fake/bvh.hpp"
#include "proprio/drivers/fake/bvh_motion.hpp"
#include "proprio_test/temp_dir.hpp"
#include "shared_data.hpp"
#include "proprio_test/worst.hpp"

namespace fs = std::filesystem;
using namespace proprio::drivers::fake;

namespace {

struct Csv {
  std::map<std::string, std::string> meta;
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::vector<std::vector<std::string>> text;
  [[nodiscard]] std::size_t col(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
};

Csv read_csv(const fs::path& p) {
  Csv c;
  std::ifstream in(p);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (line[0] == '#') {
      const auto eq = line.find('=');
      if (eq != std::string::npos) c.meta[line.substr(2, eq - 2)] = line.substr(eq + 1);
      continue;
    }
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (c.header.empty()) {
      c.header = cells;
      continue;
    }
    std::vector<double> v;
    for (const auto& s : cells) v.push_back(std::strtod(s.c_str(), nullptr));
    c.rows.push_back(v);
    c.text.push_back(cells);
  }
  return c;
}

// Angle of a^-1 b from its vector part (precise for tiny angles, unlike acos of a dot).
double angle_deg(const glm::quat& a, const glm::quat& b) {
  const glm::dquat d = glm::conjugate(glm::dquat(glm::normalize(a))) * glm::dquat(glm::normalize(b));
  const double s = std::min(1.0, glm::length(glm::dvec3{d.x, d.y, d.z}));
  return 2.0 * std::asin(s) * 180.0 / 3.14159265358979323846;
}

class BvhReplayVsScorer : public ::testing::TestWithParam<const char*> {};

TEST_P(BvhReplayVsScorer, DevicePosesEqualBvhEvalExport) {
  const fs::path bvh = proprio::test::shared_dir() / "data/mocap" / GetParam();
  const fs::path tool = proprio::test::shared_dir() / "tools/bvh_eval.py";
  if (!fs::exists(bvh) || !fs::exists(tool))
    GTEST_SKIP() << "SKIPPED LOUDLY: shared mocap data or bvh_eval.py missing (" << bvh << ")";
  const std::string py = proprio::test::python_with_numpy();
  if (py.empty()) GTEST_SKIP() << "SKIPPED LOUDLY: no python3 with numpy (apt-get install -y python3-numpy)";

  const proprio::test::TempDir tmp("proprio-fake-bvh");
  const fs::path out = tmp.path();
  const fs::path prefix = out / fs::path(GetParam()).stem();
  const std::string cmd = py + " " + tool.string() + " export " + bvh.string() + " --out-prefix " +
                          prefix.string() + " >/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const Csv sparse = read_csv(prefix.string() + ".sparse.csv");
  const Csv gt = read_csv(prefix.string() + ".gt.csv");

  std::string error;
  const auto src = BvhMotionSource::load(bvh.string(), error);
  ASSERT_TRUE(src) << error;
  ASSERT_FALSE(sparse.rows.empty()) << "bvh_eval.py wrote no frames: the comparison would be empty";
  ASSERT_EQ(src->frame_count(), sparse.rows.size());
  EXPECT_NEAR(src->calibration().head_height_m, std::stod(sparse.meta.at("calib_head_height_m")), 1e-3);
  EXPECT_NEAR(src->calibration().arm_span_m, std::stod(sparse.meta.at("calib_arm_span_m")), 1e-3);

  const char* devices[3] = {"head", "lhand", "rhand"};
  double worst_mm = 0.0;
  double worst_deg = 0.0;
  std::size_t label_match = 0;
  const std::size_t state_col = gt.col("state");
  for (std::size_t f = 0; f < sparse.rows.size(); ++f) {
    BodyTruth t;
    ASSERT_TRUE(src->sample(src->frame_time_ns(f), t)) << "frame " << f;
    ASSERT_EQ(t.source_frame, static_cast<std::int64_t>(f));
    const proprio::Pose* poses[3] = {&t.T_world_head, &t.T_world_left, &t.T_world_right};
    for (int d = 0; d < 3; ++d) {
      const std::string p = devices[d];
      const auto& row = sparse.rows[f];
      const glm::vec3 pos{row[sparse.col(p + "_px")], row[sparse.col(p + "_py")], row[sparse.col(p + "_pz")]};
      const glm::quat q{static_cast<float>(row[sparse.col(p + "_qw")]), static_cast<float>(row[sparse.col(p + "_qx")]),
                        static_cast<float>(row[sparse.col(p + "_qy")]), static_cast<float>(row[sparse.col(p + "_qz")])};
      const double err_mm = 1000.0 * static_cast<double>(glm::length(poses[d]->position_m - pos));
      const double err_deg = angle_deg(poses[d]->orientation, q);
      worst_mm = proprio::test::WorseOf(worst_mm, err_mm);
      worst_deg = proprio::test::WorseOf(worst_deg, err_deg);
    }
    label_match += to_string(t.posture) == gt.text[f][state_col] ? 1 : 0;
  }
  RecordProperty("worst_mm", std::to_string(worst_mm));
  std::printf("%s: %zu frames, worst position %.4f mm, worst orientation %.4f deg, labels %zu/%zu\n", GetParam(),
              sparse.rows.size(), worst_mm, worst_deg, label_match, sparse.rows.size());
  EXPECT_LT(worst_mm, 1.0);
  EXPECT_LT(worst_deg, 0.5);
  EXPECT_EQ(label_match, sparse.rows.size()) << "ground-truth posture labels differ from bvh_eval.py";
}

INSTANTIATE_TEST_SUITE_P(RealClips, BvhReplayVsScorer,
                         ::testing::Values("dataset-2_walk_normal_001.bvh", "dataset-1_bow_normal_001.bvh",
                                           "cmu_002_04.bvh"));

TEST(BvhReplay, PrependsAStillCalibrationTposeOfTheSamePerson) {
  const fs::path bvh = proprio::test::shared_dir() / "data/mocap/dataset-1_respond_normal_001.bvh";
  if (!fs::exists(bvh)) GTEST_SKIP() << "SKIPPED LOUDLY: shared mocap data missing (" << bvh << ")";
  std::string error;
  const auto src = BvhMotionSource::load(bvh.string(), error);
  ASSERT_TRUE(src) << error;
  BodyTruth a, b;
  ASSERT_TRUE(src->sample(0, a));
  ASSERT_TRUE(src->sample(1'900'000'000, b));
  EXPECT_EQ(a.source_frame, -1);
  EXPECT_NEAR(a.T_world_head.position_m.y, src->calibration().head_height_m, 1e-4);
  EXPECT_NEAR(glm::length(a.T_world_right.position_m - a.T_world_left.position_m), src->calibration().arm_span_m, 1e-4);
  EXPECT_NEAR(a.T_world_left.position_m.y, a.T_world_right.position_m.y, 1e-6);  // arms level
  EXPECT_LT(a.T_world_left.position_m.x, a.T_world_right.position_m.x);          // left hand at -X
  EXPECT_EQ(a.T_world_head.position_m, b.T_world_head.position_m);                // still
  // After the prefix the clip starts at frame 0; past the end there is nothing.
  BodyTruth c;
  ASSERT_TRUE(src->sample(src->prefix_ns(), c));
  EXPECT_EQ(c.source_frame, 0);
  EXPECT_FALSE(src->sample(src->duration_ns() + 1, c));
  EXPECT_FALSE(src->sample(-1, c));
}

TEST(BvhParse, BadInputGivesOneClearLine) {
  std::string error;
  EXPECT_FALSE(parse_bvh("hello", error));
  EXPECT_NE(error.find("no MOTION"), std::string::npos) << error;
  EXPECT_FALSE(parse_bvh("HIERARCHY\nROOT a\n{\nOFFSET 0 0 x\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n", error));
  EXPECT_NE(error.find("not a number"), std::string::npos) << error;
  EXPECT_FALSE(parse_bvh("HIERARCHY\nROOT a\n{\nCHANNELS 1 Wrotation\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n0\n", error));
  EXPECT_NE(error.find("Wrotation"), std::string::npos) << error;
  EXPECT_FALSE(parse_bvh("HIERARCHY\nROOT a\n{\nCHANNELS 1 Xrotation\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n", error));
  EXPECT_NE(error.find("no motion frames"), std::string::npos) << error;
  EXPECT_FALSE(BvhMotionSource::load("/nonexistent.bvh", error));
  EXPECT_NE(error.find("cannot open"), std::string::npos) << error;
}

// A synthetic 2-joint chain: channel order is honoured and 'add' vs 'replace' differ.
TEST(BvhParse, ChannelOrderAndPositionModes) {
  const char* text =
      "HIERARCHY\nROOT r\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
      " JOINT c\n {\n  OFFSET 0 10 0\n  CHANNELS 3 Xposition Yposition Zposition\n  End Site\n  {\n   OFFSET 0 1 0\n  }\n }\n}\n"
      "MOTION\nFrames: 2\nFrame Time: 0.5\n"
      "1 2 3 90 90 0 0 10 0\n1 2 3 90 90 0 0 10 0\n";
  std::string error;
  const auto clip = parse_bvh(text, error);
  ASSERT_TRUE(clip) << error;
  ASSERT_EQ(clip->joints.size(), 3u);
  EXPECT_EQ(clip->joints[2].name, "c_End");
  EXPECT_DOUBLE_EQ(clip->fps(), 2.0);
  const auto modes = resolve_position_modes(*clip, BvhPositionMode::automatic);
  EXPECT_EQ(modes[1], BvhPositionMode::replace);  // channel values ~ OFFSET
  std::vector<glm::dvec3> p(3);
  std::vector<glm::dmat3> r(3);
  bvh_forward_kinematics(*clip, 0, modes, p, r);
  // R = Rz(90) Rx(90): local +Y -> Rx -> +Z -> Rz -> +Z; child at root + R*(0,10,0).
  EXPECT_NEAR(p[1].x, 1.0, 1e-9);
  EXPECT_NEAR(p[1].y, 2.0, 1e-9);
  EXPECT_NEAR(p[1].z, 13.0, 1e-9);
  const auto add = resolve_position_modes(*clip, BvhPositionMode::add);
  bvh_forward_kinematics(*clip, 0, add, p, r);
  EXPECT_NEAR(p[1].z, 23.0, 1e-9);  // offset + channels
}

}  // namespace

#include "proprio/drivers/fake/imu_synth.hpp"
#include "proprio/drivers/fake/sensor_model.hpp"

// A walk clip starts mid-stride: the move out of the T-pose must join it without a
// velocity step, so the synthesised HMD accelerometer stays far from its +-4 g range.
TEST(BvhReplay, JoinsAMovingClipWithoutAnAccelerationSpike) {
  const fs::path bvh = proprio::test::shared_dir() / "data/mocap/dataset-2_walk_normal_001.bvh";
  if (!fs::exists(bvh)) GTEST_SKIP() << "SKIPPED LOUDLY: shared mocap data missing (" << bvh << ")";
  std::string error;
  const auto src = BvhMotionSource::load(bvh.string(), error);
  ASSERT_TRUE(src) << error;
  const ImuModel m = index_hmd_model();
  float worst = 0.0f;
  for (std::int64_t t = 0; t < src->prefix_ns() + 2'000'000'000; t += 1'000'000) {
    SynthSample s;
    ImuSynthJob job;
    job.motion = src.get();
    job.part = BodyPart::head;
    job.model = &m;
    job.t_ns = t;
    job.out = &s;
    ASSERT_TRUE(job.Run());
    ASSERT_FALSE(s.clipped) << "at t=" << t;
    worst = proprio::test::WorseOf(worst, std::abs(glm::length(s.truth.acc_mps2) - kGravity_mps2));
  }
  std::printf("walk clip join: worst |acc| - g = %.2f m/s^2\n", static_cast<double>(worst));
  EXPECT_LT(worst, 15.0f);  // a brisk walk reaches ~+-5 m/s^2 vertically
}
