// Does Blender really import what `proprio record --format bvh` writes? A deterministic replay
// of a shared clip is recorded as BVH through the real CLI and socket, then Blender (headless,
// factory settings, stock importer bpy.ops.import_anim.bvh) imports it and reports what it
// built (blender_import_bvh.py). Checked here: one armature, its bones exactly our 22 VRM bones
// with our parents, the frame count Blender read and animated, and every joint's world position
// at every animated frame against our BVH parser's forward kinematics of the same file and
// against the solved joints of the same replay recorded as joints-csv. Debian 12's blender 3.4.1
// refuses every BVH under Python 3.11 (its importer opens files with mode 'rU'); the script then
// retries with that no-op flag dropped, and says so in the output.
// SKIPPED, loudly, when blender is not installed (scripts/deps installs it) or ../shared is absent.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "daemon_process.hpp"
#include "proprio/drivers/fake/bvh.hpp"
#include "proprio/ik/bones.hpp"
#include "proprio_test/worst.hpp"

namespace proprio::test {
namespace {

using nlohmann::json;
namespace fake = drivers::fake;

std::string clip_path() { return mocap_clip("cmu_002_06"); }

// PROPRIO_BLENDER if set, else `blender` on PATH; empty when there is none.
std::string find_blender() {
  if (const char* env = std::getenv("PROPRIO_BLENDER"); env != nullptr && *env != '\0') return env;
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path != nullptr ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::string candidate = (dir.empty() ? "." : dir) + "/blender";
    struct stat st {};
    if (::stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) && (st.st_mode & S_IXUSR) != 0) return candidate;
  }
  return {};
}

// The 17 scored joints of a joints-csv recording, per row (after frame and time_s); a short
// row comes back empty, so the comparison fails instead of reading past it.
std::vector<std::vector<glm::dvec3>> read_solved_joints(const std::string& path) {
  std::vector<std::vector<glm::dvec3>> rows;
  std::istringstream in(read_file(path));
  std::string line, cell;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::istringstream cells(line);
    while (std::getline(cells, cell, ',')) v.push_back(std::strtod(cell.c_str(), nullptr));
    auto& row = rows.emplace_back();
    for (std::size_t k = 0; v.size() >= 2 + 3 * 17 && k < 17; ++k) {
      row.emplace_back(v[2 + 3 * k], v[3 + 3 * k], v[4 + 3 * k]);
    }
  }
  return rows;
}

// The importer's default axes (forward -Z, up Y) turn a BVH point (x, y, z) into Blender's
// (x, -z, y); this is the way back.
glm::dvec3 from_blender(const json& p) {
  return {p.at(0).get<double>(), p.at(2).get<double>(), -p.at(1).get<double>()};
}

class BlenderImport : public ::testing::Test {
 protected:
  void SetUp() override {
    blender_ = find_blender();
    if (blender_.empty()) {
      GTEST_SKIP() << "SKIPPED LOUDLY: blender is not installed (scripts/deps installs Debian's blender; "
                      "or set PROPRIO_BLENDER to a blender binary)";
    }
    if (!exists(clip_path())) GTEST_SKIP() << "SKIPPED LOUDLY: " << clip_path() << " is absent (../shared/data)";
  }
  // A deterministic replay of the clip, recorded by `proprio record`; returns the CLI's output.
  static std::string record(Daemon& d, const std::string& out, const std::string& format) {
    EXPECT_TRUE(d.start({"--fake-replay", clip_path(), "--deterministic", "--seed", "7"})) << d.log();
    std::string output;
    EXPECT_EQ(d.proprio("record --out '" + out + "' --format " + format, output), 0) << output << d.log();
    EXPECT_EQ(d.wait_exit(120.0), 0) << d.log();  // the clip ended: propriod exits by itself
    return output;
  }
  std::string blender_;
};

