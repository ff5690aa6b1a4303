#include "proprio/drivers/parser.hpp"

namespace proprio::drivers {

const char* to_string(ParseError e) noexcept {
  switch (e) {
    case ParseError::none: return "ok";
    case ParseError::too_short: return "report is shorter than its layout";
    case ParseError::too_long: return "report is longer than any report with this id";
    case ParseError::wrong_report_id: return "report id is not one this device sends";
    case ParseError::bad_crc: return "Bluetooth CRC32 does not match (corrupted report)";
    case ParseError::not_calibrated: return "IMU report before the device calibration was read";
    case ParseError::bad_value: return "a field holds a value the protocol does not allow";
  }
  return "unknown parse error";
}

}  // namespace proprio::drivers
