// `proprio devices`: what is plugged in, what each device is, and what is wrong with it,
// as one line a person can act on. The decisions live in drivers/diagnose.hpp (pure,
// unit-tested); this file only gathers inputs (udev, access checks, rule files) and prints.
// When propriod runs, its own view comes first (the `devices` control command: slot, role,
// state, reports, rate, flags, last error), then the local hidraw diagnosis.
// Exit code: 0 when at least one supported device is ready (here or in propriod), 1 otherwise.
#include <poll.h>
#include <unistd.h>

#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "command.hpp"
#include "proprio/daemon/control.hpp"
#include "proprio/drivers/diagnose.hpp"
#include "proprio/drivers/enumerate.hpp"
#include "proprio/drivers/libusb_transport.hpp"
#include "proprio/drivers/udev_monitor.hpp"

namespace {

namespace pd = proprio::drivers;

struct Row {
  pd::EnumeratedDevice device;
  pd::Diagnosis diagnosis;
};

const char* status_word(pd::Verdict v) {
  switch (v) {
    case pd::Verdict::ready: return "ready";
    case pd::Verdict::no_permission: return "no access";
    case pd::Verdict::gone: return "gone";
    case pd::Verdict::no_decoder: return "no decoder";
    case pd::Verdict::other_function: return "other function";
    case pd::Verdict::unsupported: return "unsupported";
  }
  return "?";
}

bool shown(const Row& r, bool all) {
  return all || (r.diagnosis.verdict != pd::Verdict::unsupported && r.diagnosis.verdict != pd::Verdict::other_function);
}

void print_row(const Row& r) {
  const pd::HidrawInfo& i = r.device.info;
  const std::string product = r.device.entry != nullptr ? std::string(r.device.entry->product) : i.hid_name;
  const std::string parser = r.device.entry != nullptr && !r.device.entry->parser.empty()
                                 ? std::string(r.device.entry->parser)
                                 : std::string("-");
  std::printf("%-14s %04x:%04x  %-40s %-16s %-9s %-20s %s\n", i.devnode.c_str(), static_cast<unsigned>(i.vid),
              static_cast<unsigned>(i.pid), product.c_str(), parser.c_str(), pd::bus_name(i.bus),
              i.serial.empty() ? "-" : i.serial.c_str(), status_word(r.diagnosis.verdict));
}

// USB descriptor strings as libusb reads them (hidraw cannot): shows what the device
// itself reports, e.g. to check the product string 28de:2300 devices are told apart by.
void print_usb_details(const pd::HidrawInfo& i) {
  if (i.bus != pd::Bus::usb || i.usb_busnum < 0) return;
  pd::UsbDeviceInfo usb;
  std::string error;
  if (!pd::read_usb_info(i.usb_busnum, i.usb_devnum, usb, error)) {
    std::printf("    usb: %s\n", error.c_str());
    return;
  }
  std::printf("    usb %d:%d: manufacturer '%s', product '%s', serial '%s', %zu interfaces\n", i.usb_busnum,
              i.usb_devnum, usb.manufacturer.c_str(), usb.product.c_str(), usb.serial.c_str(), usb.interfaces.size());
}

std::vector<Row> scan(std::size_t& nodes, std::string& error) {
  std::vector<Row> rows;
  const std::vector<pd::HidrawUdevRecord> records = pd::enumerate_hidraw(error);
  nodes = records.size();
  const pd::RuleCheck rules = pd::find_rules(pd::default_rule_dirs());
  for (const pd::HidrawUdevRecord& rec : records) {
    pd::HidrawInfo info;
    std::string why;
    if (!pd::parse_hidraw_record(rec, info, why)) {
      std::fprintf(stderr, "proprio devices: skipping %s\n", why.c_str());
      continue;
    }
    Row row{pd::classify(std::move(info)), {}};
    row.diagnosis = pd::diagnose(row.device, pd::check_access(row.device.info.devnode), rules, ::getuid());
    rows.push_back(std::move(row));
  }
  return rows;
}

// Prints add/remove events until interrupted, with the same diagnosis for arrivals.
int watch() {
  std::string error;
  auto monitor = pd::UdevMonitor::open(error);
  if (!monitor) {
    std::fprintf(stderr, "proprio devices: %s\n", error.c_str());
    return 1;
  }
  std::printf("watching for devices (Ctrl-C to stop)\n");
  std::fflush(stdout);
  for (;;) {
    pollfd p{monitor->fd(), POLLIN, 0};
    if (::poll(&p, 1, -1) < 0) continue;
    pd::HotplugEvent ev;
    while (monitor->receive(ev)) {
      if (ev.action == pd::HotplugEvent::Action::remove) {
        std::printf("removed %s\n", ev.info.devnode.c_str());
      } else {
        const pd::EnumeratedDevice dev = pd::classify(ev.info);
        const pd::Diagnosis d =
            pd::diagnose(dev, pd::check_access(dev.info.devnode), pd::find_rules(pd::default_rule_dirs()), ::getuid());
        std::printf("added   %s\n", d.line.c_str());
      }
      std::fflush(stdout);
    }
  }
}

// propriod's device slots, when it answers; returns how many are running (-1: not reachable).
int print_daemon_view(const std::string& socket) {
  std::string error;
  const std::string path = proprio::daemon::client_control_socket_path(socket);
  const auto reply = proprio::daemon::control_call(path, {{"cmd", "devices"}}, 1000, error);
  if (!reply) {
    std::printf("propriod: not reachable (%s)\n\n", error.c_str());
    return -1;
  }
  if (!reply->value("ok", false)) {
    std::printf("propriod at %s: %s\n\n", path.c_str(), reply->value("error", std::string("refused")).c_str());
    return -1;
  }
  const auto& list = (*reply)["devices"];
  std::printf("propriod at %s: %zu device slot(s)\n", path.c_str(), list.size());
  int running = 0;
  if (!list.empty()) {
    std::printf("%-4s %-10s %-8s %-34s %-18s %9s %8s  %s\n", "SLOT", "ROLE", "STATE", "DEVICE", "SERIAL", "REPORTS",
                "RATE", "FLAGS");
  }
  for (const auto& d : list) {
    std::string flags;
    for (const auto& f : d.value("flags", nlohmann::json::array())) flags += (flags.empty() ? "" : ",") + f.get<std::string>();
    const std::string state = d.value("state", "");
    running += state == "running";
    std::printf("%-4d %-10s %-8s %-34s %-18s %9llu %6.1f/s  %s\n", d.value("slot", 0), d.value("role", "").c_str(),
                state.c_str(), d.value("product", d.value("name", "")).c_str(), d.value("serial", "").c_str(),
                static_cast<unsigned long long>(d.value("reports", 0ull)), d.value("rate_hz", 0.0),
                flags.empty() ? "-" : flags.c_str());
    const std::string last_error = d.value("last_error", "");
    if (!last_error.empty()) std::printf("     last error: %s\n", last_error.c_str());
  }
  std::printf("\n");
  return running;
}

int run_devices(int argc, char** argv) {
  CLI::App app{"List supported VR/IMU devices that are plugged in and say what is wrong with each", "proprio devices"};
  bool all = false, usb = false, watching = false;
  app.add_flag("-a,--all", all, "also list HID devices proprio does not use");
  app.add_flag("--usb", usb, "read USB descriptor strings with libusb for USB devices");
  app.add_flag("-w,--watch", watching, "after listing, print devices as they are plugged in and out");
  std::string socket;
  bool local_only = false;
  app.add_option("--socket", socket, "propriod's control socket (default: /run/proprio/control, else the session's)");
  app.add_flag("--local", local_only, "only the local hidraw diagnosis, not propriod's view");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  const int daemon_running = local_only ? -1 : print_daemon_view(socket);
  std::size_t nodes = 0;
  std::string error;
  const std::vector<Row> rows = scan(nodes, error);
  if (!error.empty()) {
    std::fprintf(stderr, "proprio devices: %s\n", error.c_str());
    return daemon_running > 0 ? 0 : 1;
  }
  std::size_t supported = 0, ready = 0;
  std::vector<const Row*> listed;
  for (const Row& r : rows) {
    if (!shown(r, all)) continue;
    listed.push_back(&r);
    supported += r.diagnosis.verdict != pd::Verdict::unsupported && r.diagnosis.verdict != pd::Verdict::other_function;
    ready += r.diagnosis.verdict == pd::Verdict::ready;
  }
  if (supported == 0) std::printf("%s\n", pd::no_supported_device_line(nodes).c_str());
  if (!listed.empty()) {
    std::printf("%-14s %-10s %-40s %-16s %-9s %-20s %s\n", "NODE", "ID", "PRODUCT", "PARSER", "BUS", "SERIAL", "STATUS");
    for (const Row* r : listed) {
      print_row(*r);
      if (usb) print_usb_details(r->device.info);
    }
    std::printf("\n");
    for (const Row* r : listed) {
      if (r->diagnosis.verdict != pd::Verdict::ready) std::printf("%s\n", r->diagnosis.line.c_str());
    }
  }
  if (watching) return watch();
  return ready > 0 || daemon_running > 0 ? 0 : 1;
}

}  // namespace

PROPRIO_COMMAND("devices", "list plugged-in devices and what is wrong with each", run_devices);
