#include "proprio/drivers/fake/index_encoder.hpp"

#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>
#include <zlib.h>

namespace proprio::drivers::fake {

namespace {

void put_le16(std::uint8_t* p, std::int16_t v) {
  const auto u = static_cast<std::uint16_t>(v);
  p[0] = static_cast<std::uint8_t>(u & 0xFF);
  p[1] = static_cast<std::uint8_t>(u >> 8);
}

void put_le32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>((v >> (8 * i)) & 0xFF);
}

std::int16_t to_i16(std::int32_t c) {
  return static_cast<std::int16_t>(c < -32768 ? -32768 : c > 32767 ? 32767 : c);
}

// Smallest MPU-6500 code whose range covers `range` (of 4: codes 0..3).
std::uint8_t code_for(float range, float base) {
  for (std::uint8_t code = 0; code < 3; ++code)
    if (range <= base * static_cast<float>(1 << code) * 1.001f) return code;
  return 3;
}

nlohmann::json vec(const glm::vec3& v) { return nlohmann::json::array({v.x, v.y, v.z}); }

}  // namespace

IndexImuEncoder::IndexImuEncoder(const IndexStreamConfig& config) noexcept
    : config_(config), ticks_(config.first_ticks), seq_(config.first_seq),
      slot_(static_cast<std::uint8_t>(config.first_slot % 3)) {
  if (config_.pattern_length == 0 || config_.pattern_length > config_.samples_per_report.size())
    config_.pattern_length = 1;
  for (auto& n : config_.samples_per_report)
    if (n == 0 || n > 3) n = 1;  // a report can only carry 3 new samples
  // Before the first sample the ring holds samples from seconds ago (see stale_report).
  for (std::uint8_t i = 0; i < 3; ++i) {
    Slot& s = ring_[i];
    s.ticks = ticks_ - 10u * static_cast<std::uint32_t>(kIndexTickHz) + i * config_.ticks_per_sample;
    s.seq = static_cast<std::uint8_t>(seq_ + 100 + i);
    s.acc = {0, 0, 8192};
  }
}

bool IndexImuEncoder::push(const SynthSample& s, std::span<std::uint8_t, kIndexImuReportSize> report) noexcept {
  Slot& slot = ring_[slot_];
  for (std::size_t i = 0; i < 3; ++i) {
    slot.acc[i] = to_i16(s.acc_counts[i]);
    slot.gyr[i] = to_i16(s.gyr_counts[i]);
  }
  slot.ticks = ticks_;
  slot.seq = seq_;
  ticks_ += config_.ticks_per_sample;  // u32 wrap is the device's
  seq_ = static_cast<std::uint8_t>(seq_ + 1);
  slot_ = static_cast<std::uint8_t>((slot_ + 1) % 3);
  // A running device's ring is full before the host reads it: the first report after the
  // stale one carries three new samples.
  if (filled_ < 3) ++filled_;
  if (++pending_ < config_.samples_per_report[pattern_pos_] || filled_ < 3) return false;
  pending_ = 0;
  pattern_pos_ = static_cast<std::uint8_t>((pattern_pos_ + 1) % config_.pattern_length);
  write(report, ring_);
  return true;
}

void IndexImuEncoder::stale_report(std::span<std::uint8_t, kIndexImuReportSize> report) const noexcept {
  std::array<Slot, 3> old = ring_;
  for (Slot& s : old) {
    s.ticks -= 20u * static_cast<std::uint32_t>(kIndexTickHz);  // ~20 s before the stream
    s.seq = static_cast<std::uint8_t>(s.seq + 77);
  }
  write(report, old);
}

void IndexImuEncoder::write(std::span<std::uint8_t, kIndexImuReportSize> report,
                            const std::array<Slot, 3>& ring) const noexcept {
  report[0] = 0x20;
  for (std::size_t i = 0; i < 3; ++i) {
    std::uint8_t* p = report.data() + 1 + 17 * i;
    for (std::size_t k = 0; k < 3; ++k) put_le16(p + 2 * k, ring[i].acc[k]);
    for (std::size_t k = 0; k < 3; ++k) put_le16(p + 6 + 2 * k, ring[i].gyr[k]);
    put_le32(p + 12, ring[i].ticks);
    p[16] = ring[i].seq;
  }
}

std::vector<std::uint8_t> index_range_report(const ImuModel& model) {
  std::vector<std::uint8_t> r(64, 0);
  r[0] = 0x01;
  r[1] = code_for(model.gyr.range() * 57.29578f, 250.0f);
  r[2] = code_for(model.acc.range() / kGravity_mps2, 2.0f);
  return r;
}

std::string index_config_json(const ImuModel& model, std::string_view device_class, std::string_view serial) {
  const glm::mat3 R = glm::mat3_cast(model.T_device_imu.orientation);
  nlohmann::json j;
  j["device_class"] = std::string(device_class);
  j["device_serial_number"] = std::string(serial);
  j["device_vid"] = 0x28de;
  j["device_pid"] = 0x2300;
  j["imu"] = {{"acc_bias", vec(model.acc.bias)},  {"acc_scale", vec(glm::vec3{1.0f})},
              {"gyro_bias", vec(model.gyr.bias)}, {"gyro_scale", vec(glm::vec3{1.0f})},
              {"plus_x", vec(R[0])},              {"plus_z", vec(R[2])},
              {"position", vec(model.T_device_imu.position_m)}};
  return j.dump(3);
}

std::vector<std::vector<std::uint8_t>> index_config_chunks(const std::string& json) {
  uLongf size = compressBound(static_cast<uLong>(json.size()));
  std::vector<std::uint8_t> z(size);
  compress2(z.data(), &size, reinterpret_cast<const Bytef*>(json.data()), static_cast<uLong>(json.size()), 9);
  z.resize(size);
  std::vector<std::vector<std::uint8_t>> out;
  // 0x10 starts the read; its payload as a real Index HMD replied (control.txt capture).
  std::vector<std::uint8_t> start(64, 0);
  start[0] = 0x10;
  start[1] = 0x0c;
  start[2] = 0x1f;
  out.push_back(start);
  for (std::size_t at = 0;; at += 62) {
    std::vector<std::uint8_t> chunk(64, 0);
    chunk[0] = 0x11;
    const std::size_t n = at < z.size() ? std::min<std::size_t>(62, z.size() - at) : 0;
    chunk[1] = static_cast<std::uint8_t>(n);
    std::copy_n(z.begin() + static_cast<std::ptrdiff_t>(at), n, chunk.begin() + 2);
    out.push_back(chunk);
    if (n == 0) break;
  }
  return out;
}

}  // namespace proprio::drivers::fake
