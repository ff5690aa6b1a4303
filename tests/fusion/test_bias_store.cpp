#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include "proprio/fusion/bias_store.hpp"

namespace proprio::fusion {
namespace {

std::string temp_path(const char* name) {
  return "/tmp/proprio_bias_" + std::to_string(getpid()) + "_" + name;
}

TEST(BiasStore, SaveLoadRoundTripKeyedBySerial) {
  const std::string path = temp_path("roundtrip");
  BiasStore store;
  store.put("ABC123", {glm::vec3(0.001f, -0.002f, 0.0035f), 0.0002f});
  store.put("odd serial #2%", {glm::vec3(-0.01f, 0.0f, 0.02f), 0.001f});
  store.put("ABC123", {glm::vec3(0.004f, 0.005f, 0.006f), 0.0001f});  // replaces
  std::string error;
  ASSERT_TRUE(store.save(path, &error)) << error;

  BiasStore loaded;
  ASSERT_TRUE(loaded.load(path, &error)) << error;
  EXPECT_EQ(loaded.size(), 2u);
  const auto a = loaded.find("ABC123");
  ASSERT_TRUE(a.has_value());
  EXPECT_FLOAT_EQ(a->bias_radps.x, 0.004f);
  EXPECT_FLOAT_EQ(a->bias_radps.z, 0.006f);
  EXPECT_FLOAT_EQ(a->sigma_radps, 0.0001f);
  const auto b = loaded.find("odd serial #2%");
  ASSERT_TRUE(b.has_value());
  EXPECT_FLOAT_EQ(b->bias_radps.x, -0.01f);
  EXPECT_FALSE(loaded.find("unknown").has_value());
  std::remove(path.c_str());
}

TEST(BiasStore, MissingFileIsAnEmptyStore) {
  BiasStore store;
  std::string error;
  EXPECT_TRUE(store.load(temp_path("does_not_exist"), &error));
  EXPECT_EQ(store.size(), 0u);
}

TEST(BiasStore, MalformedLineGivesOneLineError) {
  const std::string path = temp_path("bad");
  {
    std::ofstream out(path);
    out << "# proprio gyro bias v1\nGOOD 0 0 0 0.001\nBAD 0.1 zero 0 0.001\n";
  }
  BiasStore store;
  std::string error;
  EXPECT_FALSE(store.load(path, &error));
  EXPECT_NE(error.find("line 3"), std::string::npos) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos);
  EXPECT_EQ(store.size(), 0u);
  std::remove(path.c_str());
}

TEST(BiasStore, UnwritablePathGivesError) {
  BiasStore store;
  std::string error;
  EXPECT_FALSE(store.save("/nonexistent_dir_proprio/bias.txt", &error));
  EXPECT_FALSE(error.empty());
}

}  // namespace
}  // namespace proprio::fusion
