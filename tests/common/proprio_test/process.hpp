// Process and file helpers for the tests that run propriod or the CLI as a separate process:
// the clock they compare the ring's stamps with, whole files, shell commands, waiting for a
// condition with a deadline (never a fixed sleep), and starting propriod.
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace proprio::test {

// CLOCK_MONOTONIC, the clock of the ring's stamps.
[[nodiscard]] std::int64_t now_ns();

// The whole file, or "" when it cannot be read (a log not written yet).
[[nodiscard]] std::string read_file(const std::string& path);
// Writes (truncates) the file; a gtest failure when it cannot.
void write_file(const std::string& path, const std::string& text);
[[nodiscard]] bool exists(const std::string& path);

// Runs a shell command; returns its exit status (-1 if it did not exit) and fills `output`
// with its stdout and stderr.
int run_command(const std::string& command, std::string& output);

// Polls `done` every `poll_ms` until it holds (true) or `seconds` pass (false). The deadline
// only bounds a failing test; a passing one returns as soon as the condition holds.
bool wait_until(const std::function<bool()>& done, double seconds, int poll_ms = 2);

// Starts the built propriod with `args`, its stderr in `log_path` (truncated, or appended to
// with append_log: one log across restarts) and the given environment additions; returns the
// child's pid (the caller waits for it).
pid_t spawn_propriod(std::vector<std::string> args, const std::string& log_path,
                     const std::vector<std::pair<std::string, std::string>>& env = {}, bool append_log = false);
// SIGTERM, then the exit status (128 + signal when it was killed by one).
int stop_process(pid_t pid);

}  // namespace proprio::test
