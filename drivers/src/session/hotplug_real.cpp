// The wiring of HotplugManager to real devices: hidapi transports and a udev scan.
#include "proprio/drivers/hidapi_transport.hpp"
#include "proprio/drivers/hotplug.hpp"

namespace proprio::drivers {

HotplugManager::TransportFactory hidapi_transport_factory() {
  return [](const DeviceIdentity& identity, std::string& error) -> std::unique_ptr<HidTransport> {
    return HidapiTransport::open(identity, error);
  };
}

bool add_present_devices(HotplugManager& manager, std::int64_t now_ns, std::string& error) {
  const std::vector<HidrawUdevRecord> records = enumerate_hidraw(error);
  if (!error.empty()) return false;
  for (const HidrawUdevRecord& record : records) {
    HotplugEvent event;
    std::string why;
    if (!parse_hidraw_record(record, event.info, why)) continue;  // not a USB/BT HID node
    manager.handle(event, now_ns);
  }
  return true;
}

}  // namespace proprio::drivers