TEST_F(BlenderImport, RecordedBvhImportsAsOurSkeletonWithOurJointPositions) {
  Daemon bvh_run, csv_run;
  const std::string bvh = bvh_run.dir() + "/rec.bvh", csv = csv_run.dir() + "/rec.csv";
  const std::string cli = record(bvh_run, bvh, "bvh");
  record(csv_run, csv, "joints-csv");
  unsigned long long recorded = 0;
  ASSERT_NE(cli.find("recorded "), std::string::npos) << cli;
  ASSERT_EQ(std::sscanf(cli.substr(cli.find("recorded ")).c_str(), "recorded %llu frames", &recorded), 1) << cli;
  EXPECT_NE(cli.find("(0 dropped)"), std::string::npos) << cli;
  std::string error;
  const auto source = fake::load_bvh_file(clip_path(), error);
  ASSERT_TRUE(source) << error;
  ASSERT_EQ(recorded, source->frame_count()) << cli;  // a deterministic replay keeps every clip frame

  const std::string report = bvh_run.dir() + "/blender.json";
  std::string output;
  const int rc = run_command("'" + blender_ + "' -b --factory-startup --python-exit-code 3 --python '" +
                                 std::string(PROPRIO_SOURCE_DIR) + "/tests/interop/blender_import_bvh.py' -- '" + bvh +
                                 "' '" + report + "'",
                             output);
  std::printf("%s", output.c_str());  // Blender's version line and its importer's messages
  ASSERT_EQ(rc, 0) << "blender exit status";
  const json b = json::parse(read_file(report));
  std::printf("Blender %s imported %llu recorded frames\n", b.at("blender_version").get<std::string>().c_str(),
              recorded);
  if (b.at("rU_shim").get<bool>()) {
    std::printf("NOTE: this Blender's stock BVH importer refuses every file under Python %s (\"ValueError: invalid "
                "mode: 'rU'\"); imported with 'U' dropped from open()'s mode, nothing else changed\n",
                b.at("python_version").get<std::string>().c_str());
  }
  EXPECT_EQ(b.at("operator_result"), json::array({"FINISHED"}));
  // Nothing we wrote looked like a zero-length bone to Blender (it would move that bone's tail).
  EXPECT_EQ(output.find("zero length"), std::string::npos);

  // Frames. Blender's parser reads the header's padded "Frames:" field and every motion row.
  EXPECT_EQ(b.at("header_frames").get<unsigned long long>(), recorded);
  EXPECT_EQ(b.at("motion_rows").get<unsigned long long>(), recorded);
  EXPECT_NEAR(b.at("frame_time_s").get<double>(), 1.0 / 60.0, 1e-6);  // the clip's own rate
  // One keyframe per recorded frame on every curve: Blender frame f (from 1) is recorded frame
  // f - 1. With update_scene_duration the scene is extended to cover them (3.4 sets
  // frame_end = frame_start + Frames, one past the last key).
  EXPECT_EQ(b.at("keyframes_per_curve"), json::array({recorded}));
  EXPECT_EQ(b.at("action_frame_range"), json::array({1.0, static_cast<double>(recorded)}));
  EXPECT_GE(b.at("scene_frame_end").get<unsigned long long>(), recorded);
  EXPECT_LE(b.at("scene_frame_end").get<unsigned long long>(), recorded + 1);

  // The skeleton: one armature named after the file, exactly our bones, our parents.
  ASSERT_EQ(b.at("armatures"), json::array({"rec"}));
  EXPECT_EQ(b.at("objects"), json::array({"rec"}));
  ASSERT_EQ(b.at("bones").size(), ik::kBoneCount);
  for (std::size_t i = 0; i < ik::kBoneCount; ++i) {
    const json& bone = b.at("bones")[i];
    EXPECT_EQ(bone.at("name"), std::string(ik::kBones[i].name));
    const int parent = ik::kBones[i].parent;
    if (parent < 0) {
      EXPECT_TRUE(bone.at("parent").is_null()) << bone;
    } else {
      EXPECT_EQ(bone.at("parent"), std::string(ik::kBones[static_cast<std::size_t>(parent)].name)) << bone;
    }
  }
  // 3 location + 22 x 3 rotation curves: every channel we wrote is animated.
  EXPECT_EQ(b.at("curves").get<std::size_t>(), 3 + 3 * ik::kBoneCount);

  // Positions, every animated frame. Reference 1: our parser's FK of the same file.
  const auto clip = fake::load_bvh_file(bvh, error);
  ASSERT_TRUE(clip) << error;
  ASSERT_EQ(clip->frame_count(), recorded);
  const auto modes = fake::resolve_position_modes(*clip, fake::BvhPositionMode::automatic);
  std::vector<glm::dvec3> p(clip->joints.size());
  std::vector<glm::dmat3> r(clip->joints.size());
  auto joint = [&](const std::string& name) {
    for (std::size_t j = 0; j < clip->joints.size(); ++j) {
      if (clip->joints[j].name == name) return j;
    }
    ADD_FAILURE() << "no joint " << name << " in our parse";
    return std::size_t{0};
  };
  // Reference 2: the solved joints of the same deterministic replay (the 17 scored joints).
  const char* scored[17] = {"hips",          "spine",        "chest",        "neck",          "head",
                            "leftUpperArm",  "leftLowerArm", "leftHand",     "rightUpperArm", "rightLowerArm",
                            "rightHand",     "leftUpperLeg", "leftLowerLeg", "leftFoot",      "rightUpperLeg",
                            "rightLowerLeg", "rightFoot"};
  const auto solved = read_solved_joints(csv);
  ASSERT_EQ(solved.size(), recorded);

  const json& frames = b.at("frames");
  ASSERT_EQ(frames.size(), recorded);
  double parser_worst_m = 0.0, torso_worst_m = 0.0, scored_sum_m = 0.0, head_over_hips_sum_m = 0.0;
  std::size_t ends = 0;
  for (const json& frame : frames) {
    const auto blender_frame = frame.at("frame").get<std::size_t>();
    ASSERT_GE(blender_frame, 1u);
    const std::size_t f = blender_frame - 1;  // the recorded frame
    ASSERT_LT(f, recorded);
    fake::bvh_forward_kinematics(*clip, f, modes, p, r);
    for (const auto& bone : ik::kBones) {
      const std::string name(bone.name);
      const glm::dvec3 head = from_blender(frame.at("heads").at(name));
      parser_worst_m = proprio::test::WorseOf(parser_worst_m, glm::length(head - p[joint(name)]));
      if (frame.at("tails").contains(name)) {  // a leaf: its tail is the End Site
        const glm::dvec3 end = from_blender(frame.at("tails").at(name));
        parser_worst_m = proprio::test::WorseOf(parser_worst_m, glm::length(end - p[joint(name + "_End")]));
        ++ends;
      }
    }
    // Upright in Blender (+Z up): the head is above the hips.
    const json& heads = frame.at("heads");
    head_over_hips_sum_m += heads.at("head").at(2).get<double>() - heads.at("hips").at(2).get<double>();
    ASSERT_EQ(solved[f].size(), 17u) << "joints-csv row " << f;
    for (std::size_t k = 0; k < 17; ++k) {
      const double e = glm::length(from_blender(frame.at("heads").at(scored[k])) - solved[f][k]);
      if (k < 5) torso_worst_m = proprio::test::WorseOf(torso_worst_m, e);
      scored_sum_m += e;
    }
  }
  EXPECT_EQ(ends, 5 * frames.size());  // head, both hands, both toes
  const double scored_mean_mm = 1000.0 * scored_sum_m / (17.0 * static_cast<double>(frames.size()));
  const double head_over_hips_mean_m = head_over_hips_sum_m / static_cast<double>(frames.size());
  std::printf(
      "Blender vs our BVH parser (22 joints + 5 End Sites, %zu frames): worst %.4f mm\n"
      "Blender vs solved joints (joints-csv): hips..head worst %.3f mm, 17 scored joints mean %.2f mm\n"
      "head above hips along Blender +Z: %.3f m on average\n",
      frames.size(), 1000.0 * parser_worst_m, 1000.0 * torso_worst_m, scored_mean_mm, head_over_hips_mean_m);
  // Same file, same numbers: Blender evaluates in float32, positions up to a few metres from
  // the origin through up to 8 bones, so a few micrometres of rounding; 0.1 mm is far above
  // that and far below what any different convention (Euler order, axes, offsets) would give.
  EXPECT_LT(parser_worst_m, 1e-4);
  // Against the solver: hips to head are rigid, so exact up to the CSV's 1 um rounding (1 mm,
  // the writer's contract); limbs carry the solver's bone stretch that fixed BVH offsets cannot
  // follow, so only their mean is bounded (as in tests/daemon_control record_test).
  EXPECT_LT(torso_worst_m, 0.001);
  EXPECT_LT(scored_mean_mm, 15.0);
  // The clip's person mostly stands (hips to head is about 0.6 m upright; bending lowers it).
  EXPECT_GT(head_over_hips_mean_m, 0.3);
}

}  // namespace
}  // namespace proprio::test
