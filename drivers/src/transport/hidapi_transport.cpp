// hidapi (hidraw backend) calls behind HidTransport. hidraw returns input and feature
// reports with the report id first, exactly the layout the parsers take.
#include "proprio/drivers/hidapi_transport.hpp"

#include <hidapi/hidapi.h>

#include <cerrno>
#include <cstring>
#include <cwchar>
#include <mutex>

namespace proprio::drivers {

namespace {

// hid_error() is wide; device messages are ASCII, so a lossy narrow copy is enough.
std::string narrow(const wchar_t* w) {
  std::string out;
  if (w == nullptr) return out;
  for (; *w != L'\0'; ++w) out.push_back(*w < 0x80 ? static_cast<char>(*w) : '?');
  return out;
}

bool init_hidapi(std::string& error) {
  static std::once_flag once;
  static int result = 0;
  std::call_once(once, [] { result = hid_init(); });
  if (result != 0) error = "cannot initialise hidapi: " + narrow(hid_error(nullptr));
  return result == 0;
}

}  // namespace

HidapiTransport::HidapiTransport(hid_device_* dev, DeviceIdentity identity) noexcept
    : dev_(dev), identity_(std::move(identity)) {}

HidapiTransport::~HidapiTransport() {
  if (dev_ != nullptr) hid_close(dev_);
}

std::unique_ptr<HidapiTransport> HidapiTransport::open(const DeviceIdentity& identity, std::string& error) {
  if (!init_hidapi(error)) return nullptr;
  errno = 0;
  hid_device* dev = hid_open_path(identity.path.c_str());
  if (dev == nullptr) {
    const int err = errno;
    error = "cannot open " + identity.path + ": " +
            (err == EACCES || err == EPERM ? std::string("permission denied (see proprio devices)")
             : err != 0                    ? std::string(std::strerror(err))
                                           : narrow(hid_error(nullptr)));
    return nullptr;
  }
  error.clear();
  return std::unique_ptr<HidapiTransport>(new HidapiTransport(dev, identity));
}

IoResult HidapiTransport::fail(const char* what, int saved_errno) noexcept {
  IoStatus status = io_status_from_errno(saved_errno);
  try {
    last_error_ = std::string(what) + " on " + identity_.path + ": " + narrow(hid_error(dev_));
  } catch (...) {
    last_error_.clear();  // out of memory while formatting; the status still says enough
  }
  if (status != IoStatus::disconnected &&
      (device_node_gone(identity_.path.c_str()) || last_error_.find("disconnected") != std::string::npos)) {
    status = IoStatus::disconnected;
  }
  return {status, 0};
}

IoResult HidapiTransport::read_input(std::span<std::uint8_t> buffer, int timeout_ms) noexcept {
  errno = 0;
  const int n = hid_read_timeout(dev_, buffer.data(), buffer.size(), timeout_ms);
  if (n < 0) return fail("read", errno);
  if (n == 0) return {IoStatus::timeout, 0};
  return {IoStatus::ok, static_cast<std::size_t>(n)};
}

IoResult HidapiTransport::get_feature(std::span<std::uint8_t> buffer) noexcept {
  if (buffer.empty()) return {IoStatus::error, 0};
  errno = 0;
  const int n = hid_get_feature_report(dev_, buffer.data(), buffer.size());
  if (n < 0) return fail("get feature report", errno);
  return {IoStatus::ok, static_cast<std::size_t>(n)};
}

IoResult HidapiTransport::send_feature(std::span<const std::uint8_t> report) noexcept {
  errno = 0;
  const int n = hid_send_feature_report(dev_, report.data(), report.size());
  if (n < 0) return fail("send feature report", errno);
  return {IoStatus::ok, static_cast<std::size_t>(n)};
}

IoResult HidapiTransport::write_output(std::span<const std::uint8_t> report) noexcept {
  errno = 0;
  const int n = hid_write(dev_, report.data(), report.size());
  if (n < 0) return fail("write output report", errno);
  return {IoStatus::ok, static_cast<std::size_t>(n)};
}

}  // namespace proprio::drivers
