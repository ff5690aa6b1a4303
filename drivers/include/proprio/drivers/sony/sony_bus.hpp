// Which link a DualShock 4 / DualSense report came over: the report ids, sizes, offsets,
// calibration field order (DS4) and CRC all depend on it.
#pragma once

#include <cstdint>

namespace proprio::drivers::sony {

enum class SonyBus : std::uint8_t { usb, bluetooth };

}  // namespace proprio::drivers::sony
