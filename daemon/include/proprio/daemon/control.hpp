// The control socket: a Unix stream socket speaking one JSON request per line and one JSON
// reply per line.  Request: {"cmd":"status"} or {"cmd":"profile","action":"set","name":"alice"}.
// Reply: {"ok":true,...} or {"ok":false,"error":"<one line for a person>"}.
// Peers are checked with SO_PEERCRED (see peer.hpp) before any request is read.
// A request line may carry one file descriptor (SCM_RIGHTS, `proprio record` passes the file it
// opened), and a handler may answer later (a deferred reply: calibrate, record). docs/control.md.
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
#include <variant>
#include <vector>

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

// A request as a full handler sees it: the JSON, who sent it, and the descriptor that came with
// the line (SCM_RIGHTS), which the handler may take; the server closes it otherwise.
struct ControlRequest {
  const nlohmann::json& json;
  pid_t peer_pid = 0;
  uid_t peer_uid = 0;
  int fd = -1;

  [[nodiscard]] int take_fd() noexcept {
    const int out = fd;
    fd = -1;
    return out;
  }
};

// A reply that is not ready yet. The server calls poll() on its own thread about every 10 ms
// until it returns the reply; `client_gone` is true once the client hung up (then the reply is
// discarded, but poll() is still called until it returns one, so the handler can clean up).
struct DeferredReply {
  std::function<std::optional<nlohmann::json>(bool client_gone)> poll;
};

using ControlCallHandler = std::function<std::variant<nlohmann::json, DeferredReply>(ControlRequest& request)>;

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
  // The same, for a handler that needs the peer, a passed descriptor, or a deferred reply.
  void on_call(std::string command, ControlCallHandler handler);

  // Binds the socket (replacing a stale one, refusing a live one) and starts the poll() thread.
  [[nodiscard]] bool start(const ControlServerOptions& options, std::string& error);
  void stop();
  // Waits (up to timeout_ms) until every deferred reply was sent and every client's output
  // flushed: call before stop() so a recording's final reply reaches its client.
  void drain(int timeout_ms);

  // The reply to one request line, as the socket would send it (no peer check; a deferred
  // reply is polled on the calling thread until it is ready).
  [[nodiscard]] nlohmann::json handle_line(std::string_view line) const;

  [[nodiscard]] std::uint64_t refused_peers() const { return refused_.load(std::memory_order_relaxed); }
  [[nodiscard]] const std::string& socket_path() const { return options_.socket_path; }

 private:
  struct Client;
  void run();
  bool admit(int fd, std::string& refusal, Client& client);
  [[nodiscard]] std::variant<nlohmann::json, DeferredReply> dispatch(std::string_view line,
                                                                     ControlRequest* context) const;

  std::map<std::string, ControlCallHandler, std::less<>> handlers_;
  ControlServerOptions options_;
  int listen_fd_ = -1;
  int wake_fd_ = -1;
  std::thread thread_;
  std::atomic<std::uint64_t> refused_{0};
  std::atomic<std::size_t> busy_{0};  // deferred replies pending + clients with unsent output
};

// One request, one reply. Nullopt with `error` set when the daemon could not be reached or did
// not answer within timeout_ms; a daemon-side refusal is a reply with "ok": false.
[[nodiscard]] std::optional<nlohmann::json> control_call(const std::string& socket_path,
                                                         const nlohmann::json& request, int timeout_ms,
                                                         std::string& error);

// A connection for requests that take long or pass a descriptor (`proprio record`).
class ControlConnection {
 public:
  ControlConnection() = default;
  ~ControlConnection();
  ControlConnection(const ControlConnection&) = delete;
  ControlConnection& operator=(const ControlConnection&) = delete;

  [[nodiscard]] bool connect(const std::string& socket_path, std::string& error);
  // Sends one request line; `fd` >= 0 travels with it (SCM_RIGHTS).
  [[nodiscard]] bool send(const nlohmann::json& request, int fd, std::string& error);
  // The next reply line. timeout_ms < 0 waits forever; 0 with `error` empty means nothing yet
  // (timed out); nullopt with `error` set on a broken connection or a bad line.
  [[nodiscard]] std::optional<nlohmann::json> receive(int timeout_ms, std::string& error);
  [[nodiscard]] int fd() const noexcept { return fd_; }

 private:
  int fd_ = -1;
  std::string socket_path_;
  std::string buffer_;
};

// What the CLI subcommands share: send `request`, print the reply (as JSON or as "key: value"
// lines) and map it to an exit code: 0 ok, 1 propriod refused, 3 propriod unreachable.
int run_control_command(const std::string& socket_path, const nlohmann::json& request, bool json_output,
                        int timeout_ms, std::FILE* out, std::FILE* err);

}  // namespace proprio::daemon
