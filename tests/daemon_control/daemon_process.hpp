// A propriod child process for the control tests: its own control socket, shm name and
// scratch folder; started with extra arguments, stopped with SIGTERM. The file, shell and
// waiting helpers come from tests/common.
#pragma once

#include <sys/types.h>

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "proprio_test/process.hpp"
#include "proprio_test/temp_dir.hpp"

namespace proprio::test {

std::string shared_dir();  // ../shared (data + tools), from the build
// <shared>/data/mocap/<name>.bvh, the clips the replay tests record (may be absent: skip).
std::string mocap_clip(const std::string& name);

class Daemon {
 public:
  Daemon();   // makes the scratch folder
  ~Daemon();  // stops the daemon, removes the folder

  // Starts propriod with `args` (plus --shm and --control-socket); waits for the socket.
  [[nodiscard]] bool start(const std::vector<std::string>& args, double wait_s = 20.0);
  // SIGTERM, then its exit status (-1 if it had to be killed).
  int stop(double wait_s = 20.0);
  // Waits for the process to end by itself (deterministic runs); its exit status or -1.
  int wait_exit(double wait_s);

  [[nodiscard]] std::optional<nlohmann::json> call(const nlohmann::json& request, int timeout_ms = 5000) const;
  // `proprio ARGS --socket S`, its exit status; output gets stdout+stderr.
  int proprio(const std::string& args, std::string& output) const;

  [[nodiscard]] const std::string& dir() const { return dir_.path(); }
  [[nodiscard]] const std::string& socket() const { return socket_; }
  [[nodiscard]] const std::string& shm() const { return shm_; }
  // Every run's stderr, appended.
  [[nodiscard]] std::string log() const { return read_file(dir_.file("propriod.log")); }
  [[nodiscard]] pid_t pid() const { return pid_; }

 private:
  TempDir dir_{"proprio-ctl"};
  std::string socket_, shm_;
  pid_t pid_ = -1;
  int exit_code_ = -1;  // of the last run that ended (-1: none, or killed)
};

}  // namespace proprio::test
