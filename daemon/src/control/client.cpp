// control_call: what the CLI uses to ask propriod one thing.
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>

#include "proprio/core/clock.hpp"
#include "proprio/daemon/control.hpp"

namespace proprio::daemon {
namespace {

std::string connect_hint(int err) {
  switch (err) {
    case ENOENT:
    case ECONNREFUSED: return " (is propriod running? try: systemctl status propriod)";
    case EACCES: return " (the socket is for root, propriod's user and its group; try: sudo, or "
                        "usermod -aG proprio $USER and log in again)";
    default: return "";
  }
}

class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  [[nodiscard]] int get() const { return fd_; }

 private:
  int fd_;
};

}  // namespace

std::optional<nlohmann::json> control_call(const std::string& socket_path, const nlohmann::json& request,
                                           int timeout_ms, std::string& error) {
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (socket_path.empty() || socket_path.size() >= sizeof addr.sun_path) {
    error = "control socket path '" + socket_path + "' is empty or too long";
    return std::nullopt;
  }
  std::memcpy(addr.sun_path, socket_path.c_str(), socket_path.size() + 1);
  const Fd fd(::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0));
  if (fd.get() < 0 || ::connect(fd.get(), reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    const int err = errno;
    error = "cannot connect to propriod at " + socket_path + ": " + std::strerror(err) + connect_hint(err);
    return std::nullopt;
  }
  // A refused peer gets its reply and a closed socket before it writes; still read that reply.
  const std::string line = request.dump() + "\n";
  for (std::size_t sent = 0; sent < line.size();) {
    const ssize_t n = ::send(fd.get(), line.data() + sent, line.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    sent += static_cast<std::size_t>(n);
  }
  const std::int64_t deadline_ns = monotonic_now_ns() + static_cast<std::int64_t>(timeout_ms) * kNsPerMs;
  std::string reply;
  for (;;) {
    if (const auto newline = reply.find('\n'); newline != std::string::npos) {
      nlohmann::json parsed = nlohmann::json::parse(reply.substr(0, newline), nullptr, false);
      if (parsed.is_discarded() || !parsed.is_object()) {
        error = "propriod sent a reply that is not a JSON object: " + reply.substr(0, newline);
        return std::nullopt;
      }
      return parsed;
    }
    const std::int64_t left_ms = (deadline_ns - monotonic_now_ns()) / kNsPerMs;
    pollfd p{fd.get(), POLLIN, 0};
    const int ready = left_ms > 0 ? ::poll(&p, 1, static_cast<int>(left_ms)) : 0;
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) {
      error = "propriod at " + socket_path + " did not reply within " + std::to_string(timeout_ms) + " ms";
      return std::nullopt;
    }
    char buffer[4096];
    const ssize_t n = ::recv(fd.get(), buffer, sizeof buffer, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      error = "propriod at " + socket_path + " closed the connection without replying";
      return std::nullopt;
    }
    reply.append(buffer, static_cast<std::size_t>(n));
  }
}

}  // namespace proprio::daemon

namespace proprio::daemon {

ControlConnection::~ControlConnection() {
  if (fd_ >= 0) ::close(fd_);
}

bool ControlConnection::connect(const std::string& socket_path, std::string& error) {
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (socket_path.empty() || socket_path.size() >= sizeof addr.sun_path) {
    error = "control socket path '" + socket_path + "' is empty or too long";
    return false;
  }
  std::memcpy(addr.sun_path, socket_path.c_str(), socket_path.size() + 1);
  fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0 || ::connect(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    const int err = errno;
    error = "cannot connect to propriod at " + socket_path + ": " + std::strerror(err) + connect_hint(err);
    return false;
  }
  socket_path_ = socket_path;
  return true;
}

bool ControlConnection::send(const nlohmann::json& request, int fd, std::string& error) {
  const std::string line = request.dump() + "\n";
  std::size_t sent = 0;
  while (sent < line.size()) {
    iovec iov{const_cast<char*>(line.data() + sent), line.size() - sent};
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    alignas(cmsghdr) char control[CMSG_SPACE(sizeof(int))] = {};
    if (fd >= 0 && sent == 0) {  // the descriptor rides on the line's first byte
      msg.msg_control = control;
      msg.msg_controllen = sizeof control;
      cmsghdr* c = CMSG_FIRSTHDR(&msg);
      c->cmsg_level = SOL_SOCKET;
      c->cmsg_type = SCM_RIGHTS;
      c->cmsg_len = CMSG_LEN(sizeof(int));
      std::memcpy(CMSG_DATA(c), &fd, sizeof(int));
    }
    const ssize_t n = ::sendmsg(fd_, &msg, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      error = "cannot send to propriod at " + socket_path_ + ": " + std::strerror(errno);
      return false;
    }
    sent += static_cast<std::size_t>(n);
  }
  return true;
}

std::optional<nlohmann::json> ControlConnection::receive(int timeout_ms, std::string& error) {
  error.clear();
  const std::int64_t deadline_ns = monotonic_now_ns() + static_cast<std::int64_t>(timeout_ms) * kNsPerMs;
  for (;;) {
    if (const auto newline = buffer_.find('\n'); newline != std::string::npos) {
      const std::string line = buffer_.substr(0, newline);
      buffer_.erase(0, newline + 1);
      nlohmann::json parsed = nlohmann::json::parse(line, nullptr, false);
      if (parsed.is_discarded() || !parsed.is_object()) {
        error = "propriod sent a reply that is not a JSON object: " + line;
        return std::nullopt;
      }
      return parsed;
    }
    int wait_ms = -1;
    if (timeout_ms >= 0) {
      const std::int64_t left_ms = (deadline_ns - monotonic_now_ns()) / kNsPerMs;
      if (left_ms <= 0) return std::nullopt;  // nothing yet; error stays empty
      wait_ms = static_cast<int>(left_ms);
    }
    pollfd p{fd_, POLLIN, 0};
    const int ready = ::poll(&p, 1, wait_ms);
    if (ready < 0 && errno == EINTR) return std::nullopt;  // let the caller look at its signal flag
    if (ready < 0) {
      error = std::string("poll failed: ") + std::strerror(errno);
      return std::nullopt;
    }
    if (ready == 0) return std::nullopt;
    char chunk[4096];
    const ssize_t n = ::recv(fd_, chunk, sizeof chunk, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      error = "propriod at " + socket_path_ + " closed the connection without replying";
      return std::nullopt;
    }
    buffer_.append(chunk, static_cast<std::size_t>(n));
  }
}

}  // namespace proprio::daemon
