// The control socket: a Unix stream socket speaking one JSON request per line and one JSON
// reply per line.  Request: {"cmd":"status"} or {"cmd":"profile","action":"set","name":"alice"}.
// Reply: {"ok":true,...} or {"ok":false,"error":"<one line for a person>"}.
// Peers are checked with SO_PEERCRED (see peer.hpp) before any request is read.
#pragma once

#include <sys/types.h>

#include <atomic>
#include <cstdio>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <thread>

namespace proprio::daemon {

// Where propriod listens when [control] socket is not set: $RUNTIME_DIRECTORY/control (systemd
// RuntimeDirectory=proprio), else /run/proprio/control as root, else $XDG_RUNTIME_DIR/proprio/control.
[[nodiscard]] std::string default_control_socket_path();

// Where the CLI connects: `explicit_path` if set, else $PROPRIO_CONTROL_SOCKET, else the system
// socket if it exists, else the user-session one.
[[nodiscard]] std::string client_control_socket_path(std::string_view explicit_path);

// Handlers run on the server's thread, one request at a time; they must not block for long
// and must hand work to the pipeline through its own thread-safe channels.
using ControlHandler = std::function<nlohmann::json(const nlohmann::json& request)>;

// The reply a handler returns to refuse a request.
[[nodiscard]] nlohmann::json control_error(std::string_view message);

struct ControlServerOptions {
  std::string socket_path;
  std::uint32_t mode = 0660;          // socket file mode
  std::optional<gid_t> group;         // socket file group and the group allowed in (peer.hpp)
  uid_t daemon_uid = static_cast<uid_t>(-1);  // -1: geteuid()
  std::size_t max_clients = 16;
  std::size_t max_line_bytes = 64 * 1024;
};

struct ControlConfig;

// [control] as server options: the group name resolved to a gid (empty: the daemon's own group).
[[nodiscard]] std::optional<ControlServerOptions> control_server_options(const ControlConfig& config,
                                                                        std::string& error);

class ControlServer {
 public:
  ControlServer();
  ~ControlServer();  // stops and removes the socket
  ControlServer(const ControlServer&) = delete;
  ControlServer& operator=(const ControlServer&) = delete;

  // Registers the handler of one command ("status", "devices", "calibrate", "recenter",
  // "profile", "record", ...). Call before start().
  void on(std::string command, ControlHandler handler);

  // Binds the socket (replacing a stale one, refusing a live one) and starts the poll() thread.
  [[nodiscard]] bool start(const ControlServerOptions& options, std::string& error);
  void stop();

  // The reply to one request line, as the socket would send it (no peer check).
  [[nodiscard]] nlohmann::json handle_line(std::string_view line) const;

  [[nodiscard]] std::uint64_t refused_peers() const { return refused_.load(std::memory_order_relaxed); }
  [[nodiscard]] const std::string& socket_path() const { return options_.socket_path; }

 private:
  struct Client;
  void run();
  bool admit(int fd, std::string& refusal);

  std::map<std::string, ControlHandler, std::less<>> handlers_;
  ControlServerOptions options_;
  int listen_fd_ = -1;
  int wake_fd_ = -1;
  std::thread thread_;
  std::atomic<std::uint64_t> refused_{0};
};

// One request, one reply. Nullopt with `error` set when the daemon could not be reached or did
// not answer within timeout_ms; a daemon-side refusal is a reply with "ok": false.
[[nodiscard]] std::optional<nlohmann::json> control_call(const std::string& socket_path,
                                                         const nlohmann::json& request, int timeout_ms,
                                                         std::string& error);

// What the CLI subcommands share: send `request`, print the reply (as JSON or as "key: value"
// lines) and map it to an exit code: 0 ok, 1 propriod refused, 3 propriod unreachable.
int run_control_command(const std::string& socket_path, const nlohmann::json& request, bool json_output,
                        int timeout_ms, std::FILE* out, std::FILE* err);

}  // namespace proprio::daemon
