// load_config: the defaults, a full file, and each kind of mistake with its line:column and fix.
#include <gtest/gtest.h>

#include <cstdlib>

#include "proprio/daemon/config.hpp"
#include "proprio_test/temp_dir.hpp"

namespace proprio::daemon {
namespace {

class ConfigTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // The defaults depend on these; tests must not depend on how they were started.
    ::unsetenv("STATE_DIRECTORY");
    ::unsetenv("RUNTIME_DIRECTORY");
  }
  ConfigResult load(std::string_view text) { return load_config(dir_.write("config.toml", text)); }
  std::string file() const { return dir_.path() + "/config.toml"; }
  test::TempDir dir_;
};

TEST_F(ConfigTest, ShippedDefaultFileLoadsAndMeansTheDefaults) {
  const ConfigResult r = load_config(std::string(PROPRIO_SOURCE_DIR) + "/systemd/propriod.toml");
  ASSERT_TRUE(r.ok()) << (r.errors.empty() ? "" : r.errors.front().to_string());
  const Config& c = *r.config;
  EXPECT_EQ(c.solver.rate_hz, 500);
  EXPECT_FALSE(c.solver.realtime);
  EXPECT_EQ(c.shm.name, "proprio");
  EXPECT_EQ(c.shm.mode, 0644u);
  EXPECT_EQ(c.paths.state_dir, "/var/lib/proprio");
  EXPECT_EQ(c.paths.profile_dir, "/var/lib/proprio/profiles");
  EXPECT_EQ(c.control.socket, default_config().control.socket);
  EXPECT_FALSE(c.fake.enabled);
  EXPECT_TRUE(c.devices.use.empty());
}

TEST_F(ConfigTest, EmptyFileIsTheDefaults) {
  const ConfigResult r = load("");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.config->solver.rate_hz, 500);
}

TEST_F(ConfigTest, StateDirectoryComesFromSystemd) {
  ::setenv("STATE_DIRECTORY", "/var/lib/proprio-test:/var/lib/other", 1);
  ::setenv("RUNTIME_DIRECTORY", "/run/proprio-test", 1);
  const ConfigResult r = load("");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.config->paths.state_dir, "/var/lib/proprio-test");
  EXPECT_EQ(r.config->paths.profile_dir, "/var/lib/proprio-test/profiles");
  EXPECT_EQ(r.config->control.socket, "/run/proprio-test/control");
}

TEST_F(ConfigTest, EverySettingIsRead) {
  const std::string clip = dir_.write("clip.bvh", "HIERARCHY\n");
  const ConfigResult r = load(R"([devices]
use = ["28de:2000", "serial:LHR-1234", "name:ds4-bt"]
ignore = ["054C:09CC"]
[solver]
rate_hz = 1000
realtime = true
realtime_priority = 30
[shm]
name = "proprio-test"
mode = "0640"
group = "video"
[paths]
state_dir = "/srv/proprio"
profile = "alice"
[control]
socket = "/tmp/p.sock"
group = "proprio"
mode = 0o600
[fake]
enabled = true
replay = ")" + clip + R"("
seed = 42
deterministic = true
)");
  ASSERT_TRUE(r.ok()) << r.errors.front().to_string();
  const Config& c = *r.config;
  ASSERT_EQ(c.devices.use.size(), 3u);
  EXPECT_EQ(c.devices.use[0].to_string(), "28de:2000");
  EXPECT_EQ(c.devices.use[1].to_string(), "serial:LHR-1234");
  EXPECT_EQ(c.devices.use[2].to_string(), "name:ds4-bt");
  ASSERT_EQ(c.devices.ignore.size(), 1u);
  EXPECT_EQ(c.devices.ignore[0].vid, 0x054c);
  EXPECT_EQ(c.devices.ignore[0].pid, 0x09cc);
  EXPECT_EQ(c.solver.rate_hz, 1000);
  EXPECT_TRUE(c.solver.realtime);
  EXPECT_EQ(c.solver.realtime_priority, 30);
  EXPECT_EQ(c.shm.name, "proprio-test");
  EXPECT_EQ(c.shm.mode, 0640u);
  EXPECT_EQ(c.shm.group, "video");
  EXPECT_EQ(c.paths.state_dir, "/srv/proprio");
  EXPECT_EQ(c.paths.profile_dir, "/srv/proprio/profiles");  // follows state_dir
  EXPECT_EQ(c.paths.profile, "alice");
  EXPECT_EQ(c.control.socket, "/tmp/p.sock");
  EXPECT_EQ(c.control.group, "proprio");
  EXPECT_EQ(c.control.mode, 0600u);
  EXPECT_TRUE(c.fake.enabled);
  EXPECT_EQ(c.fake.replay, clip);
  EXPECT_EQ(c.fake.seed, 42u);
  EXPECT_TRUE(c.fake.deterministic);
}

