// The Watchman radio messages; layout and sources in watchman.hpp.
#include <algorithm>
#include <array>

#include "proprio/drivers/valve/watchman.hpp"

#include "proprio/drivers/valve/valve_config.hpp"

#include "../le.hpp"

namespace proprio::drivers::valve {

namespace {

constexpr std::array<WatchmanVariant, 2> kWatchmanVariants{{
    {"watchman-vive-wand", "HTC Vive wand (Watchman receiver)", 0x2101, WatchmanGeneration::first, false},
    {"watchman-index-controller", "Valve Index controller (Watchman receiver)", 0x2102,
     WatchmanGeneration::second, true},
}};

using detail::le_i16;

float unit_axis(std::int16_t v) noexcept { return std::clamp(static_cast<float>(v) / 32767.0f, -1.0f, 1.0f); }

// Second-generation metadata: bytes after the marker, or -1 for a marker we do not know.
int metadata_size(std::uint8_t marker) noexcept {
  switch (marker) {
    case 0x80: return 1;  // battery (libsurvive)
    case 0x20: return 1;  // libsurvive: "Mode?"
    case 0x30: return 2;  // libsurvive: only zeros seen
    case 0x40: return 1;  // Index captures: 40 01 / 40 09 / 40 0a / 40 13
    case 0x70: return 3;  // Index captures: 70 09 00 00 / 70 0a 00 00
    default: return -1;
  }
}

}  // namespace

const WatchmanVariant* find_watchman_variant(std::string_view name) noexcept {
  for (const auto& v : kWatchmanVariants) {
    if (v.name == name) return &v;
  }
  return nullptr;
}

ImuCalibration default_watchman_calibration() noexcept {
  ImuCalibration cal;
  cal.gyro_range_radps = gyro_range_radps_for_code(3);
  cal.acc_range_mps2 = accel_range_mps2_for_code(2);
  return cal;
}

// Reading position inside one message's payload; `need` says whether n more bytes exist.
struct WatchmanParser::Cursor {
  const std::uint8_t* p;
  std::size_t at;
  std::size_t end;
  [[nodiscard]] bool need(std::size_t n) const noexcept { return end - at >= n; }
  [[nodiscard]] bool more() const noexcept { return at < end; }
};

WatchmanParser::WatchmanParser(const WatchmanVariant& variant, const ImuCalibration& calibration) noexcept
    : variant_(variant), calibration_(calibration), scaler_(calibration) {}

void WatchmanParser::reset() noexcept { state_ = State{}; }

bool WatchmanParser::reconfigure(const ParserConfig& config, std::string& error) {
  ImuCalibration cal = default_watchman_calibration();
  ImuPose pose;
  if (!apply_parser_config(config, cal, pose, error)) return false;
  calibration_ = cal;
  scaler_ = ImuScaler(cal);
  return true;
}

ParseError WatchmanParser::parse(std::span<const std::uint8_t> report, ParsedReport& out) noexcept {
  out.count = 0;
  out.input = {};
  ParseError error = ParseError::none;
  std::size_t messages = 0;
  if (report.empty()) {
    error = ParseError::too_short;
  } else if (report[0] == kWatchmanOneMessageId || report[0] == kWatchmanTwoMessagesId) {
    messages = report[0] == kWatchmanOneMessageId ? 1 : 2;
    const std::size_t size = 1 + messages * kWatchmanMessageSize;
    if (report.size() < size) error = ParseError::too_short;
    if (report.size() > size) error = ParseError::too_long;
  } else if (report[0] == kWatchmanDisconnectId) {
    if (report.size() < 2) error = ParseError::too_short;
    if (report.size() > kWatchmanMaxReportSize) error = ParseError::too_long;
  } else {
    error = ParseError::wrong_report_id;
  }

  State s = state_;
  bool input_changed = false;
  if (error == ParseError::none && messages == 0) {
    // Disconnect: nothing is held any more (a stick left pushed must not keep aiming).
    s.input = InputState{};
    s.pad_touched_last = false;
    s.hand = WatchmanHandState{};
    ++s.disconnects;
    input_changed = true;
  }
  for (std::size_t i = 0; i < messages && error == ParseError::none; ++i) {
    error = parse_message(report.data() + 1 + i * kWatchmanMessageSize, s, out, input_changed);
  }
  if (error != ParseError::none) {
    out.count = 0;
    ++state_.stats.rejected;
    return error;
  }
  ++s.stats.reports;
  s.stats.samples += out.count;
  if (input_changed) {
    out.input = s.input;
    out.input.valid = true;
  }
  state_ = s;
  return ParseError::none;
}

ParseError WatchmanParser::parse_message(const std::uint8_t* m, State& s, ParsedReport& out,
                                         bool& input_changed) const noexcept {
  const std::size_t len = m[1];
  if (len == 0 || len > kWatchmanPayloadSize + 1) return ParseError::bad_value;
  Cursor c{m + 3, 0, len - 1};
  if (!c.more()) return ParseError::none;
  const auto time16 = static_cast<std::uint16_t>((m[0] << 8) | m[2]);

  if (variant_.generation == WatchmanGeneration::first) {
    if ((c.p[0] & 0xe0) != 0xe0) return ParseError::none;  // lightcap only
    std::size_t imu_at = 0;
    const ParseError e = first_gen_event(c, s, imu_at, input_changed, 0);
    if (e == ParseError::none && imu_at != 0) add_imu(c.p + imu_at, time16, s, out);
    return e;
  }

  const std::uint8_t flags = c.p[c.at++];
  if (flags == kWatchmanHeartbeat) return ParseError::none;
  std::size_t imu_at = 0;
  if ((flags & 0x80) != 0) {
    if (!c.need(kWatchmanImuSize)) return ParseError::too_short;
    imu_at = c.at;
    c.at += kWatchmanImuSize;
  }
  ParseError e = ParseError::none;
  bool stop = false;
  if ((flags & 0x40) != 0) {
    if (!c.need(1)) return ParseError::too_short;
    const std::uint8_t marker = c.p[c.at++];
    const int size = metadata_size(marker);
    if (size < 0) {
      ++s.unknown_events;
      stop = true;
    } else {
      if (!c.need(static_cast<std::size_t>(size))) return ParseError::too_short;
      if (marker == 0x80) {
        apply_battery(c.p[c.at], s);
        input_changed = true;
      }
      c.at += static_cast<std::size_t>(size);
    }
  }
  if (!stop && (flags & 0x20) != 0) {
    if (!c.need(1)) return ParseError::too_short;
    const std::uint8_t input_flags = c.p[c.at++];
    if ((input_flags & 0xf0) != 0xf0) {
      ++s.unknown_events;
    } else {
      e = input_event(input_flags, true, c, s);
      if (e == ParseError::none) input_changed = true;
    }
  }
  // Whatever follows is lightcap (flag 0x10) and is skipped.
  if (e == ParseError::none && imu_at != 0) add_imu(c.p + imu_at, time16, s, out);
  return e;
}

// One first-generation event at c.at (its first byte is 111xxxxx); a battery status may be
// followed by one more event (libsurvive read_event; the capture has `e1 00 e8 <imu>`).
ParseError WatchmanParser::first_gen_event(Cursor& c, State& s, std::size_t& imu_at, bool& input_changed,
                                           int depth) const noexcept {
  const std::uint8_t flags = c.p[c.at];
  if (flags == kWatchmanHeartbeat || (flags & 0xe0) != 0xe0) return ParseError::none;
  ++c.at;
  if ((flags & 0x10) != 0) {
    const ParseError e = input_event(flags, false, c, s);
    if (e != ParseError::none) return e;
    input_changed = true;
  } else {
    if ((flags & 0x06) != 0) {
      ++s.unknown_events;  // libsurvive: unknown status event, the rest cannot be located
      return ParseError::none;
    }
    if ((flags & 0x01) != 0) {
      if (!c.need(1)) return ParseError::too_short;
      apply_battery(c.p[c.at++], s);
      input_changed = true;
      if (depth == 0 && c.more()) return first_gen_event(c, s, imu_at, input_changed, depth + 1);
      return ParseError::none;
    }
  }
  if ((flags & 0x08) != 0) {
    if (!c.need(kWatchmanImuSize)) return ParseError::too_short;
    imu_at = c.at;
    c.at += kWatchmanImuSize;
  }
  return ParseError::none;
}

// Input data after an input-flags byte: buttons, trigger, motion, then (second generation,
// bit 0x08) the touch/force block; with bits 0..2 clear the touch/force block alone.
ParseError WatchmanParser::input_event(std::uint8_t flags, bool bit3_is_touch_force, Cursor& c,
                                       State& s) const noexcept {
  InputState& in = s.input;
  bool touch_force = false;
  if ((flags & 0x07) != 0) {
    if ((flags & 0x01) != 0) {
      if (!c.need(1)) return ParseError::too_short;
      in.buttons = (in.buttons & ~0xffu) | c.p[c.at++];
      if (!variant_.has_thumbstick) in.axes[3] = (in.buttons & kWatchmanGripOrA) != 0 ? 1.0f : 0.0f;
    }
    if ((flags & 0x04) != 0) {
      if (!c.need(1)) return ParseError::too_short;
      in.axes[2] = static_cast<float>(c.p[c.at++]) / 255.0f;
    }
    if ((flags & 0x02) != 0) {
      if (!c.need(4)) return ParseError::too_short;
      const float x = unit_axis(le_i16(c.p + c.at));
      const float y = unit_axis(le_i16(c.p + c.at + 2));
      c.at += 4;
      // The Index stick and trackpad share this event; the touch bit says which one moved.
      const bool touched = (in.buttons & kWatchmanTrackpadTouch) != 0;
      const bool pad = !variant_.has_thumbstick || touched || s.pad_touched_last;
      in.axes[pad ? 4 : 0] = x;
      in.axes[pad ? 5 : 1] = y;
      s.pad_touched_last = touched;
    }
    touch_force = bit3_is_touch_force && (flags & 0x08) != 0 && c.more() && c.p[c.at] == kWatchmanTouchForceType;
  } else {
    if (!c.need(1)) return ParseError::too_short;
    if (c.p[c.at] != kWatchmanTouchForceType) {
      ++s.unknown_events;  // libsurvive: unknown gen-two event
      c.at = c.end;
      return ParseError::none;
    }
    touch_force = true;
  }
  if (touch_force) {
    if (!c.need(kWatchmanTouchForceSize)) return ParseError::too_short;
    const std::uint8_t* b = c.p + c.at;
    in.buttons = (in.buttons & ~0xff00u) | (static_cast<std::uint32_t>(b[1]) << 8);
    for (std::size_t i = 0; i < 4; ++i) s.hand.finger_proximity[i] = static_cast<float>(b[2 + i]) / 255.0f;
    in.axes[3] = static_cast<float>(b[6]) / 255.0f;
    s.hand.trackpad_force = static_cast<float>(b[7]) / 255.0f;
    c.at += kWatchmanTouchForceSize;
  }
  return ParseError::none;
}

void WatchmanParser::apply_battery(std::uint8_t b, State& s) noexcept {
  const int percent = b & 0x7f;
  s.hand.charging = (b & 0x80) != 0;
  if (percent != 0 || s.hand.charging) s.input.battery = static_cast<float>(std::min(percent, 100)) / 100.0f;
}

void WatchmanParser::add_imu(const std::uint8_t* p, std::uint16_t time16, State& s, ParsedReport& out) const noexcept {
  const std::uint32_t raw = (static_cast<std::uint32_t>(time16) << 16) | (static_cast<std::uint32_t>(p[0]) << 8);
  std::int64_t t = s.ticks.started() ? s.ticks.peek_ticks(raw) : static_cast<std::int64_t>(raw);
  const std::int64_t step = t - s.newest_ticks;
  const bool jump = s.started && (step > kRestartTicks || step < -kRestartTicks);
  if (s.started && step <= 0 && !jump) {
    ++s.stats.duplicates;  // a message the radio delivered again
    return;
  }
  if (out.count >= kMaxSamplesPerReport) return;  // cannot happen: one sample per message

  const TickPeriod period = s.ticks.period();
  if (jump) {
    s.ticks.reset();
    t = s.ticks.update_ticks(raw);
    s.epoch_offset_ns = s.last_t_ns + ticks_to_ns(kWatchmanPeriodTicks, period) - ticks_to_ns(t, period);
    s.seq += 1;  // the gap across a jump is unknown; count no loss
    ++s.clock_jumps;
  } else if (s.started) {
    const std::int64_t periods = std::max<std::int64_t>(1, (t - s.newest_ticks + kWatchmanPeriodTicks / 2) / kWatchmanPeriodTicks);
    s.stats.lost += static_cast<std::uint64_t>(periods - 1);
    s.seq += static_cast<std::uint64_t>(periods);
    s.ticks.update_ticks(raw);
  } else {
    s.ticks.update_ticks(raw);
  }
  s.started = true;
  s.newest_ticks = t;

  ImuSample& sample = out.samples[out.count++];
  sample.t_ns = ticks_to_ns(t, period) + s.epoch_offset_ns;
  s.last_t_ns = sample.t_ns;
  sample.seq = s.seq;
  scaler_.apply(glm::vec3(le_i16(p + 1), le_i16(p + 3), le_i16(p + 5)),
                glm::vec3(le_i16(p + 7), le_i16(p + 9), le_i16(p + 11)), sample);
}

}  // namespace proprio::drivers::valve
