// In-test fake transport: records every request in order and answers from a script
// (feature replies with optional stalls, queued input reports, a disconnect switch).
// Its state is shared, so a test can inspect it after a session took ownership.
#pragma once

#include <algorithm>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "proprio/drivers/transport.hpp"

namespace proprio::test {

struct TransportCall {
  char kind = '?';  // 'S' send feature, 'G' get feature, 'W' write output, 'R' read
  std::vector<std::uint8_t> bytes;
};

struct TransportScript {
  std::vector<TransportCall> calls;
  std::map<std::uint8_t, std::vector<std::uint8_t>> feature_replies;  // by report id
  std::map<std::uint8_t, std::deque<std::vector<std::uint8_t>>> feature_sequences;  // popped first
  std::map<std::uint8_t, int> feature_stalls;  // fail this many GET/SETs of an id first
  // Per id, a stall run before each answer: the front run stalls that many GET/SETs, then the
  // next one answers and the run is popped (a captured "status=-32 (xN)" then a reply).
  std::map<std::uint8_t, std::deque<int>> stall_runs;
  std::deque<std::vector<std::uint8_t>> inputs;  // read_input pops these; empty -> timeout
  bool disconnected = false;                     // every call returns disconnected
  int read_errors = 0;                           // this many reads fail with IoStatus::error
  int destroyed = 0;                             // transports of this script destroyed

  std::size_t count(char kind) const {
    std::size_t n = 0;
    for (const auto& c : calls) n += c.kind == kind ? 1 : 0;
    return n;
  }
};

class ScriptedTransport final : public drivers::HidTransport {
 public:
  ScriptedTransport(std::shared_ptr<TransportScript> script, drivers::DeviceIdentity identity)
      : script_(std::move(script)), identity_(std::move(identity)) {}
  ~ScriptedTransport() override { ++script_->destroyed; }

  drivers::IoResult read_input(std::span<std::uint8_t> buffer, int) noexcept override {
    script_->calls.push_back({'R', {}});
    if (script_->disconnected) return gone();
    if (script_->read_errors > 0) {
      --script_->read_errors;
      error_ = "read: Input/output glitch (scripted)";
      return {drivers::IoStatus::error, 0};
    }
    if (script_->inputs.empty()) return {drivers::IoStatus::timeout, 0};
    const auto report = std::move(script_->inputs.front());
    script_->inputs.pop_front();
    const std::size_t n = std::min(report.size(), buffer.size());
    std::copy_n(report.begin(), n, buffer.begin());
    return {drivers::IoStatus::ok, n};
  }

  drivers::IoResult get_feature(std::span<std::uint8_t> buffer) noexcept override {
    const std::uint8_t id = buffer.empty() ? 0 : buffer[0];
    script_->calls.push_back({'G', {id}});
    if (script_->disconnected) return gone();
    if (stalled(id)) return {drivers::IoStatus::error, 0};
    if (auto seq = script_->feature_sequences.find(id); seq != script_->feature_sequences.end() && !seq->second.empty()) {
      const auto reply = std::move(seq->second.front());
      seq->second.pop_front();
      const std::size_t n = std::min(reply.size(), buffer.size());
      std::copy_n(reply.begin(), n, buffer.begin());
      return {drivers::IoStatus::ok, n};
    }
    const auto it = script_->feature_replies.find(id);
    if (it == script_->feature_replies.end()) {
      error_ = "get feature report: Broken pipe (scripted: no reply for this id)";
      return {drivers::IoStatus::error, 0};
    }
    const std::size_t n = std::min(it->second.size(), buffer.size());
    std::copy_n(it->second.begin(), n, buffer.begin());
    return {drivers::IoStatus::ok, n};
  }

  drivers::IoResult send_feature(std::span<const std::uint8_t> report) noexcept override {
    return record('S', report);
  }
  drivers::IoResult write_output(std::span<const std::uint8_t> report) noexcept override {
    return record('W', report);
  }
  const drivers::DeviceIdentity& identity() const noexcept override { return identity_; }
  const char* last_error() const noexcept override { return error_.c_str(); }

 private:
  drivers::IoResult gone() {
    error_ = "device disconnected (scripted)";
    return {drivers::IoStatus::disconnected, 0};
  }
  bool stalled(std::uint8_t id) {
    if (auto runs = script_->stall_runs.find(id); runs != script_->stall_runs.end() && !runs->second.empty()) {
      if (runs->second.front() > 0) {
        --runs->second.front();
        error_ = "feature report stalled: Broken pipe (scripted)";
        return true;
      }
      runs->second.pop_front();  // this request is answered
    }
    auto it = script_->feature_stalls.find(id);
    if (it == script_->feature_stalls.end() || it->second <= 0) return false;
    --it->second;
    error_ = "feature report stalled: Broken pipe (scripted)";
    return true;
  }
  drivers::IoResult record(char kind, std::span<const std::uint8_t> report) {
    script_->calls.push_back({kind, {report.begin(), report.end()}});
    if (script_->disconnected) return gone();
    if (!report.empty() && stalled(report[0])) return {drivers::IoStatus::error, 0};
    return {drivers::IoStatus::ok, report.size()};
  }

  std::shared_ptr<TransportScript> script_;
  drivers::DeviceIdentity identity_;
  std::string error_;
};

}  // namespace proprio::test