TEST_F(ConfigTest, SyntaxErrorHasLineAndColumn) {
  const ConfigResult r = load("[solver]\nrate_hz = = 500\n");
  EXPECT_FALSE(r.ok());
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].line, 2);
  EXPECT_GT(r.errors[0].column, 0);
  EXPECT_EQ(r.errors[0].to_string().rfind(file() + ":2:", 0), 0u) << r.errors[0].to_string();
  EXPECT_NE(r.errors[0].message.find("syntax error"), std::string::npos);
}

TEST_F(ConfigTest, UnknownKeySuggestsTheRightOne) {
  const ConfigResult r = load("[solver]\n\nsolver_rat = 500\n");
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].to_string(),
            file() + ":3:1: unknown key 'solver_rat' in [solver]; did you mean 'rate_hz'?");
  EXPECT_FALSE(r.config.has_value());
}

TEST_F(ConfigTest, UnknownKeyFarFromAnyListsTheValidOnes) {
  const ConfigResult r = load("[shm]\ncolour = \"blue\"\n");
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].message, "unknown key 'colour' in [shm]; valid keys are name, mode, group");
}

TEST_F(ConfigTest, KeyInTheWrongPlaceSaysWhereItBelongs) {
  const ConfigResult r = load("rate_hz = 500\n[solvr]\n");
  ASSERT_EQ(r.errors.size(), 2u);
  EXPECT_EQ(r.errors[0].to_string(), file() + ":1:1: unknown key 'rate_hz' at the top level; it belongs in [solver]");
  EXPECT_EQ(r.errors[1].to_string(), file() + ":2:2: unknown key 'solvr' at the top level; did you mean [solver]?");
}

TEST_F(ConfigTest, WrongTypeSaysWhatIsExpected) {
  const ConfigResult r = load("[solver]\nrate_hz = \"fast\"\n");
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].to_string(),
            file() + ":2:11: 'rate_hz' in [solver] must be an integer, not a string; e.g. rate_hz = 500");
}

TEST_F(ConfigTest, SectionThatIsNotATable) {
  const ConfigResult r = load("solver = 5\n");
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].message, "'solver' must be a section ([solver]), not an integer");
}

