// HotplugManager: slots keyed by stable device key, sessions opened through an injected
// transport factory, failing starts retried with capped exponential backoff.
#include "proprio/drivers/hotplug.hpp"

#include <algorithm>
#include <cstdio>

namespace proprio::drivers {

namespace {

std::string seconds(std::int64_t ns) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f s", static_cast<double>(ns) * 1e-9);
  return buf;
}

std::string slot_name(const DeviceSlot& slot) {
  const std::string& product = slot.identity.product.empty() ? slot.identity.name : slot.identity.product;
  return "slot " + std::to_string(slot.index) + " (" + product + ", " + slot.identity.path + ")";
}

}  // namespace

const char* to_string(SlotState state) noexcept {
  switch (state) {
    case SlotState::absent: return "absent";
    case SlotState::waiting: return "waiting";
    case SlotState::running: return "running";
  }
  return "unknown";
}

HotplugManager::HotplugManager(TransportFactory factory, SessionDeps session_deps, HotplugOptions options,
                               SessionOptions session_options, Log log)
    : factory_(std::move(factory)),
      session_deps_(std::move(session_deps)),
      options_(options),
      session_options_(session_options),
      log_(std::move(log)) {
  // Sessions log what does not stop them (a background fetch given up) through the same
  // line sink, from the thread that pumps them, unless the deps bring their own.
  if (!session_deps_.log) session_deps_.log = log_;
}

void HotplugManager::log(const std::string& line) const {
  if (log_) log_(line);
}

const DeviceSlot* HotplugManager::find_slot(std::string_view key) const noexcept {
  for (const auto& s : slots_) {
    if (s->key == key) return s.get();
  }
  return nullptr;
}

std::size_t HotplugManager::running_count() const noexcept {
  return static_cast<std::size_t>(
      std::count_if(slots_.begin(), slots_.end(), [](const auto& s) { return s->state == SlotState::running; }));
}

DeviceSlot& HotplugManager::slot_for(const std::string& key, const DeviceIdentity& identity) {
  for (auto& s : slots_) {
    if (s->key == key) return *s;
  }
  auto slot = std::make_unique<DeviceSlot>();
  slot->index = static_cast<int>(slots_.size());
  slot->key = key;
  slot->role = identity.role;
  slots_.push_back(std::move(slot));
  return *slots_.back();
}

void HotplugManager::handle(const HotplugEvent& event, std::int64_t now_ns) {
  const std::string& devnode = event.info.devnode;
  std::erase_if(nodes_, [&](const HidrawInfo& n) { return n.devnode == devnode; });
  if (event.action == HotplugEvent::Action::remove) {
    remove_path(devnode, now_ns);
    return;
  }
  nodes_.push_back(event.info);
  const EnumeratedDevice device = classify(event.info);
  if (device.entry != nullptr && !device.entry->parser.empty()) {
    add_impl(make_identity(device), stable_key(device.info), now_ns, &device.info, device.entry->control_interface);
  }
  // A sibling may be what a waiting device needed: try those now rather than at the next tick.
  for (auto& s : slots_) {
    if (s->state == SlotState::waiting && s->control_interface >= 0 && s->failed_attempts == 0 &&
        find_sibling(nodes_, s->node, s->control_interface) != nullptr) {
      try_start(*s, now_ns);
    }
  }
}

void HotplugManager::add(const DeviceIdentity& identity, const std::string& key, std::int64_t now_ns) {
  add_impl(identity, key, now_ns, nullptr, -1);
}

void HotplugManager::add_impl(const DeviceIdentity& identity, const std::string& key, std::int64_t now_ns,
                              const HidrawInfo* node, int control_interface) {
  DeviceSlot& slot = slot_for(key, identity);
  if (slot.state == SlotState::running && slot.identity.path == identity.path) return;  // duplicate add
  slot.session.reset();  // a re-add under a new node replaces a session whose remove we missed
  slot.identity = identity;
  slot.identity.role = slot.role;
  slot.control_interface = control_interface;
  slot.node = node != nullptr ? *node : HidrawInfo{};
  slot.control_path.clear();
  // Forget removals outside the window, then decide whether this device is flapping.
  while (!slot.removals_ns.empty() && now_ns - slot.removals_ns.front() > options_.flap_window_ns) {
    slot.removals_ns.pop_front();
  }
  slot.state = SlotState::waiting;
  if (static_cast<int>(slot.removals_ns.size()) >= options_.flap_removals) {
    slot.next_attempt_ns = now_ns + options_.flap_hold_ns;
    slot.last_error = "unplugged " + std::to_string(slot.removals_ns.size()) + " times in " +
                      seconds(options_.flap_window_ns) + " (loose cable or weak radio?)";
    log(slot_name(slot) + " is flapping: " + slot.last_error + "; waiting " + seconds(options_.flap_hold_ns) +
        " before opening it");
    return;
  }
  slot.next_attempt_ns = now_ns;
  try_start(slot, now_ns);
}

