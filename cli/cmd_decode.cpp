// `proprio decode`: runs a device parser over a .hex capture (shared/data/hid/README.md format)
// and prints one CSV row per unique sample. Bad lines and rejected reports get one stderr line
// each and a count at the end; the exit code is 0 when anything decoded, 1 otherwise.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "command.hpp"
#include "proprio/drivers/hexfile.hpp"
#include "proprio/drivers/parser_factory.hpp"
#include "proprio/drivers/protocol.hpp"
#include "proprio/drivers/razer/hydra.hpp"

namespace {

namespace pd = proprio::drivers;

bool read_text_file(const std::string& path, std::string& out) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return false;
  char buffer[65536];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, f)) > 0) out.append(buffer, n);
  const bool ok = std::ferror(f) == 0;
  std::fclose(f);
  return ok;
}

// "report is shorter than its layout (12 < 52 bytes)" and similar.
std::string describe(pd::ParseError e, const std::vector<std::uint8_t>& bytes, std::uint32_t layout_size) {
  std::string text = pd::to_string(e);
  char detail[64] = "";
  if (e == pd::ParseError::too_short && layout_size > 0 && bytes.size() < layout_size) {
    std::snprintf(detail, sizeof detail, " (%zu < %u bytes)", bytes.size(), layout_size);
  } else if (e == pd::ParseError::too_long && layout_size > 0) {
    std::snprintf(detail, sizeof detail, " (%zu > %u bytes)", bytes.size(), layout_size);
  } else if (e == pd::ParseError::wrong_report_id && !bytes.empty()) {
    std::snprintf(detail, sizeof detail, " (0x%02x)", bytes[0]);
  } else if (e == pd::ParseError::too_short && bytes.empty()) {
    std::snprintf(detail, sizeof detail, " (empty report)");
  }
  return text + detail;
}

struct Counts {
  std::size_t rows = 0;
  std::size_t rejected = 0;
};

void print_imu(const pd::ParsedReport& out, bool& header_done, bool& with_mag, std::int64_t& t0, Counts& counts) {
  for (std::size_t i = 0; i < out.count; ++i) {
    const pd::ImuSample& s = out.samples[i];
    if (!header_done) {
      with_mag = s.has_mag;
      t0 = s.t_ns;
      std::printf("t_ns,seq,acc_x,acc_y,acc_z,gyr_x,gyr_y,gyr_z%s\n", with_mag ? ",mag_x,mag_y,mag_z" : "");
      header_done = true;
    }
    std::printf("%lld,%llu,%.7g,%.7g,%.7g,%.7g,%.7g,%.7g", static_cast<long long>(s.t_ns - t0),
                static_cast<unsigned long long>(s.seq), s.acc_mps2.x, s.acc_mps2.y, s.acc_mps2.z, s.gyr_radps.x,
                s.gyr_radps.y, s.gyr_radps.z);
    if (with_mag) std::printf(",%.7g,%.7g,%.7g", s.mag_uT.x, s.mag_uT.y, s.mag_uT.z);
    std::printf("\n");
    ++counts.rows;
  }
}

// The Hydra has no IMU: its rows are absolute poses in the base frame.
void print_hydra(const pd::razer::HydraReport& r, bool& header_done, Counts& counts) {
  if (!header_done) {
    std::printf("seq,controller,pos_x,pos_y,pos_z,quat_x,quat_y,quat_z,quat_w,buttons,joy_x,joy_y,trigger\n");
    header_done = true;
  }
  for (std::size_t i = 0; i < r.controllers.size(); ++i) {
    const auto& c = r.controllers[i];
    if (!c.valid) continue;
    std::printf("%llu,%zu,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%u,%.5g,%.5g,%.4g\n",
                static_cast<unsigned long long>(r.seq), i, c.p_base_m.x, c.p_base_m.y, c.p_base_m.z,
                c.q_base_controller.x, c.q_base_controller.y, c.q_base_controller.z, c.q_base_controller.w,
                static_cast<unsigned>(c.buttons), c.joystick_x, c.joystick_y, c.trigger);
    ++counts.rows;
  }
}

