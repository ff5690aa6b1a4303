// Valve Watchman radio receiver (28de:2101 with a Vive wand, 28de:2102 with an Index
// controller): EP 0x81 input reports that carry radio messages from the controller.
//
// Reports (Monado src/xrt/drivers/vive/vive_protocol.h, libsurvive src/driver_vive.c
// survive_data_cb; checked against the usbmon captures in shared/data/hid/valve-*/watchman-*):
//   0x23, 30 bytes: one message;  0x24, 59 bytes: two messages;
//   0x26: the controller disconnected / turned off (Monado VIVE_CONTROLLER_DISCONNECT_REPORT_ID,
//         libsurvive "turning off"); the capture holds `26 01`.
// Message, 29 bytes: {time_hi, len, time_lo, payload[26]}. `len` counts time_lo and the payload
// bytes in use, so the payload is len - 1 bytes; the rest of the 26 is stale radio buffer.
// time_hi:time_lo are bits 16..31 of the controller's 48 MHz clock.
//
// Payload, first generation (Vive wand; Monado vive_controller_decode_watchmanv1, libsurvive
// read_event): a first byte 111xxxxx starts an event, anything else is lightcap data:
//   0xe2: heartbeat, nothing else follows;
//   1111 I t m b: input. b: buttons byte, t: trigger byte, m: int16 x, y (4 bytes), in that
//     order; with t,m,b all clear a 0xA1 touch/force block follows instead;
//   1110 I ? ? c: status; c: battery byte, then possibly one more event; ? set: unknown;
//   I (0x08): a 13-byte IMU sample follows the event's data.
// Payload, second generation (Index controller; libsurvive handle_watchman_v2): a flags byte
//   0xe2: heartbeat;  otherwise bit 0x80 IMU sample, 0x40 metadata, 0x20 input, 0x10 lightcap,
//   in that order. Metadata: a marker byte, then 0x80: battery byte, 0x20: 1 byte, 0x30: 2 bytes
//   (libsurvive), 0x40: 1 byte and 0x70: 3 bytes (seen in the Index captures, always followed by
//   lightcap; every known marker is one byte per bit of its high nibble). Input: an input-flags
//   byte 1111 F t m b as above (b, t, m in that order; F with a following 0xA1: the touch/force
//   block, Monado decode_watchmanv2), or 1111 0000 + the 0xA1 block.
// IMU sample, 13 bytes: time byte (clock bits 8..15), int16 acc[3], int16 gyro[3], little-endian
//   (Monado struct watchman_imu_sample, libsurvive read_imu_data). Sample time is
//   time_hi:time_lo:time byte:00 in 48 MHz ticks.
// Touch/force block, 8 bytes: 0xA1, touched buttons, proximity of middle, ring, pinky and index
//   finger, squeeze force, trackpad force (Monado struct watchman_touch_force).
// Battery byte: bit 7 charging, bits 0..6 percent (Monado VIVE_CONTROLLER_BATTERY_*).
// Lightcap (optical sensor) data is skipped.
//
// Output: unique IMU samples oldest first, SI in the IMU chip's frame, exactly like the wired
// Valve parser (valve_imu.hpp): acc = raw * range / 32768 * acc_scale - acc_bias, same for the
// gyro; the IMU pose from the config is left to fusion. Time: the 32-bit sample time unwrapped
// to 64-bit ticks (TickUnwrapper), then ns. The radio carries no sequence number: a sample no
// newer than the newest one is a duplicate; `seq` counts 4 ms periods, so a time gap of k
// periods counts k - 1 lost samples. A step of more than kRestartTicks (1 s) either way is a
// clock discontinuity, not radio loss: both Index captures open with a few messages on an old
// time base (6 s before the stream in the buttons recording; across the protocol switch in the
// other, a 32-bit step that reads as 18 s back). A new epoch starts there, one nominal period after the last
// sample, so t_ns never goes backwards and never leaps.
//
// Input (InputState, the full state accumulated over messages; valid only in reports that
// changed it, and a 0x26 report releases everything):
//   buttons bits 0..7: the buttons byte as sent (WatchmanButton), bits 8..15: the touch byte of
//   the touch/force block (Index: WatchmanTouch);
//   axes: [0],[1] thumbstick x, y (Index: the motion event while the trackpad is not touched),
//   [2] trigger 0..1, [3] grip (Index: squeeze force 0..1; wand: grip button 0/1),
//   [4],[5] trackpad x, y (wand: always; Index: while the trackpad-touch bit is set, and the
//   one event after it clears, as in Monado's index_update_inputs); sticks and pads -1..1;
//   battery 0..1 (a 0 % reading while not charging stays unknown, as libsurvive does).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include <glm/vec3.hpp>

#include "proprio/drivers/parser.hpp"
#include "proprio/drivers/unwrap.hpp"
#include "proprio/drivers/valve/valve_imu.hpp"

