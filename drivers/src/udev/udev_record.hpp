// Internal: reads one hidraw udev_device and its parents into a plain HidrawUdevRecord,
// so everything after this point is pure string parsing.
#pragma once

#include <libudev.h>

#include "proprio/drivers/enumerate.hpp"

namespace proprio::drivers::detail {

HidrawUdevRecord record_from_udev(udev_device* hidraw);

}  // namespace proprio::drivers::detail