int run_decode(int argc, char** argv) {
  CLI::App app{"Decode a .hex capture of input reports into CSV samples (SI units, sensor frame)", "proprio decode"};
  std::string device, input, config_path;
  std::vector<std::string> feature_paths;
  std::string names;
  for (auto n : pd::parser_names()) names += (names.empty() ? "" : ", ") + std::string(n);
  app.add_option("--device", device, "parser name: " + names)->required();
  app.add_option("--in", input, "input reports, .hex format (one report per line, '#' comments)")->required();
  app.add_option("--config", config_path, "device config JSON (Valve: the inflated 0x10/0x11 config)");
  app.add_option("--feature", feature_paths,
                 "calibration feature reports, .hex (repeatable): Valve 0x01/0x11, Sony calibration, Joy-Con 0x21 SPI reply");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  pd::ParserConfig config;
  if (!config_path.empty() && !read_text_file(config_path, config.config_json)) {
    std::fprintf(stderr, "proprio decode: cannot read config '%s'\n", config_path.c_str());
    return 1;
  }
  for (const auto& path : feature_paths) {
    pd::HexFile f;
    std::string error;
    if (!pd::read_hex_file(path, f, error)) {
      std::fprintf(stderr, "proprio decode: %s\n", error.c_str());
      return 1;
    }
    for (const auto& e : f.errors) std::fprintf(stderr, "%s: %s\n", path.c_str(), pd::to_string(e).c_str());
    if (!f.errors.empty()) return 1;
    for (auto& r : f.reports) config.feature_reports.push_back(std::move(r.bytes));
  }
  std::string error;
  std::unique_ptr<pd::ImuParser> parser = pd::make_parser(device, config, error);
  if (!parser) {
    std::fprintf(stderr, "proprio decode: %s\n", error.c_str());
    return 1;
  }
  pd::HexFile file;
  if (!pd::read_hex_file(input, file, error)) {
    std::fprintf(stderr, "proprio decode: %s\n", error.c_str());
    return 1;
  }

  const pd::DeviceProtocol* protocol = pd::find_protocol(device);
  const std::uint32_t layout_size = protocol != nullptr ? protocol->report_size : 0;
  auto* hydra = dynamic_cast<pd::razer::HydraParser*>(parser.get());
  Counts counts;
  bool header_done = false, with_mag = false;
  std::int64_t t0 = 0;
  pd::ParsedReport out;
  std::size_t next_error = 0;  // hex-line errors are reported in line order among the reports
  auto flush_errors_before = [&](std::size_t line) {
    for (; next_error < file.errors.size() && file.errors[next_error].line < line; ++next_error) {
      std::fprintf(stderr, "%s\n", pd::to_string(file.errors[next_error]).c_str());
      ++counts.rejected;
    }
  };
  for (const auto& report : file.reports) {
    flush_errors_before(report.line);
    const pd::ParseError e = parser->parse(report.bytes, out);
    if (e != pd::ParseError::none) {
      std::fprintf(stderr, "line %zu: %s\n", report.line, describe(e, report.bytes, layout_size).c_str());
      ++counts.rejected;
      continue;
    }
    if (hydra != nullptr) {
      print_hydra(hydra->last_report(), header_done, counts);
    } else {
      print_imu(out, header_done, with_mag, t0, counts);
    }
  }
  flush_errors_before(static_cast<std::size_t>(-1));
  if (!header_done && hydra == nullptr) std::printf("t_ns,seq,acc_x,acc_y,acc_z,gyr_x,gyr_y,gyr_z\n");
  std::fflush(stdout);

  const pd::ParseStats& st = parser->stats();
  std::fprintf(stderr,
               "%zu %s from %zu report lines; %zu rejected; dropped samples: %llu stale, %llu duplicate; %llu lost\n",
               counts.rows, hydra != nullptr ? "poses" : "samples", file.reports.size() + file.errors.size(),
               counts.rejected, static_cast<unsigned long long>(st.stale),
               static_cast<unsigned long long>(st.duplicates), static_cast<unsigned long long>(st.lost));
  return counts.rows > 0 ? 0 : 1;
}

}  // namespace

PROPRIO_COMMAND("decode", "decode a .hex report capture into CSV IMU samples", run_decode);
