// Gyro bias per device serial, kept across daemon restarts in a small text file:
//   # proprio gyro bias v1
//   <serial> <bx> <by> <bz> <sigma>        (rad/s, sensor frame; serial %-escaped)
// Loaded at start (ImuFilter::set_bias), saved when the daemon stops or a device leaves.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace proprio::fusion {

struct BiasEntry {
  glm::vec3 bias_radps{0.0f};
  float sigma_radps = 0.0f;  // uncertainty when saved
};

class BiasStore {
 public:
  // Replaces the contents with the file's. A missing file is not an error (empty store).
  // On a malformed file returns false with a one-line reason and keeps the store empty.
  bool load(const std::string& path, std::string* error);
  // Writes atomically (temporary file + rename).
  bool save(const std::string& path, std::string* error) const;

  [[nodiscard]] std::optional<BiasEntry> find(const std::string& serial) const;
  void put(const std::string& serial, const BiasEntry& entry);
  [[nodiscard]] std::size_t size() const noexcept { return entries_.size(); }

 private:
  std::vector<std::pair<std::string, BiasEntry>> entries_;
};

}  // namespace proprio::fusion
