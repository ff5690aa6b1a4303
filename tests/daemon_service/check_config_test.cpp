// `propriod --check-config FILE`: what a person sees and the exit code a script sees.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>

#include "proprio/daemon/config.hpp"
#include "proprio_test/temp_dir.hpp"

namespace proprio::daemon {
namespace {

struct Captured {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string slurp(std::FILE* f) {
  std::string text;
  std::rewind(f);
  char buffer[512];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, f)) > 0) text.append(buffer, n);
  std::fclose(f);
  return text;
}

Captured run_check(const std::string& path) {
  std::FILE* out = std::tmpfile();
  std::FILE* err = std::tmpfile();
  Captured c;
  c.exit_code = check_config(path, out, err);
  c.out = slurp(out);
  c.err = slurp(err);
  return c;
}

TEST(CheckConfig, ValidFilePrintsOkAndExitsZero) {
  test::TempDir dir;
  const std::string path = dir.write("ok.toml", "[solver]\nrate_hz = 250\n");
  const Captured c = run_check(path);
  EXPECT_EQ(c.exit_code, 0);
  EXPECT_EQ(c.out, path + ": OK\n");
  EXPECT_EQ(c.err, "");
}

TEST(CheckConfig, EveryErrorIsPrintedAndExitIsTwo) {
  test::TempDir dir;
  const std::string path = dir.write("bad.toml", "[solver]\nsolver_rat = 500\n[shm]\nname = 3\n");
  const Captured c = run_check(path);
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_EQ(c.out, "");
  EXPECT_EQ(c.err, path + ":2:1: unknown key 'solver_rat' in [solver]; did you mean 'rate_hz'?\n" + path +
                       ":4:8: 'name' in [shm] must be a string, not an integer; e.g. name = \"proprio\"\n" +
                       path + ": 2 errors; propriod will not start with this file\n");
}

TEST(CheckConfig, SyntaxErrorExitsTwo) {
  test::TempDir dir;
  const std::string path = dir.write("syntax.toml", "[solver\nrate_hz = 5\n");
  const Captured c = run_check(path);
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_EQ(c.err.rfind(path + ":1:", 0), 0u) << c.err;
  EXPECT_NE(c.err.find("syntax error"), std::string::npos);
}

TEST(CheckConfig, MissingFileExitsTwo) {
  const Captured c = run_check("/nonexistent/propriod.toml");
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_EQ(c.err.rfind("/nonexistent/propriod.toml: cannot read the configuration file: No such file", 0), 0u)
      << c.err;
}

// Root reads every file, so the permission case runs in a child that drops to another uid.
TEST(CheckConfig, FileTheServiceUserCannotReadExitsTwo) {
  if (::geteuid() != 0) GTEST_SKIP() << "needs root to switch to another uid; run the suite as root (CI does)";
  test::TempDir dir;
  ::chmod(dir.path().c_str(), 0755);
  const std::string path = dir.write("secret.toml", "[solver]\nrate_hz = 500\n");
  ASSERT_EQ(::chmod(path.c_str(), 0600), 0);
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::close(fds[0]);
    if (::setgid(54321) != 0 || ::setuid(54321) != 0) ::_exit(99);
    std::FILE* sink = std::fopen("/dev/null", "w");
    std::FILE* err = ::fdopen(fds[1], "w");
    const int code = check_config(path, sink, err);
    std::fclose(err);
    ::_exit(code);
  }
  ::close(fds[1]);
  std::string err;
  char buffer[512];
  ssize_t n;
  while ((n = ::read(fds[0], buffer, sizeof buffer)) > 0) err.append(buffer, static_cast<std::size_t>(n));
  ::close(fds[0]);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_NE(err.find(path + ": cannot read the configuration file: Permission denied"), std::string::npos) << err;
}

}  // namespace
}  // namespace proprio::daemon
