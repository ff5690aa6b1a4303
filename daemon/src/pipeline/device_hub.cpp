#include "proprio/daemon/device_hub.hpp"

#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "proprio/core/clock.hpp"
#include "proprio/daemon/realtime.hpp"
#include "proprio/drivers/device_table.hpp"
#include "proprio/drivers/udev_monitor.hpp"
#include "proprio/shm.h"

namespace proprio::daemon {

namespace {

using drivers::DeviceRole;
using drivers::SessionState;
using drivers::SlotState;

constexpr std::array<DeviceRole, kRoleCount> kRoles{DeviceRole::head, DeviceRole::left_hand, DeviceRole::right_hand};

// Decoded reports -> the role's pipeline, stamped with the time they were read.
class ReaderSink final : public drivers::SampleSink {
 public:
  DevicePipeline* pipeline = nullptr;
  std::uint64_t reports = 0;

  void on_report(const drivers::DeviceIdentity&, const drivers::ParsedReport& report,
                 std::int64_t) noexcept override {
    const std::int64_t read_ns = monotonic_now_ns();
    if (report.input.valid) pipeline->set_input(report.input);
    for (std::size_t i = 0; i < report.count; ++i) {
      const drivers::ImuSample& s = report.samples[i];
      pipeline->push_sample(s, pipeline->host_time(s, read_ns));
    }
    pipeline->mark_report(read_ns);
    ++reports;
  }
};

DevicePipelineConfig table_pipeline_config(const drivers::DeviceIdentity& id) {
  DevicePipelineConfig pc;
  const drivers::DeviceTableEntry* e = drivers::match_device(id.vid, id.pid, id.bus, id.interface_number, id.product);
  pc.use_magnetometer = e != nullptr && e->caps.has_magnetometer;
  return pc;
}

}  // namespace

struct DeviceHub::Reader {
  std::size_t role = 0;
  // Hand-off (see the header). offered/held: 0 = nothing.
  std::atomic<std::uint64_t> offered{0};
  std::atomic<std::uint64_t> held{0};
  std::atomic<bool> ended{false};
  // Rung after every new offer and by stop(): an idle reader sleeps on it instead of polling
  // (three idle readers polling every 5 ms were 600 wake-ups a second with no device at all).
  Doorbell offer_bell;
  // Written by the hotplug thread only while offered == 0 and held == 0.
  drivers::DeviceSession* offer_session = nullptr;
  int offer_slot = -1;
  std::string offer_key;
  DevicePipelineConfig offer_config;
  std::optional<fusion::BiasEntry> offer_bias;
  // Reader thread only.
  std::uint64_t current = 0;
  std::uint64_t ended_offer = 0;
  std::string pipeline_key;
  std::unique_ptr<DevicePipeline> pipeline;
  ReaderSink sink;
  // Published by the reader.
  std::atomic<std::uint64_t> reports{0};
  std::atomic<std::uint64_t> rejected{0};
  Mailbox<DeviceState> state;
  Mailbox<TrackedSample> tracking;
  std::thread thread;
  // Kept after stop() for the bias store: serial -> last filter of that device.
  std::string serial;
};

struct DeviceHub::Monitor {
  std::unique_ptr<drivers::UdevMonitor> udev;
};

DeviceHub::DeviceHub(DeviceHubOptions options, Doorbell& doorbell)
    : options_(std::move(options)), doorbell_(doorbell) {
  drivers::HotplugManager::Log manager_log;
  if (options_.log) manager_log = [this](std::string_view line) { log(std::string(line)); };
  manager_ = std::make_unique<drivers::HotplugManager>(options_.factory, drivers::SessionDeps{}, options_.hotplug,
                                                       drivers::SessionOptions{}, manager_log);
  monitor_ = std::make_unique<Monitor>();
  for (std::size_t i = 0; i < kRoleCount; ++i) {
    readers_[i] = std::make_unique<Reader>();
    readers_[i]->role = i;
  }
  wake_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
}

const Mailbox<DeviceState>& DeviceHub::state(std::size_t role) const noexcept { return readers_[role]->state; }
Mailbox<TrackedSample>& DeviceHub::tracking(std::size_t role) noexcept { return readers_[role]->tracking; }

DeviceHub::~DeviceHub() {
  stop();
  if (wake_fd_ >= 0) ::close(wake_fd_);
}

void DeviceHub::log(const std::string& line) const {
  if (options_.log) options_.log(line);
}

void DeviceHub::wake() noexcept {
  const std::uint64_t one = 1;
  if (wake_fd_ < 0) return;
  [[maybe_unused]] const ssize_t n = ::write(wake_fd_, &one, sizeof one);
}

void DeviceHub::start(std::string& warning) {
  if (started_) return;
  started_ = true;
  const std::int64_t now = monotonic_now_ns();
  if (options_.real_devices) {
    // Monitor first, then enumerate: a device plugged in between is seen twice (harmless),
    // never missed.
    std::string error;
    monitor_->udev = drivers::UdevMonitor::open(error);
    if (!monitor_->udev) warning = "udev monitor unavailable (" + error + "): devices plugged in later are not seen";
    std::vector<drivers::HidrawUdevRecord> records = drivers::enumerate_hidraw(error);
    if (!error.empty()) {
      warning = "cannot enumerate devices: " + error;
    } else {
      for (const auto& record : records) {
        drivers::HotplugEvent event;
        std::string why;
        if (drivers::parse_hidraw_record(record, event.info, why)) handle_udev(event, now);
      }
    }
  }
  apply_posted(now);
  sync(now);
  for (auto& r : readers_) r->thread = std::thread([this, &r] { reader_loop(*r); });
  hotplug_thread_ = std::thread([this] { hotplug_loop(); });
}

void DeviceHub::stop() {
  if (stop_.exchange(true)) return;
  wake();
  for (auto& r : readers_) r->offer_bell.ring();
  if (hotplug_thread_.joinable()) hotplug_thread_.join();
  for (auto& r : readers_) {
    if (r->thread.joinable()) r->thread.join();
  }
}

void DeviceHub::post_add(const drivers::DeviceIdentity& identity, std::string key) {
  {
    std::lock_guard lock(mutex_);
    posted_.push_back({true, identity, std::move(key)});
  }
  wake();
}

void DeviceHub::post_remove(std::string path) {
  {
    std::lock_guard lock(mutex_);
    Posted p;
    p.add = false;
    p.identity.path = std::move(path);
    posted_.push_back(std::move(p));
  }
  wake();
}

void DeviceHub::set_filter(DeviceFilter filter) {
  {
    std::lock_guard lock(mutex_);
    new_filter_ = std::move(filter);
  }
  wake();
}

void DeviceHub::apply_filter(DeviceFilter filter, std::int64_t now_ns) {
  options_.filter = std::move(filter);
  ignored_keys_.clear();  // say again what the new filter excludes
  // Close what is now excluded, like an unplug (the slot keeps its role for a later accept).
  for (const auto& slot : manager_->slots()) {
    if (slot->state == SlotState::absent || options_.filter.accepts(slot->identity)) continue;
    const std::string path = slot->identity.path;
    log("closing " + slot->identity.product + " (" + path + "): now excluded by [devices]");
    // Reopened if a later filter accepts it: a posted (fake) device from here; a real node from
    // the enumeration below, which also finds its control interface and its current path.
    if (!options_.real_devices) filtered_posts_.push_back({true, slot->identity, slot->key});
    revoke_slots([&](const drivers::DeviceSlot& s) { return s.identity.path == path; });
    for (auto& r : readers_) {
      if (r->offer_slot == slot->index) {
        // Nobody reads it any more: publish the loss now, as the reader would on an unplug.
        DeviceState st;
        if (r->state.load(st)) {
          st.status &= ~(PROPRIO_SHM_DEV_CONNECTED | PROPRIO_SHM_DEV_ORIENTATION_TRACKED |
                         PROPRIO_SHM_DEV_POSITION_TRACKED);
          r->state.store(st);
        }
      }
    }
    manager_->remove_path(path, now_ns);
  }
  // Open what is now accepted: fake devices refused before, and every present hidraw node.
  std::vector<Posted> retry;
  retry.swap(filtered_posts_);
  for (auto& p : retry) {
    if (filtered(p.identity, p.key)) {
      filtered_posts_.push_back(p);
    } else {
      manager_->add(p.identity, p.key, now_ns);
    }
  }
  if (options_.real_devices) {
    std::string error;
    for (const auto& record : drivers::enumerate_hidraw(error)) {
      drivers::HotplugEvent event;
      std::string why;
      if (drivers::parse_hidraw_record(record, event.info, why)) handle_udev(event, now_ns);
    }
  }
}

std::array<drivers::DeviceIdentity, kRoleCount> DeviceHub::identities() const {
  std::lock_guard lock(mutex_);
  return identities_;
}

std::vector<DeviceInfo> DeviceHub::devices() const {
  std::lock_guard lock(mutex_);
  std::vector<DeviceInfo> out = snapshot_;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const int r = snapshot_reader_[i];
    if (r < 0) continue;
    out[i].reports = readers_[static_cast<std::size_t>(r)]->reports.load(std::memory_order_relaxed);
    out[i].rejected = readers_[static_cast<std::size_t>(r)]->rejected.load(std::memory_order_relaxed);
    out[i].rate_hz = rates_[static_cast<std::size_t>(r)];
  }
  return out;
}

