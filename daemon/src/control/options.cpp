#include <unistd.h>

#include "proprio/daemon/config.hpp"
#include "proprio/daemon/control.hpp"
#include "proprio/daemon/peer.hpp"

namespace proprio::daemon {

std::optional<ControlServerOptions> control_server_options(const ControlConfig& config, std::string& error) {
  ControlServerOptions options;
  options.socket_path = config.socket.empty() ? default_control_socket_path() : config.socket;
  options.mode = config.mode;
  if (config.group.empty()) {
    options.group = ::getegid();
  } else {
    options.group = lookup_group(config.group, error);
    if (!options.group) {
      error = "[control] group: " + error;
      return std::nullopt;
    }
  }
  return options;
}

}  // namespace proprio::daemon
