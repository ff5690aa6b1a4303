// `proprio record` against a real propriod: the file is opened by the CLI and passed over
// the socket; joints-csv during a deterministic replay has one row per clip frame (the same
// bytes as `propriod --record`), BVH parses with our parser and reproduces the solved
// joints, real-time recordings end after --seconds or Ctrl-C, and bad requests get one line.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <grp.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <thread>

#include "daemon_process.hpp"
#include "proprio/daemon/control.hpp"
#include "proprio/drivers/fake/bvh.hpp"
#include "proprio_test/ring.hpp"
#include "proprio_test/worst.hpp"

namespace proprio::test {
namespace {

using nlohmann::json;
namespace fake = drivers::fake;

std::string clip_path() { return mocap_clip("cmu_002_06"); }

std::vector<std::vector<double>> read_csv_rows(const std::string& path) {
  std::vector<std::vector<double>> rows;
  std::istringstream in(read_file(path));
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::istringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) row.push_back(std::strtod(cell.c_str(), nullptr));
    rows.push_back(std::move(row));
  }
  return rows;
}

// `proprio record ARGS` in the background, its output to `log`.
pid_t start_record(const Daemon& d, const std::vector<std::string>& args, const std::string& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
    std::vector<std::string> a{std::string(PROPRIO_BIN_DIR) + "/proprio", "record", "--socket", d.socket()};
    a.insert(a.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& s : a) argv.push_back(s.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

int wait_pid(pid_t pid, double seconds) {
  int code = -2;
  const bool ended = wait_until([&] {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) != pid) return false;
    code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return true;
  }, seconds, 10);
  if (!ended) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
  }
  return code;
}

// Lines after the BVH header's "Frame Time:" line: the frames the writer thread has written.
std::size_t bvh_frames_written(const std::string& path) {
  const std::string text = read_file(path);
  const std::size_t at = text.find("Frame Time:");
  if (at == std::string::npos) return 0;
  std::size_t lines = 0;
  for (std::size_t i = text.find('\n', at); i != std::string::npos; i = text.find('\n', i + 1)) ++lines;
  return lines > 0 ? lines - 1 : 0;  // the last one may be partial
}

class RecordReplay : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!exists(clip_path())) GTEST_SKIP() << "SKIPPED LOUDLY: " << clip_path() << " is absent (../shared/data)";
    std::string error;
    auto clip = fake::load_bvh_file(clip_path(), error);
    ASSERT_TRUE(clip) << error;
    clip_frames_ = clip->frame_count();
  }
  // A deterministic replay recorded by `proprio record`; returns the CLI's output.
  std::string record(Daemon& d, const std::string& out, const std::string& format) {
    EXPECT_TRUE(d.start({"--fake-replay", clip_path(), "--deterministic", "--seed", "7"})) << d.log();
    std::string output;
    EXPECT_EQ(d.proprio("record --out '" + out + "' --format " + format, output), 0) << output << d.log();
    EXPECT_EQ(d.wait_exit(120.0), 0) << d.log();  // the clip ended: propriod exits by itself
    return output;
  }
  std::size_t clip_frames_ = 0;
};

TEST_F(RecordReplay, JointsCsvHasOneRowPerClipFrameLikePropriodRecord) {
  Daemon d;
  const std::string out = d.dir() + "/rec.csv";
  const std::string cli = record(d, out, "joints-csv");
  EXPECT_NE(cli.find("recorded " + std::to_string(clip_frames_) + " frames (0 dropped) to " + out), std::string::npos)
      << cli;
  const auto rows = read_csv_rows(out);
  ASSERT_EQ(rows.size(), clip_frames_);
  for (std::size_t i = 0; i < rows.size(); ++i) ASSERT_EQ(rows[i][0], static_cast<double>(i)) << "row " << i;
  EXPECT_NE(d.log().find("waiting up to 10 s for `proprio record` before the replay starts"), std::string::npos);

  // The in-process recorder of the same replay writes the same bytes.
  const std::string reference = d.dir() + "/ref.csv";
  std::string output;
  ASSERT_EQ(run_command(std::string(PROPRIO_BIN_DIR) + "/propriod --fake-replay '" + clip_path() +
                    "' --deterministic --seed 7 --shm '" + d.shm() + "-ref' --control-socket '" + d.dir() +
                    "/ref.sock' --record '" + reference + "'",
                output),
            0) << output;
  EXPECT_EQ(read_file(reference), read_file(out));
}

