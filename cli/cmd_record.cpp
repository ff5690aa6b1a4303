// `proprio record --out FILE [--format bvh|joints-csv] [--seconds N]`: the solved skeleton,
// every frame, into a file. The file is opened here, with the user's permissions, and its
// descriptor handed to propriod over the control socket (SCM_RIGHTS): the daemon's sandbox
// never needs to write the user's home. Returns when propriod ends the recording (clip
// finished, --seconds reached, or Ctrl-C here, which asks it to stop).
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include <CLI/CLI.hpp>

#include "command.hpp"
#include "proprio/daemon/control.hpp"

namespace {

std::atomic<bool> g_interrupted{false};

void on_signal(int) { g_interrupted.store(true); }

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

int record_main(int argc, char** argv) {
  CLI::App app{"Record the solved skeleton: BVH (Blender) or the joint CSV of bvh_eval.py score"};
  std::string out_path, format, socket;
  double seconds = 0.0;
  bool json = false, stop_only = false;
  app.add_option("--out,-o", out_path, "File to write ('-' for standard output, joints-csv only)");
  app.add_option("--format,-f", format, "bvh or joints-csv (default: bvh for *.bvh, else joints-csv)")
      ->check(CLI::IsMember({"bvh", "joints-csv"}));
  app.add_option("--seconds", seconds, "Stop after this much recorded time (default: until the source "
                 "ends or Ctrl-C)")->check(CLI::NonNegativeNumber);
  app.add_flag("--stop", stop_only, "Stop the recording that is running (from another terminal)");
  app.add_option("--socket", socket, "Control socket (default: /run/proprio/control, else the session's)");
  app.add_flag("--json", json, "Print the daemon's final reply as one JSON line");
  CLI11_PARSE(app, argc, argv);
  const std::string socket_path = proprio::daemon::client_control_socket_path(socket);
  if (stop_only) {
    return proprio::daemon::run_control_command(socket_path, {{"cmd", "record"}, {"action", "stop"}}, json, 2000,
                                                stdout, stderr);
  }
  if (out_path.empty()) {
    std::fprintf(stderr, "proprio record: --out FILE is required (or --stop)\n");
    return 2;
  }
  if (format.empty()) format = ends_with(out_path, ".bvh") ? "bvh" : "joints-csv";

  // Opened here, as the user; removed again if propriod refuses and the file is new.
  struct stat before {};
  const bool existed = out_path != "-" && ::stat(out_path.c_str(), &before) == 0;
  const int fd = out_path == "-" ? ::dup(STDOUT_FILENO)
                                 : ::open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    std::fprintf(stderr, "proprio record: cannot write %s: %s\n", out_path.c_str(), std::strerror(errno));
    return 1;
  }
  const auto discard = [&] {
    if (!existed && out_path != "-") ::unlink(out_path.c_str());
  };

  proprio::daemon::ControlConnection connection;
  std::string error;
  nlohmann::json request{{"cmd", "record"}, {"action", "start"}, {"format", format}};
  if (seconds > 0) request["seconds"] = seconds;
  if (!connection.connect(socket_path, error)) {
    ::close(fd);
    discard();
    std::fprintf(stderr, "proprio: %s\n", error.c_str());
    return 3;
  }
  // A refused peer gets its reply and a closed socket before the request is read: a failed
  // send still leaves that reply to read.
  std::string send_error;
  const bool sent = connection.send(request, fd, send_error);
  ::close(fd);  // propriod holds its own copy now

  struct sigaction sa {};
  sa.sa_handler = on_signal;  // no SA_RESTART: poll() returns EINTR and we send the stop
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
  if (out_path != "-") std::fprintf(stderr, "proprio record: recording %s to %s (Ctrl-C to stop)\n", format.c_str(), out_path.c_str());
  bool stop_sent = false;
  for (;;) {
    if (g_interrupted.load() && !stop_sent) {
      stop_sent = true;
      if (!connection.send({{"cmd", "record"}, {"action", "stop"}}, -1, error)) {
        std::fprintf(stderr, "proprio: %s\n", error.c_str());
        return 3;
      }
    }
    auto reply = connection.receive(stop_sent ? 10000 : sent ? -1 : 2000, error);
    if (!reply) {
      if (!error.empty() || !sent) {
        if (!sent) discard();  // never started; a broken recording keeps what was written
        std::fprintf(stderr, "proprio: %s\n", (error.empty() ? send_error : error).c_str());
        return 3;
      }
      if (stop_sent && !g_interrupted.exchange(false)) {
        std::fprintf(stderr, "proprio: propriod did not finish the recording within 10 s of the stop\n");
        return 3;
      }
      continue;  // interrupted: send the stop
    }
    if (reply->contains("stopping")) continue;  // the stop was taken; the final reply follows
    if (!reply->value("ok", false)) {
      std::fprintf(stderr, "proprio: propriod refused 'record': %s\n",
                   reply->value("error", std::string("no reason given")).c_str());
      if (!reply->contains("frames")) discard();  // refused before anything was written
      return 1;
    }
    if (json) {
      std::printf("%s\n", reply->dump().c_str());
    } else {
      std::fprintf(out_path == "-" ? stderr : stdout, "recorded %llu frames (%llu dropped) to %s\n",
                   static_cast<unsigned long long>(reply->value("frames", 0ull)),
                   static_cast<unsigned long long>(reply->value("dropped", 0ull)), out_path.c_str());
    }
    return 0;
  }
}

}  // namespace

PROPRIO_COMMAND("record", "record the solved skeleton to BVH or joint CSV (via the control socket)", record_main);
