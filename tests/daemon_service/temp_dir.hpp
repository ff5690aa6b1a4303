// A private scratch folder per test, removed with everything in it.
#pragma once

#include <string>
#include <string_view>

namespace proprio::test {

class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  [[nodiscard]] const std::string& path() const { return path_; }
  // Writes `text` to <dir>/<name> and returns the full path.
  std::string write(std::string_view name, std::string_view text) const;

 private:
  std::string path_;
};

// Runs a shell command; returns its exit status and fills `output` with stdout+stderr.
int run_command(const std::string& command, std::string& output);

}  // namespace proprio::test
