// ControlServer: one poll() thread owns the listening socket and every client; no locks.
// Deferred replies are polled on the same thread (every 10 ms while any is pending).
#include <fcntl.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <vector>

#include "proprio/daemon/control.hpp"
#include "proprio/daemon/peer.hpp"

namespace proprio::daemon {

struct ControlServer::Client {
  int fd = -1;
  std::string in;
  std::string out;
  bool close_after_write = false;
  bool gone = false;    // the peer hung up; pending replies are still polled to completion
  int passed_fd = -1;   // descriptor received with the line being read (SCM_RIGHTS)
  pid_t pid = 0;
  uid_t uid = 0;
  std::vector<DeferredReply> pending;
};

nlohmann::json control_error(std::string_view message) {
  return nlohmann::json{{"ok", false}, {"error", std::string(message)}};
}

namespace {

const nlohmann::json kNoJson;

nlohmann::json normalized(nlohmann::json reply) {
  if (!reply.is_object()) reply = nlohmann::json{{"result", std::move(reply)}};
  if (!reply.contains("ok")) reply["ok"] = true;
  return reply;
}

// recv() that also collects a descriptor sent with SCM_RIGHTS (extra ones are closed).
ssize_t receive_with_fd(int socket, char* buffer, std::size_t size, int& passed_fd) {
  iovec iov{buffer, size};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(int) * 4)];
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof control;
  const ssize_t n = ::recvmsg(socket, &msg, MSG_DONTWAIT | MSG_CMSG_CLOEXEC);
  if (n < 0) return n;
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level != SOL_SOCKET || c->cmsg_type != SCM_RIGHTS) continue;
    const std::size_t count = (c->cmsg_len - CMSG_LEN(0)) / sizeof(int);
    for (std::size_t i = 0; i < count; ++i) {
      int fd = -1;
      std::memcpy(&fd, CMSG_DATA(c) + i * sizeof(int), sizeof(int));
      if (passed_fd < 0) {
        passed_fd = fd;
      } else {
        ::close(fd);  // one descriptor per request
      }
    }
  }
  return n;
}

bool fill_address(const std::string& path, sockaddr_un& addr, std::string& error) {
  addr = {};
  addr.sun_family = AF_UNIX;
  if (path.empty() || path.size() >= sizeof addr.sun_path) {
    error = "control socket path '" + path + "' must be 1.." + std::to_string(sizeof addr.sun_path - 1) +
            " bytes long";
    return false;
  }
  std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
  return true;
}

// A socket file left by a crashed daemon refuses connections; a live daemon accepts them.
bool clear_stale_socket(const std::string& path, const sockaddr_un& addr, std::string& error) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return true;
  if (!S_ISSOCK(st.st_mode)) {
    error = path + " exists and is not a socket; remove it or set [control] socket elsewhere";
    return false;
  }
  const int probe = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  const bool live = probe >= 0 && ::connect(probe, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) == 0;
  if (probe >= 0) ::close(probe);
  if (live) {
    error = "another propriod is already listening on " + path + "; stop it first (systemctl stop propriod)";
    return false;
  }
  ::unlink(path.c_str());
  return true;
}

void make_parent_dir(const std::string& path) {
  const auto slash = path.rfind('/');
  if (slash == std::string::npos || slash == 0) return;
  ::mkdir(path.substr(0, slash).c_str(), 0755);  // exists already under systemd; fine if so
}

}  // namespace

ControlServer::ControlServer() = default;
ControlServer::~ControlServer() { stop(); }

void ControlServer::on(std::string command, ControlHandler handler) {
  handlers_[std::move(command)] = [h = std::move(handler)](ControlRequest& r)
             -> std::variant<nlohmann::json, DeferredReply> { return h(r.json); };
}

void ControlServer::on_call(std::string command, ControlCallHandler handler) {
  handlers_[std::move(command)] = std::move(handler);
}

