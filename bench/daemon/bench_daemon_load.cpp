// proprio_bench_daemon: the daemon under the load, measured from outside.
// Starts propriod as a child with three fake devices at 1 kHz (Index HMD, two Index
// controllers at 1 kHz), lets it warm up, then over a measuring window reads
//   - latency (report read -> frame visible in the ring) p50/p99 from the control socket,
//   - CPU share of one core from /proc/<pid>/stat (utime + stime over wall time),
//   - resident memory (VmRSS, VmHWM) from /proc/<pid>/status,
// for the event-driven solver (default) and, as the baseline in the same run, the strictly
// periodic one (--solver-window 0); the event-driven one also with the controllers sending a
// report every 2-3 samples, as the captured 1 kHz Index HMD does (--fake-controller-batched),
// instead of one per sample. Prints every repeat and the medians.
//
//   proprio_bench_daemon [--seconds 20] [--repeats 3] [--warmup 3] [--propriod PATH]
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "proprio/daemon/control.hpp"

namespace {

struct Sample {
  double p50_us = 0, p99_us = 0, cpu_pct = 0, rss_kib = 0, hwm_kib = 0, rate_hz = 0;
  bool ok = false;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// utime + stime in clock ticks (fields 14 and 15 of /proc/<pid>/stat, after the "(comm)").
long cpu_ticks(pid_t pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  std::getline(f, line);
  const auto close = line.rfind(')');
  if (close == std::string::npos) return -1;
  std::istringstream rest(line.substr(close + 2));
  std::string field;
  long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && rest >> field; ++i) {
    if (i == 14) utime = std::stol(field);
    if (i == 15) stime = std::stol(field);
  }
  return utime + stime;
}

double status_kib(pid_t pid, const char* key) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(f, line)) {
    if (line.rfind(key, 0) == 0) return std::atof(line.c_str() + std::strlen(key) + 1);
  }
  return 0;
}

// One configuration of the load: the solver's window and the controllers' report cadence.
struct Config {
  const char* name;
  double window;  // 0: the strictly periodic baseline
  bool batched;   // controllers send every 2-3 samples (as the 1 kHz HMD) instead of every sample
};

Sample run_once(const std::string& propriod, double seconds, double warmup, const Config& config, int index) {
  Sample s;
  const std::string tag = std::to_string(::getpid()) + "-" + std::to_string(index);
  const std::string shm = "proprio-bench-" + tag;
  const std::string socket = "/tmp/proprio-bench-" + tag + ".sock";
  const std::string window_arg = std::to_string(config.window);
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::freopen("/dev/null", "w", stderr);
    ::execl(propriod.c_str(), propriod.c_str(), "--fake=demo", "--left-index", "--fake-controller-rate", "1000",
            "--shm", shm.c_str(), "--control-socket", socket.c_str(), "--solver-window", window_arg.c_str(),
            config.batched ? "--fake-controller-batched" : static_cast<char*>(nullptr), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(warmup));
  std::string error;
  const auto first = proprio::daemon::control_call(socket, {{"cmd", "status"}}, 2000, error);
  const long ticks0 = cpu_ticks(pid);
  const auto t0 = std::chrono::steady_clock::now();
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  const long ticks1 = cpu_ticks(pid);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto last = proprio::daemon::control_call(socket, {{"cmd", "status"}}, 2000, error);
  s.rss_kib = status_kib(pid, "VmRSS:");
  s.hwm_kib = status_kib(pid, "VmHWM:");
  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (!first || !last || ticks0 < 0 || ticks1 < 0) {
    std::fprintf(stderr, "proprio_bench_daemon: run %d failed: %s\n", index, error.c_str());
    return s;
  }
  s.p50_us = last->value("latency_p50_us", 0.0);
  s.p99_us = last->value("latency_p99_us", 0.0);
  s.cpu_pct = 100.0 * static_cast<double>(ticks1 - ticks0) / static_cast<double>(::sysconf(_SC_CLK_TCK)) / wall;
  s.rate_hz = static_cast<double>(last->value("frames", 0ull) - first->value("frames", 0ull)) /
              (last->value("uptime_s", 0.0) - first->value("uptime_s", 0.0));
  s.ok = true;
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 20, warmup = 3;
  int repeats = 3;
  std::string propriod;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--seconds") seconds = std::atof(argv[i + 1]);
    else if (a == "--repeats") repeats = std::atoi(argv[i + 1]);
    else if (a == "--warmup") warmup = std::atof(argv[i + 1]);
    else if (a == "--propriod") propriod = argv[i + 1];
    else {
      std::fprintf(stderr, "usage: proprio_bench_daemon [--seconds S] [--repeats N] [--warmup S] [--propriod PATH]\n");
      return 2;
    }
  }
  if (propriod.empty()) {
    // Next to this binary (build/bin).
    char self[4096] = {};
    const ssize_t n = ::readlink("/proc/self/exe", self, sizeof self - 1);
    std::string dir = n > 0 ? std::string(self, static_cast<std::size_t>(n)) : std::string("./x");
    propriod = dir.substr(0, dir.rfind('/')) + "/propriod";
  }
  std::printf("propriod, 3 fake devices x 1 kHz, %.0f s per run after %.0f s warm-up, %d repeats\n", seconds, warmup,
              repeats);
  std::printf("%-24s %9s %9s %7s %9s %9s %8s\n", "solver, controller reports", "p50 us", "p99 us", "CPU %", "RSS KiB", "HWM KiB", "rate Hz");
  // The configurations take turns within each repeat, so a change in the machine's load
  // falls on all of them alike; the figures are medians over the repeats.
  const std::vector<Config> configs{{"window 1.0, 1/sample", 1.0, false},
                                    {"window 1.0, batched", 1.0, true},
                                    {"window 0.5, 1/sample", 0.5, false},
                                    {"window 0.5, batched", 0.5, true},
                                    {"periodic, 1/sample", 0.0, false}};
  struct Series {
    std::vector<double> p50, p99, cpu, rss, hwm, rate;
  };
  std::vector<Series> series(configs.size());
  int index = 0;
  for (int r = 0; r < repeats; ++r) {
    for (std::size_t c = 0; c < configs.size(); ++c) {
      const Sample s = run_once(propriod, seconds, warmup, configs[c], index++);
      if (!s.ok) continue;
      std::printf("%-24s %9.1f %9.1f %7.2f %9.0f %9.0f %8.1f\n", configs[c].name, s.p50_us, s.p99_us, s.cpu_pct,
                  s.rss_kib, s.hwm_kib, s.rate_hz);
      std::fflush(stdout);
      Series& v = series[c];
      v.p50.push_back(s.p50_us);
      v.p99.push_back(s.p99_us);
      v.cpu.push_back(s.cpu_pct);
      v.rss.push_back(s.rss_kib);
      v.hwm.push_back(s.hwm_kib);
      v.rate.push_back(s.rate_hz);
    }
  }
  for (std::size_t c = 0; c < configs.size(); ++c) {
    const Series& v = series[c];
    std::printf("%-24s %9.1f %9.1f %7.2f %9.0f %9.0f %8.1f   <- median of %zu\n", configs[c].name, median(v.p50),
                median(v.p99), median(v.cpu), median(v.rss), median(v.hwm), median(v.rate), v.p50.size());
  }
  return 0;
}
