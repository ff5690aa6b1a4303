// `propriod --check-config FILE`: the whole verdict on a configuration file, for a person.
#include "proprio/daemon/config.hpp"

namespace proprio::daemon {

int check_config(const std::string& path, std::FILE* out, std::FILE* err) {
  const ConfigResult result = load_config(path);
  if (result.ok()) {
    std::fprintf(out, "%s: OK\n", path.c_str());
    return 0;
  }
  for (const ConfigError& e : result.errors) std::fprintf(err, "%s\n", e.to_string().c_str());
  std::fprintf(err, "%s: %zu error%s; propriod will not start with this file\n", path.c_str(),
               result.errors.size(), result.errors.size() == 1 ? "" : "s");
  return 2;
}

int check_config_main(const std::string& path) { return check_config(path, stdout, stderr); }

}  // namespace proprio::daemon
