// FakeHidTransport: a HidTransport over encoded fake reports, so start-up sequences,
// parsers and hotplug logic run exactly as on hardware. Serves input reports in time
// order (in real time, scaled, or as fast as possible), answers GET_FEATURE with the
// configured replies, records what the host sent, and can be unplugged and replugged.
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "proprio/drivers/fake/imu_synth.hpp"
#include "proprio/drivers/transport.hpp"

namespace proprio::drivers::fake {

inline constexpr std::size_t kMaxFakeReportSize = 64;

// One input report and, for tests, the synthesised samples it newly carries.
struct FakeReport {
  std::int64_t t_ns = 0;  // motion time at which the device sends it
  std::array<std::uint8_t, kMaxFakeReportSize> bytes{};
  std::size_t size = 0;
  std::array<SynthSample, 3> samples{};  // oldest first
  std::size_t sample_count = 0;
};

// The wire side of one fake device.
class ReportSource {
 public:
  virtual ~ReportSource() = default;
  // The next report in time order; false at the end of the stream.
  virtual bool next(FakeReport& out) noexcept = 0;
};

// A fixed list of reports (tests, hotplug tests): served once, in order.
class ListReportSource final : public ReportSource {
 public:
  explicit ListReportSource(std::vector<FakeReport> reports) : reports_(std::move(reports)) {}
  bool next(FakeReport& out) noexcept override;

 private:
  std::vector<FakeReport> reports_;
  std::size_t at_ = 0;
};

enum class Pacing : std::uint8_t { as_fast_as_possible, real_time };

struct FakeTransportOptions {
  Pacing pacing = Pacing::as_fast_as_possible;
  double speed = 1.0;  // real_time only: 2.0 = twice as fast as real time
};

class FakeHidTransport final : public HidTransport {
 public:
  FakeHidTransport(DeviceIdentity identity, std::unique_ptr<ReportSource> source,
                   FakeTransportOptions options = {});

  // Replies for GET_FEATURE(id): served in order, the last one repeating (a single reply
  // for a range report; the 0x10 + 0x11 chunk sequence for a config read).
  void set_feature_replies(std::uint8_t id, std::vector<std::vector<std::uint8_t>> replies);
  // Every request (features and outputs) then fails with IoStatus::error, like a device
  // that enumerates but will not start.
  void set_fail_requests(bool fail) noexcept { fail_requests_ = fail; }

  // Hotplug: while unplugged every call returns IoStatus::disconnected (a blocked read
  // returns at once). Replugging restarts feature sequences; the report stream continues.
  void unplug() noexcept;
  void replug() noexcept;
  [[nodiscard]] bool plugged() const noexcept { return plugged_.load(); }

  // What the host sent, in order (report id first).
  [[nodiscard]] std::vector<std::vector<std::uint8_t>> sent_features() const;
  [[nodiscard]] std::vector<std::vector<std::uint8_t>> written_outputs() const;
  // The report most recently returned by read_input (its synthesised samples, for tests).
  [[nodiscard]] const FakeReport& last_report() const noexcept { return current_; }
  [[nodiscard]] std::uint64_t reports_served() const noexcept { return served_; }

  IoResult read_input(std::span<std::uint8_t> buffer, int timeout_ms) noexcept override;
  IoResult get_feature(std::span<std::uint8_t> buffer) noexcept override;
  IoResult send_feature(std::span<const std::uint8_t> report) noexcept override;
  IoResult write_output(std::span<const std::uint8_t> report) noexcept override;
  [[nodiscard]] const DeviceIdentity& identity() const noexcept override { return identity_; }
  [[nodiscard]] const char* last_error() const noexcept override { return error_.c_str(); }

 private:
  IoResult fail(IoStatus status, std::string message) noexcept;
  IoResult request_gate() noexcept;

  DeviceIdentity identity_;
  std::unique_ptr<ReportSource> source_;
  FakeTransportOptions options_;
  std::map<std::uint8_t, std::vector<std::vector<std::uint8_t>>> features_;
  std::map<std::uint8_t, std::size_t> feature_pos_;
  std::vector<std::vector<std::uint8_t>> sent_features_;
  std::vector<std::vector<std::uint8_t>> written_outputs_;
  FakeReport current_{};
  std::optional<FakeReport> pending_;
  bool ended_ = false;
  std::uint64_t served_ = 0;
  std::atomic<bool> plugged_{true};
  std::atomic<bool> fail_requests_{false};
  bool clock_started_ = false;
  std::chrono::steady_clock::time_point wall0_{};
  std::int64_t motion0_ns_ = 0;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::string error_;
};

}  // namespace proprio::drivers::fake
