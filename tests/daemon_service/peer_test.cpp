// The credential decision of the control socket, every case without needing other users.
#include <gtest/gtest.h>

#include <array>

#include "proprio/daemon/peer.hpp"

namespace proprio::daemon {
namespace {

constexpr uid_t kDaemonUid = 998;
constexpr gid_t kProprioGid = 990;

TEST(PeerAllowed, RootAndTheDaemonsOwnUserAlwaysGetIn) {
  EXPECT_TRUE(allowed(0, 0, {}, kDaemonUid, std::nullopt));
  EXPECT_TRUE(allowed(kDaemonUid, 12345, {}, kDaemonUid, std::nullopt));
  EXPECT_TRUE(allowed(kDaemonUid, 12345, {}, kDaemonUid, kProprioGid));
}

TEST(PeerAllowed, AnotherUserNeedsTheConfiguredGroup) {
  const std::array<gid_t, 3> with_group = {100, kProprioGid, 27};
  const std::array<gid_t, 2> without = {100, 27};
  EXPECT_FALSE(allowed(1000, 1000, without, kDaemonUid, kProprioGid));
  EXPECT_TRUE(allowed(1000, 1000, with_group, kDaemonUid, kProprioGid));  // supplementary
  EXPECT_TRUE(allowed(1000, kProprioGid, without, kDaemonUid, kProprioGid));  // primary
}

TEST(PeerAllowed, NoConfiguredGroupMeansNobodyElse) {
  const std::array<gid_t, 1> groups = {kProprioGid};
  EXPECT_FALSE(allowed(1000, kProprioGid, groups, kDaemonUid, std::nullopt));
}

TEST(PeerAllowed, DaemonRunningAsRootStillRefusesOthers) {
  EXPECT_FALSE(allowed(1000, 1000, {}, 0, kProprioGid));
  EXPECT_TRUE(allowed(0, 0, {}, 0, kProprioGid));
}

TEST(PeerRefusal, SaysWhoAndHowToFixIt) {
  const std::string with_group = refusal_reason(1000, kDaemonUid, kProprioGid);
  EXPECT_NE(with_group.find("permission denied: uid 1000 is not root, not propriod's user (uid 998)"),
            std::string::npos);
  EXPECT_NE(with_group.find("gid 990"), std::string::npos);
  EXPECT_NE(with_group.find("usermod -aG"), std::string::npos);
  const std::string without = refusal_reason(1000, kDaemonUid, std::nullopt);
  EXPECT_NE(without.find("no [control] group is configured"), std::string::npos);
}

TEST(LookupGroup, KnownAndUnknownGroups) {
  std::string error;
  const auto root = lookup_group("root", error);
  ASSERT_TRUE(root);
  EXPECT_EQ(*root, 0u);
  EXPECT_EQ(group_name(0), "root");
  EXPECT_FALSE(lookup_group("no-such-group-proprio", error));
  EXPECT_NE(error.find("group 'no-such-group-proprio' does not exist"), std::string::npos);
}

}  // namespace
}  // namespace proprio::daemon