void DeviceHub::collect_biases(fusion::BiasStore& store) const {
  for (const auto& r : readers_) {
    if (!r->pipeline || r->serial.empty()) continue;
    const auto& f = r->pipeline->filter();
    store.put(r->serial, {f.bias_radps(), f.bias_sigma_radps()});
  }
}

// ---------------------------------------------------------------- reader threads

void DeviceHub::reader_loop(Reader& r) {
  if (options_.realtime) {
    std::string error;
    if (!make_thread_realtime(options_.realtime_priority, error) && r.role == 0) {
      log("reader threads: " + error + "; running with normal priority");
    }
  }
  std::uint64_t seen_tracking = 0;
  drivers::DeviceSession* session = nullptr;
  while (!stop_.load(std::memory_order_relaxed)) {
    const std::uint64_t offer = r.offered.load(std::memory_order_seq_cst);
    if (offer == 0 || offer == r.ended_offer) {
      r.held.store(0, std::memory_order_seq_cst);
      // Nothing to read: sleep until sync() offers a session or stop() rings. The bell is
      // read before the re-check, so an offer made after the re-check still ends the wait.
      const std::uint32_t seen = r.offer_bell.seq();
      const std::uint64_t again = r.offered.load(std::memory_order_seq_cst);
      if ((again == 0 || again == r.ended_offer) && !stop_.load(std::memory_order_seq_cst)) {
        r.offer_bell.wait(seen, monotonic_now_ns() + 1'000'000'000);
      }
      continue;
    }
    r.held.store(offer, std::memory_order_seq_cst);
    if (r.offered.load(std::memory_order_seq_cst) != offer) {  // revoked meanwhile: let go
      r.held.store(0, std::memory_order_seq_cst);
      continue;
    }
    if (offer != r.current) {
      // A new session for this role: same device again keeps its filter, another gets a new one.
      r.current = offer;
      session = r.offer_session;
      if (!r.pipeline || r.pipeline_key != r.offer_key) {
        r.pipeline = std::make_unique<DevicePipeline>(r.offer_config);
        r.pipeline_key = r.offer_key;
        r.serial = session->identity().serial;
        if (r.offer_bias) {
          r.pipeline->restore_bias(r.offer_bias->bias_radps, r.offer_bias->sigma_radps);
          biases_restored_.fetch_add(1);
        }
      }
      r.pipeline->set_connected(true);
      r.sink.pipeline = r.pipeline.get();
      r.state.store(r.pipeline->state());
      doorbell_.ring(monotonic_now_ns());
    }
    bool changed = false;
    if (r.tracking.version() != seen_tracking) {
      TrackedSample t;
      if (r.tracking.load(t)) r.pipeline->feed_tracking(t.T_world_device, t.t_ns, t.source_frame);
      seen_tracking = r.tracking.version();
      changed = true;
    }
    const std::uint64_t before = r.sink.reports;
    const SessionState st = session->pump(monotonic_now_ns(), options_.read_timeout_ms, r.sink);
    const drivers::SessionStats& stats = session->stats();
    r.reports.store(stats.reports, std::memory_order_relaxed);
    r.rejected.store(stats.rejected, std::memory_order_relaxed);
    if (st == SessionState::running) {
      if (changed || r.sink.reports != before) {
        r.pipeline->count_rejected(stats.rejected);
        r.state.store(r.pipeline->state());
        doorbell_.ring(monotonic_now_ns());
      }
      continue;
    }
    // Unplugged, failed or stalled: say so in the ring now, then hand it back.
    r.pipeline->set_connected(false);
    r.state.store(r.pipeline->state());
    doorbell_.ring(monotonic_now_ns());
    r.ended_offer = offer;
    // `ended` before `held`: revoke() clears `ended` once `held` drops, so the other order
    // could leave a stale `ended` that revokes the next, healthy session.
    r.ended.store(true, std::memory_order_release);
    r.held.store(0, std::memory_order_seq_cst);
    wake();
  }
  r.held.store(0, std::memory_order_seq_cst);
}

// ---------------------------------------------------------------- hotplug thread

void DeviceHub::revoke(Reader& r) {
  const std::uint64_t offer = r.offered.load(std::memory_order_seq_cst);
  if (offer == 0) return;
  r.offered.store(0, std::memory_order_seq_cst);
  // The reader lets go after at most one read (read_timeout_ms), also when stopping.
  while (r.held.load(std::memory_order_seq_cst) == offer) {
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  r.offer_session = nullptr;
  r.ended.store(false);
}

void DeviceHub::revoke_slots(const std::function<bool(const drivers::DeviceSlot&)>& affected) {
  for (const auto& slot : manager_->slots()) {
    if (!affected(*slot)) continue;
    for (auto& r : readers_) {
      if (r->offer_slot == slot->index) revoke(*r);
    }
  }
}

void DeviceHub::handle_udev(const drivers::HotplugEvent& event, std::int64_t now_ns) {
  const std::string& devnode = event.info.devnode;
  if (event.action == drivers::HotplugEvent::Action::remove) {
    revoke_slots([&](const drivers::DeviceSlot& s) { return s.identity.path == devnode || s.control_path == devnode; });
    manager_->handle(event, now_ns);
    return;
  }
  const drivers::EnumeratedDevice device = drivers::classify(event.info);
  if (device.entry != nullptr && !device.entry->parser.empty()) {
    const drivers::DeviceIdentity identity = drivers::make_identity(device);
    const std::string key = drivers::stable_key(device.info);
    if (filtered(identity, key)) return;
    revoke_slots([&](const drivers::DeviceSlot& s) { return s.key == key; });
  }
  manager_->handle(event, now_ns);
}

bool DeviceHub::filtered(const drivers::DeviceIdentity& identity, const std::string& key) {
  if (options_.filter.accepts(identity)) return false;
  if (std::find(ignored_keys_.begin(), ignored_keys_.end(), key) == ignored_keys_.end()) {
    ignored_keys_.push_back(key);
    log("ignoring " + identity.product + " (" + identity.path + "): excluded by [devices] in the configuration");
  }
  return true;
}

int DeviceHub::assign_role(const drivers::DeviceSlot& slot) {
  const auto index = static_cast<std::size_t>(slot.index);
  if (role_of_slot_.size() <= index) role_of_slot_.resize(index + 1, -1);
  if (role_of_slot_[index] >= 0) return role_of_slot_[index];
  // Head = the HMD; a hand device takes its own side if free, else the other; a device
  // without a side (gamepads, Move, Hydra) takes the right hand, then the left.
  std::vector<int> wanted;
  switch (slot.role) {
    case DeviceRole::head: wanted = {0}; break;
    case DeviceRole::left_hand: wanted = {1, 2}; break;
    case DeviceRole::right_hand: wanted = {2, 1}; break;
    case DeviceRole::unknown: wanted = {2, 1}; break;
    default: break;  // trackers: no role yet
  }
  for (const int role : wanted) {
    bool taken = false;
    for (const auto& other : manager_->slots()) {
      const auto oi = static_cast<std::size_t>(other->index);
      if (other->index != slot.index && oi < role_of_slot_.size() && role_of_slot_[oi] == role &&
          other->state != SlotState::absent) {
        taken = true;
      }
    }
    if (taken) continue;
    for (int& r : role_of_slot_) {
      if (r == role) r = -1;  // the previous holder is unplugged: it gets a role again on return
    }
    role_of_slot_[index] = role;
    manager_->assign_role(slot.index, kRoles[static_cast<std::size_t>(role)]);
    return role;
  }
  return -1;
}

void DeviceHub::sync(std::int64_t now_ns) {
  std::size_t running = 0;
  for (const auto& slot : manager_->slots()) {
    if (slot->state != SlotState::running || !slot->session) continue;
    ++running;
    const int role = assign_role(*slot);
    if (role < 0) {
      const std::string key = "role:" + slot->key;
      if (std::find(ignored_keys_.begin(), ignored_keys_.end(), key) == ignored_keys_.end()) {
        ignored_keys_.push_back(key);
        log("slot " + std::to_string(slot->index) + " (" + slot->identity.product +
            ") has no free role (head, left hand, right hand are taken); not used");
      }
      continue;
    }
    Reader& r = *readers_[static_cast<std::size_t>(role)];
    if (r.offered.load() != 0 && r.offer_session == slot->session.get() && r.offer_slot == slot->index) continue;
    revoke(r);
    r.offer_session = slot->session.get();
    r.offer_slot = slot->index;
    const bool new_device = r.offer_key != slot->key;
    r.offer_key = slot->key;
    r.offer_config = options_.pipeline_config ? options_.pipeline_config(slot->identity)
                                              : table_pipeline_config(slot->identity);
    r.offer_config.role = kRoles[static_cast<std::size_t>(role)];
    r.offer_config.fake = options_.fake;
    r.offer_bias.reset();
    if (options_.biases != nullptr) r.offer_bias = options_.biases->find(slot->identity.serial);
    r.offered.store(++next_offer_, std::memory_order_seq_cst);
    r.offer_bell.ring();
    if (new_device) {
      {
        std::lock_guard lock(mutex_);
        identities_[static_cast<std::size_t>(role)] = slot->identity;
      }
      topology_version_.fetch_add(1);
    }
  }
  running_.store(running);
  update_snapshot(now_ns);
}

void DeviceHub::update_snapshot(std::int64_t now_ns) {
  if (now_ns - last_rate_ns_ >= 1'000'000'000) {
    const double dt = last_rate_ns_ > 0 ? static_cast<double>(now_ns - last_rate_ns_) * 1e-9 : 0.0;
    for (std::size_t i = 0; i < kRoleCount; ++i) {
      const std::uint64_t n = readers_[i]->reports.load(std::memory_order_relaxed);
      // A new session counts from zero again.
      const std::uint64_t base = n >= last_reports_[i] ? last_reports_[i] : 0;
      const double rate = dt > 0 ? static_cast<double>(n - base) / dt : 0.0;
      last_reports_[i] = n;
      std::lock_guard lock(mutex_);
      rates_[i] = rate;
    }
    last_rate_ns_ = now_ns;
  }
  std::vector<DeviceInfo> rows;
  std::vector<int> readers;
  for (const auto& slot : manager_->slots()) {
    DeviceInfo d;
    d.slot = slot->index;
    d.name = slot->identity.name;
    d.product = slot->identity.product;
    d.serial = slot->identity.serial;
    d.path = slot->identity.path;
    const auto si = static_cast<std::size_t>(slot->index);
    const int role = si < role_of_slot_.size() ? role_of_slot_[si] : -1;
    d.role = role >= 0 ? drivers::role_name(kRoles[static_cast<std::size_t>(role)]) : "none";
    d.state = drivers::to_string(slot->state);
    d.connects = slot->connects;
    d.last_error = slot->last_error;
    const bool leased = role >= 0 && readers_[static_cast<std::size_t>(role)]->offer_slot == slot->index;
    rows.push_back(std::move(d));
    readers.push_back(leased ? role : -1);
  }
  std::lock_guard lock(mutex_);
  snapshot_ = std::move(rows);
  snapshot_reader_ = std::move(readers);
}

// Adds and removes posted from other threads (fake devices, tests). A reader holding the
// slot's session lets go first (nothing is leased yet when start() calls this).
void DeviceHub::apply_posted(std::int64_t now_ns) {
  std::vector<Posted> posted;
  {
    std::lock_guard lock(mutex_);
    posted.swap(posted_);
  }
  for (auto& p : posted) {
    if (p.add && filtered(p.identity, p.key)) {
      filtered_posts_.push_back(p);
    } else if (p.add) {
      revoke_slots([&](const drivers::DeviceSlot& s) { return s.key == p.key; });
      manager_->add(p.identity, p.key, now_ns);
    } else {
      revoke_slots([&](const drivers::DeviceSlot& s) { return s.identity.path == p.identity.path; });
      manager_->remove_path(p.identity.path, now_ns);
    }
  }
}

void DeviceHub::hotplug_loop() {
  while (!stop_.load()) {
    pollfd fds[2] = {{wake_fd_, POLLIN, 0}, {-1, POLLIN, 0}};
    nfds_t n = 1;
    if (monitor_->udev) {
      fds[1].fd = monitor_->udev->fd();
      n = 2;
    }
    ::poll(fds, n, 50);  // also the pace of retries (backoff, flap hold)
    if (stop_.load()) break;
    std::uint64_t count = 0;
    [[maybe_unused]] const ssize_t got = ::read(wake_fd_, &count, sizeof count);
    const std::int64_t now = monotonic_now_ns();
    if (monitor_->udev) {
      drivers::HotplugEvent event;
      while (monitor_->udev->receive(event)) handle_udev(event, now);
    }
    apply_posted(now);
    std::optional<DeviceFilter> filter;
    {
      std::lock_guard lock(mutex_);
      filter.swap(new_filter_);
    }
    if (filter) apply_filter(std::move(*filter), now);
    for (auto& r : readers_) {
      if (!r->ended.load(std::memory_order_acquire)) continue;
      const int slot = r->offer_slot;
      revoke(*r);
      manager_->reap(slot, now);
    }
    manager_->tick(now);
    sync(now);
  }
  // Let the readers go before the manager (and its sessions) can be destroyed.
  for (auto& r : readers_) {
    r->offered.store(0, std::memory_order_seq_cst);
  }
}

}  // namespace proprio::daemon
