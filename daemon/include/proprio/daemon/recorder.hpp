// `proprio record`: every solved frame to a file the client opened and passed over the
// control socket. The solver thread copies frames into a bounded lock-free queue (no
// allocation, no I/O); a writer thread formats and writes them. Real time: a full queue
// drops the frame and counts it. Deterministic replays: the solver waits for space instead.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include <boost/lockfree/spsc_queue.hpp>
#include <glm/vec3.hpp>

#include "proprio/ik/body_io.hpp"
#include "proprio/ik/body_solver.hpp"

namespace proprio::daemon {

enum class RecordFormat : std::uint8_t { joints_csv, bvh };

// "joints-csv" / "bvh"; nullopt-like false for anything else.
bool parse_record_format(const std::string& text, RecordFormat& out);

struct RecordedFrame {
  std::int64_t key = 0;  // clip frame (replays) or running frame number: one row per key
  double time_s = 0.0;   // clip time, or seconds since the recording began
  ik::BodyOutput body{};
  ik::BodyDiagnostics diag{};
};

class Recorder {
 public:
  static constexpr std::size_t kQueueFrames = 512;  // ~1 s at 500 Hz

  // Takes `fd` (closed on failure too). nullptr and one line in `error` when the descriptor
  // cannot be written, or is not seekable for bvh (its frame count is filled in at the end).
  // seconds > 0: the recording ends after that much recorded time.
  static std::unique_ptr<Recorder> open(int fd, RecordFormat format, double seconds, std::string& error);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // Solver thread. begin() once, before the first push: the rest pose for the BVH header and
  // the time between frames; `measured`: the BVH gets the mean period of the recorded frames
  // instead (real time, where ticks are not exactly 1/rate apart).
  void begin(const std::array<glm::vec3, ik::kBoneCount>& rest_model_m, double frame_time_s, bool measured) noexcept;
  // False when the frame was dropped (queue full and !wait, or the recording is finishing).
  bool push(const RecordedFrame& frame, bool wait) noexcept;

  // Any thread.
  [[nodiscard]] bool duration_reached() const noexcept { return duration_reached_.load(); }
  [[nodiscard]] std::uint64_t dropped() const noexcept { return dropped_.load(); }

  // Control thread, once the solver no longer pushes: write what is queued, finish the file
  // (BVH frame count), close it. done() turns true when the writer thread has finished.
  void finish() noexcept { finishing_.store(true); }
  [[nodiscard]] bool done() const noexcept { return done_.load(); }
  // Valid after done().
  [[nodiscard]] std::uint64_t frames_written() const noexcept { return frames_written_.load(); }
  [[nodiscard]] const std::string& error() const noexcept { return error_; }
  [[nodiscard]] RecordFormat format() const noexcept { return format_; }

 private:
  Recorder(int fd, RecordFormat format, double seconds);
  void writer_loop();

  int fd_;
  RecordFormat format_;
  double seconds_;
  std::array<glm::vec3, ik::kBoneCount> rest_model_m_{};
  double frame_time_s_ = 0.002;
  bool measured_frame_time_ = false;
  std::atomic<bool> begun_{false};
  std::atomic<bool> finishing_{false};
  std::atomic<bool> done_{false};
  std::atomic<bool> duration_reached_{false};
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<std::uint64_t> frames_written_{0};
  std::string error_;  // written by the writer thread before done_
  std::unique_ptr<boost::lockfree::spsc_queue<RecordedFrame, boost::lockfree::capacity<kQueueFrames>>> queue_;
  std::thread writer_;
};

}  // namespace proprio::daemon