TEST_F(RecordReplay, BvhParsesAndItsForwardKinematicsMatchesTheSolvedJoints) {
  Daemon bvh_run, csv_run;
  const std::string bvh = bvh_run.dir() + "/rec.bvh", csv = csv_run.dir() + "/rec.csv";
  record(bvh_run, bvh, "bvh");
  record(csv_run, csv, "joints-csv");
  std::string error;
  auto clip = fake::load_bvh_file(bvh, error);
  ASSERT_TRUE(clip) << error;
  ASSERT_EQ(clip->frame_count(), clip_frames_);
  EXPECT_NE(read_file(bvh).find("Frames: " + std::to_string(clip_frames_) + " "), std::string::npos);
  ASSERT_EQ(clip->joints[0].name, "hips");
  EXPECT_EQ(clip->joints[0].channels.size(), 6u);
  EXPECT_EQ(clip->joints[1].channels.size(), 3u);
  EXPECT_NEAR(clip->frame_time_s, 1.0 / 60.0, 1e-6);  // the clip's own rate

  // The 17 scored joints, in the CSV's column order, by VRM name.
  const char* names[17] = {"hips",          "spine",        "chest",        "neck",          "head",
                           "leftUpperArm",  "leftLowerArm", "leftHand",     "rightUpperArm", "rightLowerArm",
                           "rightHand",     "leftUpperLeg", "leftLowerLeg", "leftFoot",      "rightUpperLeg",
                           "rightLowerLeg", "rightFoot"};
  std::vector<std::size_t> index;
  for (const char* n : names) {
    for (std::size_t j = 0; j < clip->joints.size(); ++j) {
      if (clip->joints[j].name == n) index.push_back(j);
    }
  }
  ASSERT_EQ(index.size(), 17u);
  const auto rows = read_csv_rows(csv);
  ASSERT_EQ(rows.size(), clip_frames_);
  const auto modes = fake::resolve_position_modes(*clip, fake::BvhPositionMode::automatic);
  std::vector<glm::dvec3> p(clip->joints.size());
  std::vector<glm::dmat3> r(clip->joints.size());
  double torso_worst = 0.0, sum = 0.0;
  for (std::size_t f = 0; f < rows.size(); ++f) {
    fake::bvh_forward_kinematics(*clip, f, modes, p, r);
    for (std::size_t k = 0; k < 17; ++k) {
      const glm::dvec3 solved(rows[f][2 + 3 * k], rows[f][3 + 3 * k], rows[f][4 + 3 * k]);
      const double e = glm::length(p[index[k]] - solved);
      if (k < 5) torso_worst = std::max(torso_worst, e);
      sum += e;
    }
  }
  const double mean_mm = 1000.0 * sum / (17.0 * static_cast<double>(rows.size()));
  std::printf("BVH forward kinematics vs solved joints: hips..head worst %.3f mm, all 17 joints mean %.2f mm\n",
              1000.0 * torso_worst, mean_mm);
  // Hips to head: rigid in the solver, so exact (1 mm, the CSV's own rounding is 1 um).
  EXPECT_LT(torso_worst, 0.001);
  // Limbs: the solver stretches bones (hands pinned to the controllers, pelvis tilt apart from
  // the spine); fixed BVH offsets cannot follow, so only the mean is bounded.
  EXPECT_LT(mean_mm, 15.0);

  // bvh_eval.py reads it too (joint names map, units metres, Y up).
  if (exists(shared_dir() + "/tools/bvh_eval.py")) {
    std::string info;
    ASSERT_EQ(run_command("/usr/bin/python3 " + shared_dir() + "/tools/bvh_eval.py info '" + bvh + "'", info), 0) << info;
    EXPECT_NE(info.find("frames: " + std::to_string(clip_frames_)), std::string::npos) << info;
    EXPECT_NE(info.find("units: m (1.00000 m/unit)  up axis in file: y"), std::string::npos) << info;
  } else {
    std::printf("*** %s/tools/bvh_eval.py is absent: the bvh_eval.py check was NOT run ***\n", shared_dir().c_str());
  }
}

