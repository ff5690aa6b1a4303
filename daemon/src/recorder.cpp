#include "proprio/daemon/recorder.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <vector>

#include "proprio/ik/io/bvh_writer.hpp"
#include "proprio/ik/io/sparse_csv.hpp"

namespace proprio::daemon {

bool parse_record_format(const std::string& text, RecordFormat& out) {
  if (text == "joints-csv") {
    out = RecordFormat::joints_csv;
    return true;
  }
  if (text == "bvh") {
    out = RecordFormat::bvh;
    return true;
  }
  return false;
}

std::unique_ptr<Recorder> Recorder::open(int fd, RecordFormat format, double seconds, std::string& error) {
  const auto refuse = [&](const std::string& why) -> std::unique_ptr<Recorder> {
    error = why;
    if (fd >= 0) ::close(fd);
    return nullptr;
  };
  if (fd < 0) return refuse("record needs the output file passed with the request (SCM_RIGHTS); use `proprio record --out FILE`");
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags < 0 || (flags & O_ACCMODE) == O_RDONLY) return refuse("the passed file is not open for writing");
  struct stat st {};
  if (::fstat(fd, &st) != 0) return refuse(std::string("cannot stat the passed file: ") + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) return refuse("the passed file is a directory");
  if (format == RecordFormat::bvh &&
      (!S_ISREG(st.st_mode) || (flags & O_APPEND) != 0 || ::lseek(fd, 0, SEEK_CUR) < 0)) {
    return refuse("bvh needs a regular, seekable file (its frame count is written at the end); "
                  "pipes and terminals can take --format joints-csv");
  }
  std::unique_ptr<Recorder> r(new Recorder(fd, format, seconds));
  r->queue_ = std::make_unique<boost::lockfree::spsc_queue<RecordedFrame, boost::lockfree::capacity<kQueueFrames>>>();
  r->writer_ = std::thread([p = r.get()] { p->writer_loop(); });
  return r;
}

Recorder::Recorder(int fd, RecordFormat format, double seconds) : fd_(fd), format_(format), seconds_(seconds) {}

Recorder::~Recorder() {
  finishing_.store(true);
  if (writer_.joinable()) writer_.join();
}

void Recorder::begin(const std::array<glm::vec3, ik::kBoneCount>& rest_model_m, double frame_time_s,
                     bool measured) noexcept {
  if (begun_.load(std::memory_order_relaxed)) return;
  rest_model_m_ = rest_model_m;
  frame_time_s_ = frame_time_s > 0.0 ? frame_time_s : 0.002;
  measured_frame_time_ = measured;
  begun_.store(true, std::memory_order_release);
}

bool Recorder::push(const RecordedFrame& frame, bool wait) noexcept {
  while (!queue_->push(frame)) {
    if (!wait || finishing_.load(std::memory_order_relaxed)) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    std::this_thread::yield();  // deterministic replay: the writer makes room
  }
  return true;
}

void Recorder::writer_loop() {
  while (!begun_.load(std::memory_order_acquire) && !finishing_.load()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  std::FILE* out = ::fdopen(fd_, "w");
  if (out == nullptr) {
    error_ = std::string("cannot write the passed file: ") + std::strerror(errno);
    ::close(fd_);
    while (!finishing_.load()) queue_->consume_all([](const RecordedFrame&) {});
    done_.store(true);
    return;
  }
  static thread_local std::vector<char> buffer(1 << 16);
  std::setvbuf(out, buffer.data(), _IOFBF, buffer.size());
  long count_field = -1;
  if (begun_.load(std::memory_order_acquire)) {
    if (format_ == RecordFormat::joints_csv) {
      ik::io::WriteJointHeader(out);
    } else {
      const long start = std::ftell(out);
      const long rel = ik::io::WriteBvhHeader(out, rest_model_m_, frame_time_s_);
      if (start >= 0 && rel >= 0) count_field = start + rel;
    }
  }
  std::int64_t last_key = INT64_MIN;
  double first_time_s = -1.0, last_time_s = 0.0;
  std::uint64_t written = 0;
  std::array<double, ik::io::kBvhChannelCount> channels{};
  const auto write = [&](const RecordedFrame& f) {
    if (f.key <= last_key || duration_reached_.load(std::memory_order_relaxed)) return;
    if (first_time_s < 0.0) first_time_s = f.time_s;
    if (seconds_ > 0.0 && f.time_s - first_time_s >= seconds_ - 1e-9) {
      duration_reached_.store(true);
      return;
    }
    last_key = f.key;
    last_time_s = f.time_s;
    if (format_ == RecordFormat::joints_csv) {
      ik::io::WriteJointRow(out, static_cast<int>(f.key), f.time_s, f.body, f.diag);
    } else {
      ik::io::BvhFrameJob job{&rest_model_m_, &f.body.joints_world, channels};
      if (!job.Run()) return;
      ik::io::WriteBvhFrame(out, channels);
    }
    ++written;
    frames_written_.store(written, std::memory_order_relaxed);
  };
  for (;;) {
    const bool finishing = finishing_.load();  // read before draining: nothing is pushed after it
    if (queue_->consume_all(write) == 0) {
      if (finishing) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  if (std::fflush(out) != 0 || std::ferror(out)) error_ = std::string("writing failed: ") + std::strerror(errno);
  if (format_ == RecordFormat::bvh && count_field >= 0 && error_.empty()) {
    const auto field = ik::io::BvhFrameCountField(written);
    if (::pwrite(fd_, field.data(), field.size(), count_field) != static_cast<ssize_t>(field.size())) {
      error_ = std::string("cannot write the BVH frame count: ") + std::strerror(errno);
    }
    if (measured_frame_time_ && written > 1 && error_.empty()) {
      const auto time = ik::io::BvhFrameTimeField((last_time_s - first_time_s) / static_cast<double>(written - 1));
      const off_t at = count_field + static_cast<off_t>(ik::io::kBvhFrameTimeOffset);
      if (::pwrite(fd_, time.data(), time.size(), at) != static_cast<ssize_t>(time.size())) {
        error_ = std::string("cannot write the BVH frame time: ") + std::strerror(errno);
      }
    }
  }
  if (std::fclose(out) != 0 && error_.empty()) error_ = std::string("closing failed: ") + std::strerror(errno);
  frames_written_.store(written);
  done_.store(true);
}

}  // namespace proprio::daemon
