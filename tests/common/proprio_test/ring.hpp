// Reading propriod's ring the way the behaviour tests need it: opened with a deadline, frame
// by frame in ring order (proprio_shm_read_next), so what a test measures comes from the
// writer's own stamps and not from when this process happened to be scheduled.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "proprio/shm.h"

namespace proprio::test {

// The ring `name` once propriod has created it (and, with need_frame, published a frame);
// nullptr after `seconds`.
[[nodiscard]] proprio_shm_reader* open_ring(const std::string& name, double seconds, bool need_frame = true);

// The header's nominal rate (a reload may change it: an atomic load).
[[nodiscard]] std::uint32_t publish_rate_hz(const proprio_shm_reader* reader);

// Moves the reader past every frame published so far: the next read_next is a new frame.
void skip_to_newest(proprio_shm_reader* reader);

// The first frame from the reader's position on, in ring order, for which `pred` holds; false
// after `seconds`. Frames the reader fell more than a ring behind for are skipped (added to
// *lost): the frame found is then a later one, so an interval measured to its stamp can only
// come out longer, never shorter.
bool next_frame_where(proprio_shm_reader* reader, const std::function<bool(const proprio_shm_frame&)>& pred,
                      double seconds, proprio_shm_frame& out, std::uint64_t* lost = nullptr);

// Every frame from now on, in ring order, with the writer's stamps.
struct FrameTrace {
  std::vector<std::uint64_t> numbers;
  std::vector<std::int64_t> publish_ns;
  std::uint64_t lost = 0;  // frames the reader fell more than a ring behind for
  // Frame numbers and publish stamps strictly increase.
  [[nodiscard]] bool in_order() const;
  // Writer time from the first frame to the last, and the frames published in it.
  [[nodiscard]] double span_s() const;
  [[nodiscard]] std::uint64_t published() const;
};
// Reads frames until their stamps cover `writer_seconds` (or `deadline_s` of our time pass).
[[nodiscard]] FrameTrace trace_frames(proprio_shm_reader* reader, double writer_seconds, double deadline_s = 60.0);

// The most frames propriod's solver can publish in `span_s` on a `rate_hz` grid, however
// loaded the machine: frame k never goes out before its grid time minus the doorbell window
// (at most one period), and a late solver catches up at most 10 periods before it restarts
// the grid (solver_schedule.hpp). Load only makes frames later, so this bound cannot flake;
// a solver that ignored its rate would break it.
[[nodiscard]] std::uint64_t grid_max_frames(double rate_hz, double span_s);

}  // namespace proprio::test