void ControlServer::drain(int timeout_ms) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (thread_.joinable() && busy_.load() > 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

bool ControlServer::start(const ControlServerOptions& options, std::string& error) {
  if (thread_.joinable()) {
    error = "control server already running on " + options_.socket_path;
    return false;
  }
  options_ = options;
  if (options_.daemon_uid == static_cast<uid_t>(-1)) options_.daemon_uid = ::geteuid();
  sockaddr_un addr{};
  if (!fill_address(options_.socket_path, addr, error)) return false;
  make_parent_dir(options_.socket_path);
  if (!clear_stale_socket(options_.socket_path, addr, error)) return false;

  listen_fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  const auto fail = [&](const std::string& what) {
    error = what + " " + options_.socket_path + ": " + std::strerror(errno);
    if (listen_fd_ >= 0) ::close(listen_fd_);
    listen_fd_ = -1;
    return false;
  };
  if (listen_fd_ < 0) return fail("cannot create control socket");
  if (::bind(listen_fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    return fail("cannot bind control socket");
  }
  // The file mode is the first gate, SO_PEERCRED the real one.
  if (::chmod(options_.socket_path.c_str(), static_cast<mode_t>(options_.mode)) != 0) {
    return fail("cannot chmod control socket");
  }
  // The socket already has the daemon's group when that is the one configured: no chown needed.
  struct stat st {};
  if (options_.group && (::stat(options_.socket_path.c_str(), &st) != 0 || st.st_gid != *options_.group) &&
      ::chown(options_.socket_path.c_str(), static_cast<uid_t>(-1), *options_.group) != 0) {
    return fail("cannot give group " + std::to_string(*options_.group) + " to control socket");
  }
  if (::listen(listen_fd_, 16) != 0) return fail("cannot listen on control socket");
  wake_fd_ = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  if (wake_fd_ < 0) return fail("cannot create eventfd for control socket");
  thread_ = std::thread([this] { run(); });
  return true;
}

void ControlServer::stop() {
  if (thread_.joinable()) {
    const std::uint64_t one = 1;
    [[maybe_unused]] const ssize_t n = ::write(wake_fd_, &one, sizeof one);
    thread_.join();
  }
  if (listen_fd_ >= 0) {
    // Unlink while still listening: a daemon starting now finds our socket live and keeps off
    // it; closing first would let it bind the path, and our unlink would remove its socket.
    ::unlink(options_.socket_path.c_str());
    ::close(listen_fd_);
    listen_fd_ = -1;
  }
  if (wake_fd_ >= 0) ::close(wake_fd_);
  wake_fd_ = -1;
}

bool ControlServer::admit(int fd, std::string& refusal, Client& client) {
  std::string error;
  const auto peer = peer_credentials(fd, error);
  if (!peer) {
    refusal = "permission denied: " + error;
    return false;
  }
  client.pid = peer->pid;
  client.uid = peer->uid;
  if (allowed(peer->uid, peer->gid, peer->groups, options_.daemon_uid, options_.group)) return true;
  refusal = refusal_reason(peer->uid, options_.daemon_uid, options_.group);
  return false;
}

std::variant<nlohmann::json, DeferredReply> ControlServer::dispatch(std::string_view line,
                                                                   ControlRequest* context) const {
  const nlohmann::json request = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
  if (request.is_discarded()) {
    return control_error("request is not valid JSON; send one object per line, e.g. {\"cmd\":\"status\"}");
  }
  if (!request.is_object() || !request.contains("cmd") || !request["cmd"].is_string()) {
    return control_error("request must be a JSON object with a \"cmd\" string, e.g. {\"cmd\":\"status\"}");
  }
  const std::string cmd = request["cmd"].get<std::string>();
  const auto it = handlers_.find(cmd);
  if (it == handlers_.end()) {
    std::string known;
    for (const auto& [name, handler] : handlers_) known += (known.empty() ? "" : ", ") + name;
    return control_error("unknown command '" + cmd + "'; this propriod knows: " +
                         (known.empty() ? std::string("nothing yet") : known));
  }
  ControlRequest local{request};
  ControlRequest& r = context != nullptr ? *context : local;
  ControlRequest call{request, r.peer_pid, r.peer_uid, r.fd};
  std::variant<nlohmann::json, DeferredReply> reply;
  try {
    reply = it->second(call);
  } catch (const std::exception& e) {
    reply = control_error("command '" + cmd + "' failed: " + e.what());
  }
  r.fd = call.fd;  // still set when the handler did not take it
  if (auto* json = std::get_if<nlohmann::json>(&reply)) *json = normalized(std::move(*json));
  return reply;
}

nlohmann::json ControlServer::handle_line(std::string_view line) const {
  const nlohmann::json none_json;
  ControlRequest none{none_json};
  auto reply = dispatch(line, &none);
  if (auto* json = std::get_if<nlohmann::json>(&reply)) return std::move(*json);
  DeferredReply& deferred = std::get<DeferredReply>(reply);
  for (;;) {
    if (auto done = deferred.poll(false)) return normalized(std::move(*done));
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

void ControlServer::run() {
  std::vector<Client> clients;
  std::vector<pollfd> fds;
  for (;;) {
    fds.clear();
    fds.push_back({wake_fd_, POLLIN, 0});
    fds.push_back({listen_fd_, POLLIN, 0});
    for (const Client& c : clients) {
      const short events = static_cast<short>(c.out.empty() ? POLLIN : POLLOUT);
      fds.push_back({c.gone ? -1 : c.fd, events, 0});  // a hung-up peer would wake poll() at once
    }
    bool any_pending = false;
    for (const Client& c : clients) any_pending = any_pending || !c.pending.empty();
    if (::poll(fds.data(), fds.size(), any_pending ? 10 : -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    if (fds[0].revents != 0) break;  // stop()

    // Clients first (their indices match fds[2..]); new connections are appended after.
    for (std::size_t i = 0; i < clients.size(); ++i) {
      Client& c = clients[i];
      const short revents = fds[i + 2].revents;
      bool drop = c.gone || (revents & (POLLERR | POLLNVAL)) != 0;
      if (!drop && (revents & POLLOUT) != 0) {
        const ssize_t n = ::send(c.fd, c.out.data(), c.out.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
        if (n > 0) c.out.erase(0, static_cast<std::size_t>(n));
        if (n < 0 && errno != EAGAIN && errno != EINTR) drop = true;
        if (c.out.empty() && c.close_after_write) drop = true;
      }
      if (!drop && (revents & (POLLIN | POLLHUP)) != 0) {
        char buffer[4096];
        const ssize_t n = receive_with_fd(c.fd, buffer, sizeof buffer, c.passed_fd);
        if (n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR)) {
          drop = true;
        } else if (n > 0) {
          c.in.append(buffer, static_cast<std::size_t>(n));
          std::size_t newline;
          while ((newline = c.in.find('\n')) != std::string::npos) {
            ControlRequest context{kNoJson, c.pid, c.uid, c.passed_fd};
            auto reply = dispatch(std::string_view(c.in).substr(0, newline), &context);
            if (context.fd >= 0) ::close(context.fd);  // not taken by the handler
            c.passed_fd = -1;
            if (auto* json = std::get_if<nlohmann::json>(&reply)) {
              c.out += json->dump() + "\n";
            } else {
              c.pending.push_back(std::move(std::get<DeferredReply>(reply)));
            }
            c.in.erase(0, newline + 1);
          }
          if (c.in.size() > options_.max_line_bytes) {
            c.out += control_error("request longer than " + std::to_string(options_.max_line_bytes) +
                                   " bytes; closing").dump() + "\n";
            c.close_after_write = true;
            c.in.clear();
          }
        }
      }
      if (drop && !c.pending.empty()) c.gone = true;  // keep polling its replies, then close
      for (std::size_t k = 0; k < c.pending.size();) {
        std::optional<nlohmann::json> done;
        try {
          done = c.pending[k].poll(c.gone);
        } catch (const std::exception& e) {
          done = control_error(std::string("deferred reply failed: ") + e.what());
        }
        if (!done) {
          ++k;
          continue;
        }
        if (!c.gone) c.out += normalized(std::move(*done)).dump() + "\n";
        c.pending.erase(c.pending.begin() + static_cast<std::ptrdiff_t>(k));
      }
      if (drop && c.pending.empty()) {
        if (c.passed_fd >= 0) ::close(c.passed_fd);
        ::close(c.fd);
        c.fd = -1;
      }
    }
    std::erase_if(clients, [](const Client& c) { return c.fd < 0; });
    std::size_t busy = 0;
    for (const Client& c : clients) busy += c.pending.size() + (c.out.empty() ? 0u : 1u);
    busy_.store(busy);

    if ((fds[1].revents & POLLIN) != 0) {
      for (;;) {
        const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
        if (fd < 0) break;
        Client c;
        c.fd = fd;
        std::string refusal;
        if (!admit(fd, refusal, c)) {
          refused_.fetch_add(1, std::memory_order_relaxed);
          c.out = control_error(refusal).dump() + "\n";
          c.close_after_write = true;
        } else if (clients.size() >= options_.max_clients) {
          c.out = control_error("too many control clients (" + std::to_string(options_.max_clients) +
                                "); try again").dump() + "\n";
          c.close_after_write = true;
        }
        clients.push_back(std::move(c));
      }
    }
  }
  for (Client& c : clients) {
    for (auto& p : c.pending) {
      // Stopping: give every deferred reply its hang-up so it can release what it holds.
      for (int i = 0; i < 200 && !p.poll(true); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (c.passed_fd >= 0) ::close(c.passed_fd);
    ::close(c.fd);
  }
  busy_.store(0);
}

}  // namespace proprio::daemon
