// Shared-memory ring costs: publish, read_latest, and the cross-process latency from
// publish to a reader holding a consistent copy (spinning reader, p50/p99).
#include <benchmark/benchmark.h>

#include <sched.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <string>
#include <vector>

#include "proprio/core/clock.hpp"
#include "proprio/daemon/shm_writer.hpp"
#include "proprio/shm.h"

namespace {

std::string bench_name(const char* what) { return std::string("proprio-bench-") + what + "-" + std::to_string(::getpid()); }

// The writer keeps its lock file by design (docs/shm.md); a benchmark tidies it away.
struct LockFileCleanup {
  std::string name;
  ~LockFileCleanup() { ::shm_unlink(("/" + name + ".lock").c_str()); }
};

std::unique_ptr<proprio::daemon::ShmWriter> make_writer(const std::string& name) {
  std::string error;
  proprio::daemon::ShmWriterOptions o;
  o.name = name;
  auto w = proprio::daemon::ShmWriter::create(o, error);
  if (w) w->go_live(proprio::monotonic_now_ns());
  return w;
}

void BM_ShmPublish(benchmark::State& state) {
  const std::string name = bench_name("publish");
  const LockFileCleanup cleanup{name};
  auto writer = make_writer(name);
  if (!writer) {
    state.SkipWithError("cannot create the segment");
    return;
  }
  proprio_shm_frame frame{};
  for (auto _ : state) {
    frame.publish_time_ns = proprio::monotonic_now_ns();
    writer->publish(frame);
    benchmark::ClobberMemory();
  }
  state.SetLabel("2432-byte frame, no reader");
}
BENCHMARK(BM_ShmPublish);

void BM_ShmReadLatest(benchmark::State& state) {
  const std::string name = bench_name("read");
  const LockFileCleanup cleanup{name};
  auto writer = make_writer(name);
  proprio_shm_frame frame{};
  writer->publish(frame);
  proprio_shm_reader* r = nullptr;
  if (proprio_shm_open(name.c_str(), &r, nullptr, 0) != PROPRIO_SHM_OK) {
    state.SkipWithError("cannot open the segment");
    return;
  }
  proprio_shm_frame out;
  for (auto _ : state) {
    benchmark::DoNotOptimize(proprio_shm_read_latest(r, &out));
    benchmark::ClobberMemory();
  }
  proprio_shm_close(r);
}
BENCHMARK(BM_ShmReadLatest);

// A reader process spins on read_latest; for each new frame it records now - publish time
// (both CLOCK_MONOTONIC). The writer publishes at ~1 kHz, like the daemon. Reported:
// p50/p99 of publish -> consistent copy, in ns, as counters.
void BM_ShmCrossProcessLatency(benchmark::State& state) {
  const std::string name = bench_name("latency");
  const LockFileCleanup cleanup{name};
  auto writer = make_writer(name);
  constexpr std::size_t kMax = 20000;
  auto* shared = static_cast<std::int64_t*>(::mmap(nullptr, sizeof(std::int64_t) * (kMax + 2),
                                                   PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0));
  auto* count = reinterpret_cast<std::atomic<std::int64_t>*>(&shared[0]);
  auto* ready = reinterpret_cast<std::atomic<std::int64_t>*>(&shared[1]);
  std::int64_t* samples = &shared[2];
  count->store(0);
  ready->store(0);
  const int cpus = static_cast<int>(std::max(1L, ::sysconf(_SC_NPROCESSORS_ONLN)));
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (cpus > 1) {
      cpu_set_t set;
      CPU_ZERO(&set);
      CPU_SET(1, &set);
      ::sched_setaffinity(0, sizeof set, &set);
    }
    proprio_shm_reader* r = nullptr;
    if (proprio_shm_open(name.c_str(), &r, nullptr, 0) != PROPRIO_SHM_OK) ::_exit(2);
    ready->store(1);
    proprio_shm_frame f;
    std::uint64_t seen = UINT64_MAX;
    while (count->load(std::memory_order_relaxed) < static_cast<std::int64_t>(kMax)) {
      if (proprio_shm_read_latest(r, &f) != PROPRIO_SHM_OK || f.frame_number == seen) continue;
      const std::int64_t now = proprio::monotonic_now_ns();
      seen = f.frame_number;
      if (f.publish_time_ns == 0) break;  // the writer's stop marker
      const std::int64_t n = count->load(std::memory_order_relaxed);
      samples[n] = now - f.publish_time_ns;
      count->store(n + 1, std::memory_order_release);
    }
    ::_exit(0);
  }
  if (cpus > 1) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(0, &set);
    ::sched_setaffinity(0, sizeof set, &set);
  }
  while (ready->load() == 0) ::usleep(100);
  proprio_shm_frame frame{};
  for (auto _ : state) {
    frame.publish_time_ns = proprio::monotonic_now_ns();
    writer->publish(frame);
    const std::int64_t next = frame.publish_time_ns + 1'000'000;  // 1 kHz
    while (proprio::monotonic_now_ns() < next) {
    }
    if (count->load() >= static_cast<std::int64_t>(kMax)) break;
  }
  frame.publish_time_ns = 0;
  writer->publish(frame);
  ::kill(pid, SIGTERM);
  ::waitpid(pid, nullptr, 0);
  std::vector<std::int64_t> v(samples, samples + std::min<std::int64_t>(count->load(), kMax));
  std::sort(v.begin(), v.end());
  if (!v.empty()) {
    state.counters["p50_ns"] = static_cast<double>(v[v.size() / 2]);
    state.counters["p99_ns"] = static_cast<double>(v[v.size() * 99 / 100]);
    state.counters["samples"] = static_cast<double>(v.size());
  }
  ::munmap(shared, sizeof(std::int64_t) * (kMax + 2));
}
BENCHMARK(BM_ShmCrossProcessLatency)->Iterations(5000)->UseRealTime();

}  // namespace
