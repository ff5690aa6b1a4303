// Add/remove events for hidraw nodes from udev (a netlink socket). fd() is pollable, so
// the daemon waits on it together with its other fds; receive() never blocks.
#pragma once

#include <memory>
#include <string>

#include "proprio/drivers/enumerate.hpp"

namespace proprio::drivers {

class UdevMonitor {
 public:
  // nullptr and a one-line reason when udev is unavailable (containers without /run/udev).
  static std::unique_ptr<UdevMonitor> open(std::string& error);
  ~UdevMonitor();
  UdevMonitor(const UdevMonitor&) = delete;
  UdevMonitor& operator=(const UdevMonitor&) = delete;

  // Becomes readable (POLLIN) when an event is pending.
  [[nodiscard]] int fd() const noexcept;
  // Takes one pending add/remove event; false when none is pending. Other actions
  // ("change", "bind") are consumed and skipped.
  bool receive(HotplugEvent& out);

 private:
  struct Impl;
  explicit UdevMonitor(std::unique_ptr<Impl> impl) noexcept;
  std::unique_ptr<Impl> impl_;
};

}  // namespace proprio::drivers