TEST_F(ConfigTest, OutOfRangeAndBadValuesAreAllReportedInFileOrder) {
  const ConfigResult r = load(R"([solver]
rate_hz = 0
realtime = "yes"
[shm]
name = "a/b"
mode = 644
[devices]
use = ["28de", 7]
[paths]
state_dir = "relative"
[fake]
scenario = "walk"
replay = "/nonexistent/clip.bvh"
)");
  EXPECT_FALSE(r.ok());
  ASSERT_EQ(r.errors.size(), 8u);
  EXPECT_EQ(r.errors[0].line, 2);
  EXPECT_EQ(r.errors[0].message, "'rate_hz' in [solver] is 0, outside 10..4000; e.g. rate_hz = 500");
  EXPECT_EQ(r.errors[1].line, 3);
  EXPECT_NE(r.errors[1].message.find("must be a boolean, not a string"), std::string::npos);
  EXPECT_EQ(r.errors[2].line, 5);
  EXPECT_NE(r.errors[2].message.find("(no '/')"), std::string::npos);
  EXPECT_EQ(r.errors[3].line, 6);
  EXPECT_NE(r.errors[3].message.find("write it in octal, e.g. mode = 0o644"), std::string::npos);
  EXPECT_EQ(r.errors[4].line, 8);
  EXPECT_NE(r.errors[4].message.find("'28de' is not VID:PID"), std::string::npos);
  EXPECT_EQ(r.errors[5].line, 8);
  EXPECT_NE(r.errors[5].message.find("must be strings, not an integer"), std::string::npos);
  EXPECT_EQ(r.errors[6].line, 10);
  EXPECT_NE(r.errors[6].message.find("absolute path"), std::string::npos);
  EXPECT_EQ(r.errors[7].line, 13);
  EXPECT_NE(r.errors[7].message.find("both 'scenario' and 'replay'"), std::string::npos);
}

TEST_F(ConfigTest, WorldWritableRingIsRefused) {
  const ConfigResult r = load("[shm]\nmode = 0o666\n");
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_NE(r.errors[0].message.find("world-writable"), std::string::npos);
}

TEST_F(ConfigTest, UnreadableReplayClipIsReported) {
  const ConfigResult r = load("[fake]\nenabled = true\nreplay = \"/nonexistent/clip.bvh\"\n");
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].to_string(),
            file() + ":3:10: cannot read replay clip '/nonexistent/clip.bvh': No such file or directory");
}

TEST_F(ConfigTest, MissingFileIsAnErrorWithoutLine) {
  const ConfigResult r = load_config(dir_.path() + "/missing.toml");
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].line, 0);
  EXPECT_EQ(r.errors[0].to_string(), dir_.path() + "/missing.toml: cannot read the configuration file: "
                                                   "No such file or directory; check the path and its "
                                                   "permissions (propriod --config FILE)");
}

TEST_F(ConfigTest, DirectoryIsNotAConfigFile) {
  const ConfigResult r = load_config(dir_.path());
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_NE(r.errors[0].message.find("Is a directory"), std::string::npos);
}

TEST(DeviceSelector, ParsesAndMatches) {
  std::string error;
  const auto vp = parse_device_selector("28DE:2000", error);
  ASSERT_TRUE(vp);
  drivers::DeviceIdentity index;
  index.name = "index-hmd";
  index.product = "Valve Index HMD";
  index.vid = 0x28de;
  index.pid = 0x2000;
  index.serial = "LHR-1";
  EXPECT_TRUE(vp->matches(index));
  EXPECT_TRUE(parse_device_selector("serial:LHR-1", error)->matches(index));
  EXPECT_TRUE(parse_device_selector("name:Valve Index HMD", error)->matches(index));
  EXPECT_FALSE(parse_device_selector("name:ds4-bt", error)->matches(index));
  EXPECT_FALSE(parse_device_selector("28de:20000", error));
  EXPECT_FALSE(parse_device_selector("serial:", error));
  EXPECT_NE(error.find("nothing after"), std::string::npos);
  EXPECT_FALSE(parse_device_selector("xyzw:0000", error));
}

TEST(DeviceFilter, IgnoreWinsOverUse) {
  std::string error;
  drivers::DeviceIdentity a;
  a.vid = 0x054c;
  a.pid = 0x09cc;
  a.serial = "A";
  drivers::DeviceIdentity b = a;
  b.serial = "B";
  DeviceFilter f;
  EXPECT_TRUE(f.accepts(a));  // empty: everything
  f.use.push_back(*parse_device_selector("054c:09cc", error));
  f.ignore.push_back(*parse_device_selector("serial:B", error));
  EXPECT_TRUE(f.accepts(a));
  EXPECT_FALSE(f.accepts(b));
  drivers::DeviceIdentity other;
  other.vid = 0x28de;
  EXPECT_FALSE(f.accepts(other));
}

}  // namespace
}  // namespace proprio::daemon