namespace proprio::drivers::valve {

inline constexpr std::uint8_t kWatchmanOneMessageId = 0x23;
inline constexpr std::uint8_t kWatchmanTwoMessagesId = 0x24;
inline constexpr std::uint8_t kWatchmanDisconnectId = 0x26;
inline constexpr std::size_t kWatchmanMessageSize = 29;
inline constexpr std::size_t kWatchmanPayloadSize = 26;
inline constexpr std::size_t kWatchmanOneMessageReportSize = 1 + kWatchmanMessageSize;       // 30
inline constexpr std::size_t kWatchmanTwoMessagesReportSize = 1 + 2 * kWatchmanMessageSize;  // 59
inline constexpr std::size_t kWatchmanMaxReportSize = 64;  // full-speed interrupt packet
inline constexpr std::size_t kWatchmanImuSize = 13;
inline constexpr std::size_t kWatchmanTouchForceSize = 8;
inline constexpr std::uint8_t kWatchmanTouchForceType = 0xa1;
inline constexpr std::uint8_t kWatchmanHeartbeat = 0xe2;
// 4 ms: both captures step by 191 744..193 280 ticks (750..755 x 256, the time byte's unit).
inline constexpr std::int64_t kWatchmanPeriodTicks = 192'000;

// InputState::buttons bits 0..7 (Monado vive_protocol.h VIVE_CONTROLLER_BUTTON_* for the wand,
// button_index_map in vive_controller_device_index_update_inputs for the Index controller).
enum WatchmanButton : std::uint32_t {
  kWatchmanTrigger = 1u << 0,        // trigger click
  kWatchmanTrackpadTouch = 1u << 1,  // thumb on the trackpad
  kWatchmanThumbClick = 1u << 2,     // wand: trackpad click; Index: thumbstick click
  kWatchmanSystem = 1u << 3,         // system button
  kWatchmanGripOrA = 1u << 4,        // wand: grip; Index: A
  kWatchmanMenuOrB = 1u << 5,        // wand: menu; Index: B
};
// InputState::buttons bits 8..15: the touch byte (libsurvive handle_input, Monado
// touched_button_index_map).
enum WatchmanTouch : std::uint32_t {
  kWatchmanTouchTrigger = 1u << 8,
  kWatchmanTouchSystem = 1u << 11,
  kWatchmanTouchA = 1u << 12,
  kWatchmanTouchB = 1u << 13,
  kWatchmanTouchThumbstick = 1u << 14,
};

enum class WatchmanGeneration : std::uint8_t { first, second };

struct WatchmanVariant {
  std::string_view name;  // parser name
  std::string_view product;
  std::uint16_t pid;
  WatchmanGeneration generation;
  bool has_thumbstick;  // Index: the motion event is stick or trackpad; wand: trackpad only
};

[[nodiscard]] const WatchmanVariant* find_watchman_variant(std::string_view name) noexcept;
// Both receivers answered the range report with 01 03 02: +-2000 deg/s, +-8 g.
[[nodiscard]] ImuCalibration default_watchman_calibration() noexcept;

// What the Index touch/force block says beyond InputState.
struct WatchmanHandState {
  std::array<float, 4> finger_proximity{};  // middle, ring, pinky, index: 0 (far) .. 1
  float trackpad_force = 0.0f;              // 0..1
  bool charging = false;
};

class WatchmanParser final : public ImuParser {
 public:
  WatchmanParser(const WatchmanVariant& variant, const ImuCalibration& calibration) noexcept;

  // too_short / too_long: not 30 bytes (0x23) or 59 (0x24); wrong_report_id; too_short also
  // when an event runs past its message's length; bad_value for a length byte of 0 or above 27.
  ParseError parse(std::span<const std::uint8_t> report, ParsedReport& out) noexcept override;
  void reset() noexcept override;
  [[nodiscard]] const ParseStats& stats() const noexcept override { return state_.stats; }
  // The receiver's range reply and config, read in the background after streaming began
  // (valve_protocol.hpp kStartupWatchman): the calibration becomes default_watchman_calibration()
  // with `config` applied as make_parser applies it (valve_config.hpp apply_parser_config); the
  // stream state is kept. A refused config changes nothing.
  bool reconfigure(const ParserConfig& config, std::string& error) override;

  [[nodiscard]] const WatchmanVariant& variant() const noexcept { return variant_; }
  [[nodiscard]] const ImuCalibration& calibration() const noexcept { return calibration_; }
  [[nodiscard]] const WatchmanHandState& hand() const noexcept { return state_.hand; }
  // Messages whose rest could not be read (unknown event, status or metadata marker): what
  // came before in the message was used, the rest skipped, as libsurvive does.
  [[nodiscard]] std::uint64_t unknown_events() const noexcept { return state_.unknown_events; }
  [[nodiscard]] std::uint64_t disconnects() const noexcept { return state_.disconnects; }
  [[nodiscard]] std::uint64_t clock_jumps() const noexcept { return state_.clock_jumps; }

 private:
  // Everything a report may change, copied and committed whole so a rejected report
  // changes nothing.
  struct State {
    TickUnwrapper ticks{32, TickPeriod::from_hz(kTickHz)};
    bool started = false;
    std::int64_t newest_ticks = 0;
    std::int64_t epoch_offset_ns = 0;
    std::int64_t last_t_ns = 0;
    std::uint64_t seq = 0;
    InputState input{};
    bool pad_touched_last = false;
    WatchmanHandState hand{};
    std::uint64_t unknown_events = 0;
    std::uint64_t disconnects = 0;
    std::uint64_t clock_jumps = 0;
    ParseStats stats{};
  };
  struct Cursor;

  ParseError parse_message(const std::uint8_t* m, State& s, ParsedReport& out, bool& input_changed) const noexcept;
  ParseError first_gen_event(Cursor& c, State& s, std::size_t& imu_at, bool& input_changed,
                             int depth) const noexcept;
  ParseError input_event(std::uint8_t flags, bool bit3_is_touch_force, Cursor& c, State& s) const noexcept;
  static void apply_battery(std::uint8_t b, State& s) noexcept;
  void add_imu(const std::uint8_t* p, std::uint16_t time16, State& s, ParsedReport& out) const noexcept;

  WatchmanVariant variant_;
  ImuCalibration calibration_;
  ImuScaler scaler_;
  State state_{};
};

}  // namespace proprio::drivers::valve
