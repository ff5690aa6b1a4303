// Profile persistence: a few `key=value` lines, readable and editable by a person.
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

#include "proprio/ik/tpose_calibration.hpp"

namespace proprio::ik {
namespace {
void SetError(char* error, std::size_t size, const std::string& msg) {
  if (error != nullptr && size > 0) std::snprintf(error, size, "%s", msg.c_str());
}
}  // namespace

float BodyProfile::height_m() const noexcept {
  if (manual_height_m > 0.0f) return manual_height_m;
  return measured_height_m > 0.0f ? measured_height_m : 1.75f;
}

float BodyProfile::wrist_span_m() const noexcept {
  if (manual_wrist_span_m > 0.0f) return manual_wrist_span_m;
  return measured_wrist_span_m > 0.0f ? measured_wrist_span_m : 0.0f;  // 0: from height
}

bool SaveProfile(const BodyProfile& p, const char* path, char* error, std::size_t error_size) {
  std::ofstream f(path);
  if (!f) {
    SetError(error, error_size, std::string("cannot write body profile '") + path + "': " + std::strerror(errno));
    return false;
  }
  f << "# proprio body profile (manual_* override measured_*; 0 = unset)\n"
    << "measured_height_m=" << p.measured_height_m << "\n"
    << "measured_wrist_span_m=" << p.measured_wrist_span_m << "\n"
    << "manual_height_m=" << p.manual_height_m << "\n"
    << "manual_wrist_span_m=" << p.manual_wrist_span_m << "\n"
    << "calibrated_at_ns=" << p.calibrated_at_ns << "\n"
    << "generation=" << p.generation << "\n";
  if (!f) {
    SetError(error, error_size, std::string("write failed for body profile '") + path + "'");
    return false;
  }
  return true;
}

bool LoadProfile(BodyProfile& out, const char* path, char* error, std::size_t error_size) {
  std::ifstream f(path);
  if (!f) {
    SetError(error, error_size, std::string("cannot read body profile '") + path + "': " + std::strerror(errno));
    return false;
  }
  BodyProfile p;
  std::string line;
  int line_no = 0;
  while (std::getline(f, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    const auto eq = line.find('=');
    if (eq == std::string::npos) {
      SetError(error, error_size, std::string(path) + ":" + std::to_string(line_no) + ": expected key=value, got '" + line + "'");
      return false;
    }
    const std::string key = line.substr(0, eq);
    const char* value = line.c_str() + eq + 1;
    char* end = nullptr;
    const double v = std::strtod(value, &end);
    if (end == value || *end != '\0') {
      SetError(error, error_size, std::string(path) + ":" + std::to_string(line_no) + ": '" + key + "' is not a number");
      return false;
    }
    if (key == "measured_height_m") p.measured_height_m = static_cast<float>(v);
    else if (key == "measured_wrist_span_m") p.measured_wrist_span_m = static_cast<float>(v);
    else if (key == "manual_height_m") p.manual_height_m = static_cast<float>(v);
    else if (key == "manual_wrist_span_m") p.manual_wrist_span_m = static_cast<float>(v);
    else if (key == "calibrated_at_ns") p.calibrated_at_ns = static_cast<std::int64_t>(v);
    else if (key == "generation") p.generation = static_cast<std::uint32_t>(v);
    // Unknown keys are ignored so newer profiles still load.
  }
  out = p;
  return true;
}

}  // namespace proprio::ik
