#include "daemon_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "proprio/daemon/control.hpp"

namespace proprio::test {

std::string shared_dir() { return PROPRIO_SHARED_DIR; }

bool exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int run(const std::string& command, std::string& output) {
  output.clear();
  std::FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return -1;
  char buffer[1024];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) output.append(buffer, n);
  const int status = ::pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

Daemon::Daemon() {
  char pattern[] = "/tmp/proprio-ctl-XXXXXX";
  if (::mkdtemp(pattern) == nullptr) throw std::runtime_error("mkdtemp failed");
  dir_ = pattern;
  socket_ = dir_ + "/control";
  static int counter = 0;
  shm_ = "proprio-ctl-" + std::to_string(::getpid()) + "-" + std::to_string(++counter);
}

Daemon::~Daemon() {
  if (pid_ > 0) stop(5.0);
  std::string ignored;
  run("rm -rf '" + dir_ + "'", ignored);
  ::shm_unlink(("/" + shm_ + ".lock").c_str());
}

bool Daemon::start(const std::vector<std::string>& args, double wait_s) {
  const std::string bin = std::string(PROPRIO_BIN_DIR) + "/propriod";
  std::vector<std::string> argv_s{bin, "--shm", shm_, "--control-socket", socket_};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  ::unlink(socket_.c_str());
  const std::string log = dir_ + "/propriod.log";
  ++runs_;
  pid_ = ::fork();
  if (pid_ == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) ::dup2(fd, STDERR_FILENO);
    std::vector<char*> argv;
    for (auto& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(bin.c_str(), argv.data());
    ::_exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
  while (std::chrono::steady_clock::now() < deadline) {
    if (call({{"cmd", "status"}}, 500)) return true;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {  // ended before it answered: keep its code
      pid_ = -1;
      exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

int Daemon::wait_exit(double wait_s) {
  if (pid_ <= 0) return exit_code_;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
  while (std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      return exit_code_;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return -1;
}

int Daemon::stop(double wait_s) {
  if (pid_ <= 0) return -1;
  ::kill(pid_, SIGTERM);
  const int rc = wait_exit(wait_s);
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }
  return rc;
}

std::optional<nlohmann::json> Daemon::call(const nlohmann::json& request, int timeout_ms) const {
  std::string error;
  return daemon::control_call(socket_, request, timeout_ms, error);
}

int Daemon::proprio(const std::string& args, std::string& output) const {
  return run(std::string(PROPRIO_BIN_DIR) + "/proprio " + args + " --socket '" + socket_ + "'", output);
}

}  // namespace proprio::test
