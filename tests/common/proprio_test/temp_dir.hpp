// A private scratch folder per test, removed with everything in it.
#pragma once

#include <string>
#include <string_view>

namespace proprio::test {

class TempDir {
 public:
  // $TMPDIR/<prefix>-XXXXXX (mkdtemp); throws when it cannot be made.
  explicit TempDir(std::string_view prefix = "proprio-test");
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  [[nodiscard]] const std::string& path() const { return path_; }
  // <dir>/<name>.
  [[nodiscard]] std::string file(std::string_view name) const { return path_ + "/" + std::string(name); }
  // Writes `text` to <dir>/<name> and returns the full path.
  std::string write(std::string_view name, std::string_view text) const;

 private:
  std::string path_;
};

}  // namespace proprio::test
