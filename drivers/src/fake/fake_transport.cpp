#include "proprio/drivers/fake/fake_transport.hpp"

#include <algorithm>
#include <cstdio>

namespace proprio::drivers::fake {

namespace {
std::string hex_id(std::uint8_t id) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02x", id);
  return buf;
}
}  // namespace

bool ListReportSource::next(FakeReport& out) noexcept {
  if (at_ >= reports_.size()) return false;
  out = reports_[at_++];
  return true;
}

FakeHidTransport::FakeHidTransport(DeviceIdentity identity, std::unique_ptr<ReportSource> source,
                                   FakeTransportOptions options)
    : identity_(std::move(identity)), source_(std::move(source)), options_(options) {
  if (!(options_.speed > 0.0)) options_.speed = 1.0;
}

void FakeHidTransport::set_feature_replies(std::uint8_t id, std::vector<std::vector<std::uint8_t>> replies) {
  std::lock_guard lock(mutex_);
  features_[id] = std::move(replies);
  feature_pos_[id] = 0;
}

void FakeHidTransport::unplug() noexcept {
  {
    std::lock_guard lock(mutex_);  // under the lock: a reader between its check and its wait still wakes
    plugged_ = false;
  }
  wake_.notify_all();
}

void FakeHidTransport::replug() noexcept {
  {
    std::lock_guard lock(mutex_);
    for (auto& [id, pos] : feature_pos_) pos = 0;
    clock_started_ = false;  // real-time pacing restarts from the next report
  }
  plugged_ = true;
}

std::vector<std::vector<std::uint8_t>> FakeHidTransport::sent_features() const {
  std::lock_guard lock(mutex_);
  return sent_features_;
}

std::vector<std::vector<std::uint8_t>> FakeHidTransport::written_outputs() const {
  std::lock_guard lock(mutex_);
  return written_outputs_;
}

IoResult FakeHidTransport::fail(IoStatus status, std::string message) noexcept {
  error_ = std::move(message);
  return {status, 0};
}

IoResult FakeHidTransport::request_gate() noexcept {
  if (!plugged_) return fail(IoStatus::disconnected, identity_.path + ": fake device is unplugged");
  if (fail_requests_)
    return fail(IoStatus::error, identity_.path + ": fake device refuses requests (configured to fail start-up)");
  return {IoStatus::ok, 0};
}

IoResult FakeHidTransport::read_input(std::span<std::uint8_t> buffer, int timeout_ms) noexcept {
  std::unique_lock lock(mutex_);
  if (!plugged_) return fail(IoStatus::disconnected, identity_.path + ": fake device is unplugged");
  if (!pending_ && !ended_) {
    FakeReport r;
    if (source_ && source_->next(r)) pending_ = r;
    else ended_ = true;
  }
  if (!pending_) {
    // End of the motion: the device stays plugged in but quiet.
    if (timeout_ms > 0) wake_.wait_for(lock, std::chrono::milliseconds(timeout_ms), [&] { return !plugged_.load(); });
    if (!plugged_) return fail(IoStatus::disconnected, identity_.path + ": fake device is unplugged");
    return fail(IoStatus::timeout, identity_.path + ": fake motion has ended, no more reports");
  }
  if (options_.pacing == Pacing::real_time) {
    const auto now = std::chrono::steady_clock::now();
    if (!clock_started_) {
      clock_started_ = true;
      wall0_ = now;
      motion0_ns_ = pending_->t_ns;
    }
    const auto due = wall0_ + std::chrono::nanoseconds(static_cast<std::int64_t>(
                                  static_cast<double>(pending_->t_ns - motion0_ns_) / options_.speed));
    const auto limit = timeout_ms < 0 ? due : std::min(due, now + std::chrono::milliseconds(timeout_ms));
    wake_.wait_until(lock, limit, [&] { return !plugged_.load(); });
    if (!plugged_) return fail(IoStatus::disconnected, identity_.path + ": fake device is unplugged");
    if (std::chrono::steady_clock::now() < due) return fail(IoStatus::timeout, identity_.path + ": no report yet");
  }
  current_ = *pending_;
  pending_.reset();
  ++served_;
  const std::size_t n = std::min(buffer.size(), current_.size);  // hidraw truncates too
  std::copy_n(current_.bytes.begin(), n, buffer.begin());
  return {IoStatus::ok, n};
}

IoResult FakeHidTransport::get_feature(std::span<std::uint8_t> buffer) noexcept {
  std::lock_guard lock(mutex_);
  if (const IoResult gate = request_gate(); gate.status != IoStatus::ok) return gate;
  if (buffer.empty()) return fail(IoStatus::error, identity_.path + ": GET_FEATURE needs a buffer with the report id");
  const std::uint8_t id = buffer[0];
  const auto it = features_.find(id);
  if (it == features_.end() || it->second.empty())
    return fail(IoStatus::error, identity_.path + ": fake device has no feature report " + hex_id(id));
  std::size_t& pos = feature_pos_[id];
  const std::vector<std::uint8_t>& reply = it->second[std::min(pos, it->second.size() - 1)];
  if (pos + 1 < it->second.size()) ++pos;
  const std::size_t n = std::min(buffer.size(), reply.size());
  std::copy_n(reply.begin(), n, buffer.begin());
  return {IoStatus::ok, n};
}

IoResult FakeHidTransport::send_feature(std::span<const std::uint8_t> report) noexcept {
  std::lock_guard lock(mutex_);
  if (const IoResult gate = request_gate(); gate.status != IoStatus::ok) return gate;
  sent_features_.emplace_back(report.begin(), report.end());
  return {IoStatus::ok, report.size()};
}

IoResult FakeHidTransport::write_output(std::span<const std::uint8_t> report) noexcept {
  std::lock_guard lock(mutex_);
  if (const IoResult gate = request_gate(); gate.status != IoStatus::ok) return gate;
  written_outputs_.emplace_back(report.begin(), report.end());
  return {IoStatus::ok, report.size()};
}

}  // namespace proprio::drivers::fake
