// libudev monitor on subsystem "hidraw", events as processed by udevd (so rules, and
// with them permissions, are already applied when "add" arrives).
#include "proprio/drivers/udev_monitor.hpp"

#include <string_view>

#include "udev_record.hpp"

namespace proprio::drivers {

struct UdevMonitor::Impl {
  udev* ctx = nullptr;
  udev_monitor* mon = nullptr;
  ~Impl() {
    if (mon != nullptr) udev_monitor_unref(mon);
    if (ctx != nullptr) udev_unref(ctx);
  }
};

UdevMonitor::UdevMonitor(std::unique_ptr<Impl> impl) noexcept : impl_(std::move(impl)) {}
UdevMonitor::~UdevMonitor() = default;

std::unique_ptr<UdevMonitor> UdevMonitor::open(std::string& error) {
  auto impl = std::make_unique<Impl>();
  impl->ctx = udev_new();
  if (impl->ctx != nullptr) impl->mon = udev_monitor_new_from_netlink(impl->ctx, "udev");
  if (impl->mon == nullptr || udev_monitor_filter_add_match_subsystem_devtype(impl->mon, "hidraw", nullptr) < 0 ||
      udev_monitor_enable_receiving(impl->mon) < 0) {
    error = "cannot watch for device hotplug: udev monitor unavailable (no udevd running?)";
    return nullptr;
  }
  error.clear();
  return std::unique_ptr<UdevMonitor>(new UdevMonitor(std::move(impl)));
}

int UdevMonitor::fd() const noexcept { return udev_monitor_get_fd(impl_->mon); }

bool UdevMonitor::receive(HotplugEvent& out) {
  // The netlink socket is non-blocking in libudev: receive_device returns nullptr when empty.
  while (udev_device* dev = udev_monitor_receive_device(impl_->mon)) {
    const char* action_c = udev_device_get_action(dev);
    const std::string_view action = action_c != nullptr ? action_c : "";
    bool taken = false;
    if (action == "add" || action == "remove") {
      out = HotplugEvent{};
      out.action = action == "add" ? HotplugEvent::Action::add : HotplugEvent::Action::remove;
      const HidrawUdevRecord record = detail::record_from_udev(dev);
      std::string error;
      if (!parse_hidraw_record(record, out.info, error)) {
        // A removed node has no parents left; its devnode is all the manager needs.
        out.info.devnode = record.devnode;
        out.info.syspath = record.syspath;
      }
      taken = out.action == HotplugEvent::Action::remove || !out.info.devnode.empty();
    }
    udev_device_unref(dev);
    if (taken) return true;
  }
  return false;
}

}  // namespace proprio::drivers