TEST_F(RecordReplay, WithoutARecorderTheReplayStartsAfterTheWaitOrAtOnce) {
  Daemon waited;
  ASSERT_TRUE(waited.start({"--fake-replay", clip_path(), "--deterministic", "--wait-recorder", "1"})) << waited.log();
  EXPECT_EQ(waited.wait_exit(120.0), 0) << waited.log();
  EXPECT_NE(waited.log().find("propriod: no recorder attached; replaying anyway"), std::string::npos) << waited.log();
  Daemon at_once;
  // A short clip with no wait may be finished before start() sees the control socket answer.
  (void)at_once.start({"--fake-replay", clip_path(), "--deterministic", "--no-wait"}, 60.0);
  EXPECT_EQ(at_once.wait_exit(120.0), 0) << at_once.log();
  EXPECT_NE(at_once.log().find("propriod: stopped after"), std::string::npos) << at_once.log();
  EXPECT_EQ(at_once.log().find("waiting up to"), std::string::npos) << at_once.log();
}

// Before the first tracked pose a device's yaw is the IMU's own (90 deg off for the fake
// devices); the body must restart from the tracked yaw, not keep the IMU's for many seconds
// (it did: the idle person's hips stayed 50 -> 24 deg off for 12 s).
TEST(RecordRealTime, TheBodyFacesTheIdlePersonFromTheFirstTrackedPose) {
  Daemon d;
  ASSERT_TRUE(d.start({"--fake=idle"})) << d.log();
  const std::string out = d.dir() + "/idle.csv";
  std::string cli;
  ASSERT_EQ(d.proprio("record --out '" + out + "' --format joints-csv --seconds 2", cli), 0) << cli << d.log();
  std::istringstream header_line(read_file(out).substr(0, read_file(out).find('\n')));
  int heading_col = -1, col = 0;
  for (std::string cell; std::getline(header_line, cell, ','); ++col) {
    if (cell == "heading_deg") heading_col = col;
  }
  ASSERT_GE(heading_col, 0) << "no heading_deg column in " << out;
  const auto rows = read_csv_rows(out);
  ASSERT_GT(rows.size(), 100u);
  // The idle person faces -Z and glances at most 8 deg aside; the hips take part of a glance.
  double worst_deg = 0.0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];
    ASSERT_GT(r.size(), static_cast<std::size_t>(heading_col)) << "row " << i << " has no heading cell";
    const double heading = r[static_cast<std::size_t>(heading_col)];
    worst_deg = proprio::test::WorseOf(worst_deg, std::fabs(heading));
  }
  EXPECT_LT(worst_deg, 8.0) << "the pelvis heading strays from the person's facing";
}

// --record is for replays (motion time, no deadline); with live devices it is refused with
// the command that records them, instead of writing a file with a header and no rows.
TEST(RecordRealTime, PropriodRecordWithLiveDevicesIsRefusedWithTheWayToDoIt) {
  Daemon d;
  std::string out;
  const int rc = run_command(std::string(PROPRIO_BIN_DIR) + "/propriod --fake=idle --seconds 1 --shm proprio-test-rec-" +
                                 std::to_string(::getpid()) + " --control-socket '" + d.dir() + "/ctl' --record '" +
                                 d.dir() + "/live.csv'",
                             out);
  EXPECT_NE(rc, 0) << out;
  EXPECT_NE(out.find("--record writes the frames of a replayed clip (--fake-replay); with live devices use "
                     "`proprio record --out FILE`"),
            std::string::npos)
      << out;
}

