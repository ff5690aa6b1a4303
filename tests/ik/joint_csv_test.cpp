// The bvh_eval joint CSV reader behind `proprio solve --oracle-gt`: values by frame number,
// and a one-line error naming the file and line for each kind of malformed input.
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "proprio/ik/io/joint_csv.hpp"
#include "proprio_test/temp_dir.hpp"

namespace proprio::ik::io {
namespace {

TEST(JointCsv, ReadsJointsByFrameNumber) {
  proprio::test::TempDir dir;
  const std::string path = dir.write("gt.csv",
                                 "# format=bvh_eval joints v1\n"
                                 "frame,time_s,pelvis_x,pelvis_y,pelvis_z,l_ankle_x,l_ankle_y,l_ankle_z,state\n"
                                 "3,0.05,0.1,1.0,-0.2,-0.1,0.07,0.05,stand\n"
                                 "4,0.0667,0.11,0.99,-0.21,-0.1,0.08,0.04,step\n");
  std::map<int, JointFrame> frames;
  std::string error;
  ASSERT_TRUE(ReadJointCsv(path, frames, error)) << error;
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_FLOAT_EQ(frames.at(4).joint_m.at("pelvis").y, 0.99f);
  EXPECT_FLOAT_EQ(frames.at(3).joint_m.at("l_ankle").z, 0.05f);
  EXPECT_EQ(frames.at(3).joint_m.count("state"), 0u);
}

TEST(JointCsv, MalformedInputIsOneLineThatSaysWhere) {
  proprio::test::TempDir dir;
  struct Case {
    const char* text;
    const char* says;
  } cases[] = {
      {"time_s,pelvis_x,pelvis_y,pelvis_z\n0,1,2,3\n", "no 'frame' column"},
      {"frame,pelvis_x,pelvis_z\n0,1,3\n", "needs _x, _y, _z"},
      {"frame,pelvis_x,pelvis_y,pelvis_z\n0,1,2\n", ":2: expected 4 cells, found 3"},
      {"frame,pelvis_x,pelvis_y,pelvis_z\n0,1,up,3\n", ":2: 'pelvis_y' is not a number"},
      {"frame,pelvis_x,pelvis_y,pelvis_z\n", "no frames"},
      {"frame,state\n0,stand\n", "no <joint>_x/_y/_z columns"},
  };
  for (const Case& c : cases) {
    const std::string path = dir.write("bad.csv", c.text);
    std::map<int, JointFrame> frames;
    std::string error;
    EXPECT_FALSE(ReadJointCsv(path, frames, error)) << c.text;
    EXPECT_NE(error.find(c.says), std::string::npos) << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  }
  std::map<int, JointFrame> frames;
  std::string error;
  EXPECT_FALSE(ReadJointCsv(dir.file("missing.csv"), frames, error));
  EXPECT_NE(error.find("cannot open"), std::string::npos);
}

}  // namespace
}  // namespace proprio::ik::io
