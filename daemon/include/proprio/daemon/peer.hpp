// Who may talk to the control socket: the credential decision as a pure function (so every
// case is testable without other users), plus reading a connected peer's credentials.
#pragma once

#include <sys/types.h>

#include <optional>
#include <span>
#include <string>
#include <vector>

namespace proprio::daemon {

// A peer may use the socket when it is root, runs as the daemon's own user, or has the
// configured group as its primary or a supplementary group.
[[nodiscard]] bool allowed(uid_t peer_uid, gid_t peer_gid, std::span<const gid_t> peer_groups,
                           uid_t daemon_uid, std::optional<gid_t> configured_gid);

// One line a person understands, e.g. "uid 1000 is not root, not propriod's user (uid 998) and
// not in group 'proprio' (gid 990); add the user to that group".
[[nodiscard]] std::string refusal_reason(uid_t peer_uid, uid_t daemon_uid,
                                         std::optional<gid_t> configured_gid);

struct PeerCredentials {
  pid_t pid = 0;
  uid_t uid = 0;
  gid_t gid = 0;
  std::vector<gid_t> groups;  // supplementary groups (SO_PEERGROUPS); empty if the kernel lacks it
};

// SO_PEERCRED (+ SO_PEERGROUPS) of a connected Unix socket; the kernel records them at connect().
[[nodiscard]] std::optional<PeerCredentials> peer_credentials(int fd, std::string& error);

// Group name (non-empty) -> gid; nullopt with `error` set when the group does not exist.
[[nodiscard]] std::optional<gid_t> lookup_group(const std::string& name, std::string& error);

// gid -> name, or the number when the group has no name.
[[nodiscard]] std::string group_name(gid_t gid);

}  // namespace proprio::daemon