TEST(RecordRealTime, SecondsEndTheRecordingWithEveryFrameCounted) {
  Daemon d;
  ASSERT_TRUE(d.start({"--fake=idle"})) << d.log();
  const std::string out = d.dir() + "/one-second.csv";
  std::string cli;
  ASSERT_EQ(d.proprio("record --out '" + out + "' --seconds 1", cli), 0) << cli << d.log();
  const auto rows = read_csv_rows(out);
  unsigned long long frames = 0, dropped = 0;
  ASSERT_EQ(std::sscanf(cli.substr(cli.find("recorded ")).c_str(), "recorded %llu frames (%llu dropped)", &frames,
                        &dropped), 2) << cli;
  EXPECT_EQ(rows.size(), frames) << "every frame the reply counts is in the file";
  ASSERT_GT(rows.size(), 1u);
  // Rows are numbered from 0, their times start at 0, strictly increase and stay inside the
  // second (the first frame at or past it ends the recording, and is not written).
  EXPECT_EQ(rows.front()[1], 0.0);
  for (std::size_t i = 0; i < rows.size(); ++i) ASSERT_EQ(rows[i][0], static_cast<double>(i));
  for (std::size_t i = 1; i < rows.size(); ++i) ASSERT_GT(rows[i][1], rows[i - 1][1]) << "row " << i;
  EXPECT_LT(rows.back()[1], 1.0);
  // The solver's 500 Hz grid bounds how many frames a second can hold, however late the
  // machine ran it (no lower bound: how fast is bench/'s business).
  EXPECT_LE(frames, proprio::test::grid_max_frames(500.0, 1.0));
  EXPECT_EQ(d.stop(), 0);
}

TEST(RecordRealTime, CtrlCStopsAndTheBvhIsComplete) {
  Daemon d;
  ASSERT_TRUE(d.start({"--fake=wave"})) << d.log();
  const std::string out = d.dir() + "/wave.bvh", log = d.dir() + "/record.log";
  const pid_t cli = start_record(d, {"--out", out}, log);
  // Interrupt once the writer has put some frames in the file, not after a fixed time.
  EXPECT_TRUE(wait_until([&] { return bvh_frames_written(out) > 100; }, 60.0, 10)) << read_file(log) << d.log();
  ::kill(cli, SIGINT);
  ASSERT_EQ(wait_pid(cli, 20.0), 0) << read_file(log);
  const std::string said = read_file(log);
  unsigned long long frames = 0, dropped = 0;
  ASSERT_NE(said.find("recorded "), std::string::npos) << said;
  ASSERT_EQ(std::sscanf(said.substr(said.find("recorded ")).c_str(), "recorded %llu frames (%llu dropped)", &frames,
                        &dropped), 2) << said;
  EXPECT_GT(frames, 100u);
  std::string error;
  auto clip = fake::load_bvh_file(out, error);
  ASSERT_TRUE(clip) << error;
  EXPECT_EQ(clip->frame_count(), frames);
  EXPECT_NE(read_file(out).find("Frames: " + std::to_string(frames) + " "), std::string::npos);
  // The measured mean period of the solver's ticks: never shorter than the 500 Hz grid allows
  // (a busy machine only ticks later), and a period, not a clip's 1/60 or 1/90 s.
  // n frames span n - 1 periods, and the grid fits at most span * 500 + 16 frames in a span.
  const double n = static_cast<double>(frames);
  const double slack = static_cast<double>(proprio::test::grid_max_frames(500.0, 0.0));
  EXPECT_GE(clip->frame_time_s, (n - slack) / (500.0 * (n - 1.0)) - 1e-6);  // the field's rounding
  EXPECT_LT(clip->frame_time_s, 0.01);
  EXPECT_EQ(d.stop(), 0);
}

