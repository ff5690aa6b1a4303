// Where the control socket lives for the system service, a user service and the CLI.
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>

#include "proprio/daemon/control.hpp"

namespace proprio::daemon {
namespace {
std::string env(const char* name) {
  const char* v = std::getenv(name);
  return v == nullptr ? std::string() : std::string(v);
}
constexpr const char* kSystemSocket = "/run/proprio/control";
}  // namespace

std::string default_control_socket_path() {
  if (const std::string runtime = env("RUNTIME_DIRECTORY"); !runtime.empty()) {
    return runtime.substr(0, runtime.find(':')) + "/control";
  }
  if (::geteuid() == 0) return kSystemSocket;
  if (const std::string xdg = env("XDG_RUNTIME_DIR"); !xdg.empty()) return xdg + "/proprio/control";
  return kSystemSocket;
}

std::string client_control_socket_path(std::string_view explicit_path) {
  if (!explicit_path.empty()) return std::string(explicit_path);
  if (const std::string from_env = env("PROPRIO_CONTROL_SOCKET"); !from_env.empty()) return from_env;
  struct stat st {};
  if (::stat(kSystemSocket, &st) == 0 && S_ISSOCK(st.st_mode)) return kSystemSocket;
  if (const std::string xdg = env("XDG_RUNTIME_DIR"); !xdg.empty()) return xdg + "/proprio/control";
  return kSystemSocket;
}

}  // namespace proprio::daemon