void HotplugManager::remove_path(const std::string& path, std::int64_t now_ns) {
  for (auto& s : slots_) {
    if (s->state == SlotState::absent) continue;
    if (s->identity.path == path) {
      on_gone(*s, now_ns);
    } else if (s->state == SlotState::running && s->control_path == path) {
      schedule_retry(*s, now_ns, slot_name(*s) + ": its control interface " + path + " was removed");
    }
  }
}

void HotplugManager::on_gone(DeviceSlot& slot, std::int64_t now_ns) {
  slot.session.reset();
  slot.state = SlotState::absent;
  slot.failed_attempts = 0;
  slot.removals_ns.push_back(now_ns);
  log(slot_name(slot) + " removed");
}

void HotplugManager::schedule_retry(DeviceSlot& slot, std::int64_t now_ns, std::string why) {
  slot.session.reset();
  slot.state = SlotState::waiting;
  ++slot.failed_attempts;
  std::int64_t delay = options_.backoff_initial_ns;
  for (int i = 1; i < slot.failed_attempts && delay < options_.backoff_max_ns; ++i) delay *= 2;
  delay = std::min(delay, options_.backoff_max_ns);
  slot.next_attempt_ns = now_ns + delay;
  slot.last_error = std::move(why);
  log(slot.last_error + "; retrying in " + seconds(delay));
}

std::unique_ptr<HidTransport> HotplugManager::open_control(DeviceSlot& slot, std::int64_t now_ns) {
  const HidrawInfo* sibling = find_sibling(nodes_, slot.node, slot.control_interface);
  if (sibling == nullptr) {
    // udev announces interfaces one by one; the control one may simply not be here yet.
    slot.state = SlotState::waiting;
    slot.next_attempt_ns = now_ns + options_.backoff_initial_ns;
    slot.last_error = slot_name(slot) + ": waiting for its control interface " +
                      std::to_string(slot.control_interface);
    return nullptr;
  }
  DeviceIdentity control = make_identity(classify(*sibling));
  std::string error;
  std::unique_ptr<HidTransport> transport = factory_(control, error);
  if (!transport) {
    schedule_retry(slot, now_ns, slot_name(slot) + ": control interface " + sibling->devnode + ": " +
                                     (error.empty() ? std::string("cannot open") : error));
    return nullptr;
  }
  slot.control_path = sibling->devnode;
  return transport;
}

void HotplugManager::try_start(DeviceSlot& slot, std::int64_t now_ns) {
  std::unique_ptr<HidTransport> control;
  if (slot.control_interface >= 0) {
    control = open_control(slot, now_ns);
    if (!control) return;
  }
  std::string error;
  std::unique_ptr<HidTransport> transport = factory_(slot.identity, error);
  if (!transport) {
    schedule_retry(slot, now_ns, slot_name(slot) + ": " + (error.empty() ? std::string("cannot open") : error));
    return;
  }
  auto session = std::make_unique<DeviceSession>(std::move(transport), std::move(control), session_deps_,
                                                 session_options_);
  if (!session->start(now_ns)) {
    schedule_retry(slot, now_ns, session->reason());
    return;
  }
  slot.session = std::move(session);
  slot.state = SlotState::running;
  slot.failed_attempts = 0;
  slot.last_error.clear();
  ++slot.connects;
  log(slot_name(slot) + " running as " + role_name(slot.role));
}

void HotplugManager::tick(std::int64_t now_ns) {
  for (auto& s : slots_) {
    if (s->state == SlotState::waiting && now_ns >= s->next_attempt_ns) try_start(*s, now_ns);
  }
}

void HotplugManager::pump(std::int64_t now_ns, int timeout_ms, SampleSink& sink) {
  for (auto& s : slots_) {
    if (s->state != SlotState::running) continue;
    const SessionState st = s->session->pump(now_ns, timeout_ms, sink);
    // Disconnected without a remove event yet (or a stalled stream): retry with backoff;
    // if the node is really gone the remove event turns the slot absent.
    if (st == SessionState::disconnected || st == SessionState::failed) {
      schedule_retry(*s, now_ns, s->session->reason());
    }
  }
}

void HotplugManager::reap(int slot_index, std::int64_t now_ns) {
  for (auto& s : slots_) {
    if (s->index != slot_index || s->state != SlotState::running || !s->session) continue;
    const SessionState st = s->session->state();
    if (st == SessionState::disconnected || st == SessionState::failed) {
      schedule_retry(*s, now_ns, s->session->reason());
    }
  }
}

bool HotplugManager::assign_role(int slot_index, DeviceRole role) noexcept {
  for (auto& s : slots_) {
    if (s->index != slot_index) continue;
    s->role = role;
    s->identity.role = role;
    return true;
  }
  return false;
}

}  // namespace proprio::drivers