TEST(RecordErrors, EachBadRequestGetsOneLineAndLosesNothing) {
  Daemon d;
  ASSERT_TRUE(d.start({"--fake=idle"})) << d.log();
  // No descriptor with the request.
  auto plain = d.call({{"cmd", "record"}});
  ASSERT_TRUE(plain);
  EXPECT_EQ((*plain)["error"],
            "record needs the output file passed with the request (SCM_RIGHTS); use `proprio record --out FILE`");
  // A bad format, with a descriptor.
  {
    daemon::ControlConnection c;
    std::string error;
    ASSERT_TRUE(c.connect(d.socket(), error)) << error;
    const int fd = ::open((d.dir() + "/x.mp4").c_str(), O_WRONLY | O_CREAT, 0644);
    ASSERT_TRUE(c.send({{"cmd", "record"}, {"format", "mp4"}}, fd, error)) << error;
    ::close(fd);
    auto reply = c.receive(5000, error);
    ASSERT_TRUE(reply) << error;
    EXPECT_EQ((*reply)["error"], "record format 'mp4' is not 'bvh' or 'joints-csv'");
  }
  // BVH needs a seekable file: a pipe is refused.
  std::string out;
  EXPECT_EQ(run_command(std::string(PROPRIO_BIN_DIR) + "/proprio record --socket '" + d.socket() +
                    "' --out - --format bvh 2>&1 | cat",
                out),
            0);  // the pipeline's status is cat's; the message is what matters
  EXPECT_NE(out.find("proprio: propriod refused 'record': bvh needs a regular, seekable file (its frame count is "
                     "written at the end); pipes and terminals can take --format joints-csv"),
            std::string::npos) << out;
  // Nothing to stop.
  EXPECT_EQ(d.proprio("record --stop", out), 1);
  EXPECT_NE(out.find("no recording is running"), std::string::npos) << out;
  // One recording at a time; the refused one leaves no file behind.
  const std::string first = d.dir() + "/first.csv", log = d.dir() + "/first.log";
  const pid_t running = start_record(d, {"--out", first}, log);
  // The first recording is running once rows reach its file (the daemon accepted it before).
  EXPECT_TRUE(wait_until([&] { return read_csv_rows(first).size() > 50; }, 60.0, 10)) << read_file(log) << d.log();
  EXPECT_EQ(d.proprio("record --out '" + d.dir() + "/second.csv'", out), 1);
  EXPECT_NE(out.find("a recording is already running; stop it first (proprio record --stop)"), std::string::npos)
      << out;
  EXPECT_FALSE(exists(d.dir() + "/second.csv"));
  EXPECT_EQ(d.proprio("record --stop", out), 0) << out;
  EXPECT_EQ(wait_pid(running, 20.0), 0) << read_file(log);
  EXPECT_NE(read_file(log).find("recorded "), std::string::npos) << read_file(log);
  EXPECT_GT(read_csv_rows(first).size(), 50u);
  EXPECT_EQ(d.stop(), 0);
}

// A descriptor from a peer that fails the SO_PEERCRED check is never used: the refusal
// comes first and the file stays empty.
TEST(RecordErrors, AnotherUsersRecordingIsRefusedBeforeTheFileIsTouched) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to fork a child of another uid; run the suite as root (CI does)";
  Daemon d;
  ASSERT_TRUE(d.start({"--fake=idle"})) << d.log();
  ASSERT_EQ(::chmod(d.dir().c_str(), 0777), 0);
  ASSERT_EQ(::chmod(d.socket().c_str(), 0666), 0);  // only the peer check decides
  const std::string out = d.dir() + "/other.csv";
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const pid_t child = ::fork();
  if (child == 0) {
    ::close(fds[0]);
    const gid_t none[] = {54321};
    if (::setgroups(1, none) != 0 || ::setgid(54321) != 0 || ::setuid(54321) != 0) ::_exit(99);
    const int fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    daemon::ControlConnection c;
    std::string error, text;
    if (fd < 0 || !c.connect(d.socket(), error)) {
      text = "ERROR: " + error;
    } else {
      (void)c.send({{"cmd", "record"}}, fd, error);  // may meet the closed socket: the reply is there
      auto reply = c.receive(5000, error);
      text = reply ? reply->dump() : "ERROR: " + error;
    }
    [[maybe_unused]] const ssize_t n = ::write(fds[1], text.data(), text.size());
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string reply;
  char buffer[1024];
  ssize_t n;
  while ((n = ::read(fds[0], buffer, sizeof buffer)) > 0) reply.append(buffer, static_cast<std::size_t>(n));
  ::close(fds[0]);
  ::waitpid(child, nullptr, 0);
  EXPECT_NE(reply.find("permission denied: uid 54321 is not root"), std::string::npos) << reply;
  struct stat st {};
  ASSERT_EQ(::stat(out.c_str(), &st), 0);
  EXPECT_EQ(st.st_size, 0);
  EXPECT_EQ(d.log().find("propriod: recording"), std::string::npos) << d.log();
  EXPECT_EQ(d.stop(), 0);
}

}  // namespace
}  // namespace proprio::test
