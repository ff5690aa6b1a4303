#include "daemon_process.hpp"

#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include "proprio/daemon/control.hpp"

namespace proprio::test {

std::string shared_dir() { return PROPRIO_SHARED_DIR; }

std::string mocap_clip(const std::string& name) { return shared_dir() + "/data/mocap/" + name + ".bvh"; }

Daemon::Daemon() {
  socket_ = dir_.file("control");
  static int counter = 0;
  shm_ = "proprio-ctl-" + std::to_string(::getpid()) + "-" + std::to_string(++counter);
}

Daemon::~Daemon() {
  if (pid_ > 0) stop(5.0);
  ::shm_unlink(("/" + shm_ + ".lock").c_str());
}

bool Daemon::start(const std::vector<std::string>& args, double wait_s) {
  std::vector<std::string> argv{"--shm", shm_, "--control-socket", socket_};
  argv.insert(argv.end(), args.begin(), args.end());
  ::unlink(socket_.c_str());
  pid_ = spawn_propriod(argv, dir_.file("propriod.log"), {}, true);
  bool ended = false;
  const bool answered = wait_until([&] {
    if (call({{"cmd", "status"}}, 500)) return true;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {  // ended before it answered: keep its code
      pid_ = -1;
      exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      ended = true;
    }
    return ended;
  }, wait_s, 20);
  return answered && !ended;
}

int Daemon::wait_exit(double wait_s) {
  if (pid_ <= 0) return exit_code_;
  const bool ended = wait_until([&] {
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) != pid_) return false;
    pid_ = -1;
    exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return true;
  }, wait_s, 10);
  return ended ? exit_code_ : -1;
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
  return run_command(std::string(PROPRIO_BIN_DIR) + "/proprio " + args + " --socket '" + socket_ + "'", output);
}

}  // namespace proprio::test
