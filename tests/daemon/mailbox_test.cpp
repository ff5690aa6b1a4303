// The device -> solver hand-off: latest value only, never torn, never blocking the writer.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "proprio/daemon/mailbox.hpp"

namespace {

struct Wide {
  std::uint64_t words[24];  // bigger than a cache line pair, so tearing would show
};

TEST(Mailbox, EmptyUntilTheFirstStoreThenTheLatestValue) {
  proprio::daemon::Mailbox<Wide> box;
  Wide w{};
  EXPECT_FALSE(box.load(w));
  EXPECT_EQ(box.version(), 0u);
  for (std::uint64_t i = 1; i <= 3; ++i) {
    Wide v{};
    for (auto& x : v.words) x = i;
    box.store(v);
  }
  ASSERT_TRUE(box.load(w));
  for (auto x : w.words) EXPECT_EQ(x, 3u);
  EXPECT_EQ(box.version(), 3u);
}

TEST(Mailbox, ConcurrentReaderNeverSeesAMixOfTwoStores) {
  proprio::daemon::Mailbox<Wide> box;
  std::atomic<bool> done{false};
  std::atomic<std::uint64_t> torn{0}, loads{0};
  std::thread reader([&] {
    Wide w{};
    while (!done.load()) {
      if (!box.load(w)) continue;
      loads.fetch_add(1);
      for (auto x : w.words) {
        if (x != w.words[0]) {
          torn.fetch_add(1);
          break;
        }
      }
    }
  });
  Wide v{};
  // At least 200 000 stores, and on until the reader got some loads in between (on a busy
  // machine it may not even have started before the first 200 000 are done).
  for (std::uint64_t i = 1; i <= 200'000 || (loads.load() < 1000 && i < 200'000'000); ++i) {
    for (auto& x : v.words) x = i;
    box.store(v);
  }
  done = true;
  reader.join();
  EXPECT_EQ(torn.load(), 0u);
  EXPECT_GT(loads.load(), 0u);
}

}  // namespace
