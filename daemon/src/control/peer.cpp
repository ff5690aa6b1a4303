#include "proprio/daemon/peer.hpp"

#include <grp.h>
#include <sys/socket.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace proprio::daemon {

bool allowed(uid_t peer_uid, gid_t peer_gid, std::span<const gid_t> peer_groups, uid_t daemon_uid,
             std::optional<gid_t> configured_gid) {
  if (peer_uid == 0 || peer_uid == daemon_uid) return true;
  if (!configured_gid) return false;
  if (peer_gid == *configured_gid) return true;
  return std::find(peer_groups.begin(), peer_groups.end(), *configured_gid) != peer_groups.end();
}

std::string group_name(gid_t gid) {
  group entry{};
  group* found = nullptr;
  char buffer[4096];
  if (getgrgid_r(gid, &entry, buffer, sizeof buffer, &found) == 0 && found != nullptr) {
    return found->gr_name;
  }
  return std::to_string(gid);
}

std::string refusal_reason(uid_t peer_uid, uid_t daemon_uid, std::optional<gid_t> configured_gid) {
  std::string out = "permission denied: uid " + std::to_string(peer_uid) +
                    " is not root, not propriod's user (uid " + std::to_string(daemon_uid) + ")";
  if (configured_gid) {
    const std::string name = group_name(*configured_gid);
    out += " and not in group '" + name + "' (gid " + std::to_string(*configured_gid) +
           "); add the user to that group (usermod -aG " + name + " USER) and log in again";
  } else {
    out += " and no [control] group is configured; set one in propriod.toml to share the socket";
  }
  return out;
}

std::optional<PeerCredentials> peer_credentials(int fd, std::string& error) {
  ucred cred{};
  socklen_t len = sizeof cred;
  if (getsockopt(fd, SOL_SOCKET, SO_PEERCRED, &cred, &len) != 0) {
    error = std::string("SO_PEERCRED failed: ") + std::strerror(errno);
    return std::nullopt;
  }
  PeerCredentials peer{cred.pid, cred.uid, cred.gid, {}};
  // SO_PEERGROUPS (Linux 4.13) reports the supplementary groups at connect(); ERANGE says how many.
  std::vector<gid_t> groups(32);
  for (int attempt = 0; attempt < 2; ++attempt) {
    socklen_t bytes = static_cast<socklen_t>(groups.size() * sizeof(gid_t));
    if (getsockopt(fd, SOL_SOCKET, SO_PEERGROUPS, groups.data(), &bytes) == 0) {
      groups.resize(bytes / sizeof(gid_t));
      peer.groups = std::move(groups);
      break;
    }
    if (errno != ERANGE) break;
    groups.resize(bytes / sizeof(gid_t) + 1);
  }
  return peer;
}

std::optional<gid_t> lookup_group(const std::string& name, std::string& error) {
  group entry{};
  group* found = nullptr;
  std::vector<char> buffer(16384);
  const int rc = getgrnam_r(name.c_str(), &entry, buffer.data(), buffer.size(), &found);
  if (rc == 0 && found != nullptr) return found->gr_gid;
  error = "group '" + name + "' does not exist" +
          (rc != 0 ? std::string(" (") + std::strerror(rc) + ")" : std::string()) +
          "; create it (groupadd --system " + name + ") or change the group in propriod.toml";
  return std::nullopt;
}

}  // namespace proprio::daemon
