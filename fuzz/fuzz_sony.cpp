// libFuzzer target for every Sony decoder: the first byte selects the parser (or a
// calibration decoder), the rest is the report. Parsers persist across inputs so stream state
// (unwrapping, de-duplication, half-built Move calibration) is fuzzed too. Any crash,
// sanitizer report or broken invariant (a sample count above the report's maximum, a
// non-finite value) is a bug.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <span>

#include "proprio/drivers/sony/ds_calibration.hpp"
#include "proprio/drivers/sony/ds4_parser.hpp"
#include "proprio/drivers/sony/dualsense_parser.hpp"
#include "proprio/drivers/sony/psmove_calibration.hpp"
#include "proprio/drivers/sony/psmove_encoder.hpp"
#include "proprio/drivers/sony/psmove_parser.hpp"
#include "proprio/drivers/sony/psvr_calibration.hpp"
#include "proprio/drivers/sony/psvr_parser.hpp"
#include "proprio/drivers/sony/sony_crc.hpp"

namespace {

using namespace proprio::drivers;
using namespace proprio::drivers::sony;

void check(const ImuParser& parser, ParseError e, const ParsedReport& out, std::size_t max_samples) {
  if (e != ParseError::none && out.count != 0) std::abort();
  if (out.count > max_samples) std::abort();
  for (std::size_t i = 0; i < out.count; ++i) {
    const ImuSample& s = out.samples[i];
    for (int a = 0; a < 3; ++a) {
      if (!std::isfinite(s.acc_mps2[a]) || !std::isfinite(s.gyr_radps[a])) std::abort();
    }
  }
  if (parser.stats().samples < out.count) std::abort();
}

template <typename Parser>
void feed(Parser& parser, std::span<const std::uint8_t> report, std::size_t max_samples) {
  ParsedReport out;
  const ParseError e = parser.parse(report, out);
  check(parser, e, out, max_samples);
}

// Bluetooth reports: half the time the CRC is made valid first, so the fuzzer reaches the
// decoding behind the CRC check instead of only the check.
template <typename Parser>
void feed_bt(Parser& parser, std::span<const std::uint8_t> report, bool fix_crc) {
  if (!fix_crc || report.size() < 5 || report.size() > 128) return feed(parser, report, 1);
  std::array<std::uint8_t, 128> buf{};
  std::memcpy(buf.data(), report.data(), report.size());
  const std::span<std::uint8_t> fixed(buf.data(), report.size());
  crc32_store(kCrcSeedInput, fixed);
  feed(parser, fixed, 1);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Ds4Parser ds4_usb(SonyBus::usb), ds4_bt(SonyBus::bluetooth);
  static DualSenseParser ds_usb(SonyBus::usb), ds_bt(SonyBus::bluetooth);
  static PsMoveParser zcm1(PsMoveModel::zcm1), zcm2(PsMoveModel::zcm2);
  static PsvrParser psvr;
  if (size == 0) return 0;
  const std::span<const std::uint8_t> report(data + 1, size - 1);
  switch (data[0] % 11) {
    case 0: feed(ds4_usb, report, 1); break;
    case 1: feed_bt(ds4_bt, report, (data[0] / 11) % 2 == 1); break;
    case 2: feed(ds_usb, report, 1); break;
    case 3: feed_bt(ds_bt, report, (data[0] / 11) % 2 == 1); break;
    case 4: feed(zcm1, report, 2); break;
    case 5: feed(zcm2, report, 1); break;
    case 6: feed(psvr, report, 2); break;
    case 7: {
      DsCalibrationFields f;
      const auto kind = static_cast<CalibrationReportKind>((data[0] / 11) % 4);
      if (decode_ds_calibration_fields(report, kind, f) == ParseError::none) {
        const DsImuCalibration c = ds_calibration_from_fields(f);
        for (const auto& axis : c.accel) (void)ds_apply_kernel(axis, -32768);
        for (const auto& axis : c.gyro) (void)ds_apply_kernel(axis, 32767);
      }
      break;
    }
    case 8: {
      PsMoveCalibrationAssembler a((data[0] / 11) % 2 ? PsMoveModel::zcm2 : PsMoveModel::zcm1);
      for (std::size_t at = 0; at < report.size(); at += 49) (void)a.add_block(report.subspan(at, std::min<std::size_t>(49, report.size() - at)));
      PsMoveImuCalibration c;
      (void)a.decode(c);
      break;
    }
    case 9: {
      std::array<std::span<const std::uint8_t>, 8> pages{};
      std::size_t n = 0;
      for (std::size_t at = 0; at < report.size() && n < pages.size(); at += 64, ++n)
        pages[n] = report.subspan(at, std::min<std::size_t>(64, report.size() - at));
      PsvrCalibration c;
      (void)decode_psvr_calibration(std::span(pages.data(), n), c);
      break;
    }
    default: {
      // Encoder with fuzzed floats (any bit pattern, NaN and inf included).
      PsMoveZcm1EncodeJob job;
      float values[19] = {};
      std::memcpy(values, report.data(), std::min(sizeof(values), report.size()));
      for (std::size_t s = 0; s < 2; ++s) {
        for (int a = 0; a < 3; ++a) {
          job.samples[s].acc_mps2[a] = values[6 * s + static_cast<std::size_t>(a)];
          job.samples[s].gyr_radps[a] = values[6 * s + 3 + static_cast<std::size_t>(a)];
        }
      }
      for (int a = 0; a < 3; ++a) job.samples[1].mag_uT[a] = values[12 + a];
      job.trigger = {values[15], values[16]};
      std::int64_t t = 0;
      std::memcpy(&t, values + 17, sizeof(t));
      job.samples[1].t_ns = t;
      std::array<std::uint8_t, 49> bytes{};
      job.output = bytes;
      if (job.Run()) feed(zcm1, bytes, 2);
      break;
    }
  }
  return 0;
}
