// The shared tail of `proprio status|calibrate|recenter|profile`: one call, one printed reply.
#include "proprio/daemon/control.hpp"

namespace proprio::daemon {
namespace {

void print_human(const nlohmann::json& reply, std::FILE* out) {
  for (const auto& [key, value] : reply.items()) {
    if (key == "ok") continue;
    if (value.is_string()) {
      std::fprintf(out, "%s: %s\n", key.c_str(), value.get<std::string>().c_str());
    } else if (value.is_structured()) {
      std::fprintf(out, "%s:\n", key.c_str());
      const std::string nested = value.dump(2);
      std::size_t start = 0;
      while (start < nested.size()) {  // indent every line by two spaces under its key
        const std::size_t end = nested.find('\n', start);
        const std::string line = nested.substr(start, end == std::string::npos ? std::string::npos : end - start);
        std::fprintf(out, "  %s\n", line.c_str());
        if (end == std::string::npos) break;
        start = end + 1;
      }
    } else {
      std::fprintf(out, "%s: %s\n", key.c_str(), value.dump().c_str());
    }
  }
}

}  // namespace

int run_control_command(const std::string& socket_path, const nlohmann::json& request, bool json_output,
                        int timeout_ms, std::FILE* out, std::FILE* err) {
  std::string error;
  const auto reply = control_call(socket_path, request, timeout_ms, error);
  if (!reply) {
    std::fprintf(err, "proprio: %s\n", error.c_str());
    return 3;
  }
  const bool ok = reply->value("ok", false);
  if (json_output) {
    std::fprintf(out, "%s\n", reply->dump().c_str());
  } else if (ok) {
    print_human(*reply, out);
  }
  if (!ok) {
    std::fprintf(err, "proprio: propriod refused '%s': %s\n", request.value("cmd", "?").c_str(),
                 reply->value("error", std::string("no reason given")).c_str());
    return 1;
  }
  return 0;
}

}  // namespace proprio::daemon
