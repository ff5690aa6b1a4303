#include "proprio/fusion/bias_store.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace proprio::fusion {
namespace {

constexpr const char* kHeader = "# proprio gyro bias v1";

// Serials may hold spaces or '#'; escape them so a line stays "key numbers...".
std::string escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '%' || c == '#' || static_cast<unsigned char>(c) <= ' ') {
      char buf[4];
      std::snprintf(buf, sizeof buf, "%%%02X", static_cast<unsigned char>(c));
      out += buf;
    } else {
      out += c;
    }
  }
  return out;
}

bool unescape(const std::string& s, std::string* out) {
  out->clear();
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '%') {
      *out += s[i];
      continue;
    }
    if (i + 2 >= s.size()) return false;
    const std::string hex = s.substr(i + 1, 2);
    char* end = nullptr;
    const long v = std::strtol(hex.c_str(), &end, 16);
    if (end != hex.c_str() + 2) return false;
    *out += static_cast<char>(v);
    i += 2;
  }
  return true;
}

}  // namespace

bool BiasStore::load(const std::string& path, std::string* error) {
  entries_.clear();
  std::ifstream in(path);
  if (!in) {
    if (errno == ENOENT) return true;  // first start: nothing stored yet
    *error = "cannot read gyro-bias file '" + path + "': " + std::strerror(errno);
    return false;
  }
  std::string line;
  int line_no = 0;
  std::vector<std::pair<std::string, BiasEntry>> loaded;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string key;
    std::string serial;
    BiasEntry e;
    std::string extra;
    if (!(ls >> key >> e.bias_radps.x >> e.bias_radps.y >> e.bias_radps.z >> e.sigma_radps) ||
        (ls >> extra) || !unescape(key, &serial) ||
        !std::isfinite(e.bias_radps.x + e.bias_radps.y + e.bias_radps.z + e.sigma_radps) ||
        e.sigma_radps < 0.0f) {
      *error = "gyro-bias file '" + path + "' line " + std::to_string(line_no) +
               ": expected '<serial> <bx> <by> <bz> <sigma>' with finite numbers";
      return false;
    }
    loaded.emplace_back(serial, e);
  }
  for (const auto& [serial, e] : loaded) put(serial, e);
  return true;
}

bool BiasStore::save(const std::string& path, std::string* error) const {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) {
      *error = "cannot write gyro-bias file '" + tmp + "': " + std::strerror(errno);
      return false;
    }
    out << kHeader << "\n";
    out.precision(9);
    for (const auto& [serial, e] : entries_) {
      out << escape(serial) << ' ' << e.bias_radps.x << ' ' << e.bias_radps.y << ' '
          << e.bias_radps.z << ' ' << e.sigma_radps << '\n';
    }
    out.flush();
    if (!out) {
      *error = "error writing gyro-bias file '" + tmp + "'";
      return false;
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    *error = "cannot replace gyro-bias file '" + path + "': " + std::strerror(errno);
    return false;
  }
  return true;
}

std::optional<BiasEntry> BiasStore::find(const std::string& serial) const {
  for (const auto& [s, e] : entries_) {
    if (s == serial) return e;
  }
  return std::nullopt;
}

void BiasStore::put(const std::string& serial, const BiasEntry& entry) {
  for (auto& [s, e] : entries_) {
    if (s == serial) {
      e = entry;
      return;
    }
  }
  entries_.emplace_back(serial, entry);
}

}  // namespace proprio::fusion
