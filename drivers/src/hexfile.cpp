#include "proprio/drivers/hexfile.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace proprio::drivers {

namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

// Printable form of a bad token for the error message (bounded, no control characters).
std::string quote(std::string_view token) {
  std::string out = "'";
  for (char c : token.substr(0, 16)) out += (c >= 0x20 && c < 0x7f) ? c : '?';
  if (token.size() > 16) out += "...";
  return out + "'";
}

// Parses one report line; on failure returns false with `message` set.
bool parse_line(std::string_view line, std::vector<std::uint8_t>& bytes, std::string& message) {
  std::size_t i = 0;
  while (i < line.size()) {
    if (is_space(line[i])) {
      ++i;
      continue;
    }
    const std::size_t start = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    const std::string_view token = line.substr(start, i - start);
    const int hi = token.size() == 2 ? hex_digit(token[0]) : -1;
    const int lo = token.size() == 2 ? hex_digit(token[1]) : -1;
    if (hi < 0 || lo < 0) {
      message = quote(token) + " is not a hex byte (column " + std::to_string(start + 1) + ")";
      return false;
    }
    bytes.push_back(static_cast<std::uint8_t>(hi * 16 + lo));
  }
  return true;
}

}  // namespace

HexFile parse_hex(std::string_view text) {
  HexFile file;
  std::size_t line_no = 0;
  while (!text.empty()) {
    const std::size_t end = text.find('\n');
    const std::string_view raw = text.substr(0, end);
    text = end == std::string_view::npos ? std::string_view{} : text.substr(end + 1);
    ++line_no;
    const std::string_view line = trim(raw);
    if (line.empty()) continue;
    if (line.front() == '#') {
      file.comments.emplace_back(trim(line.substr(1)));
      continue;
    }
    HexReport report;
    report.line = line_no;
    std::string message;
    if (parse_line(line, report.bytes, message)) {
      file.reports.push_back(std::move(report));
    } else {
      file.errors.push_back({line_no, std::move(message)});
    }
  }
  return file;
}

bool read_hex_file(const std::string& path, HexFile& out, std::string& error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = "cannot open '" + path + "': " + std::strerror(errno);
    return false;
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) {
    error = "cannot read '" + path + "'";
    return false;
  }
  out = parse_hex(text.str());
  return true;
}

std::string to_string(const HexLineError& e) {
  return "line " + std::to_string(e.line) + ": " + e.message;
}

}  // namespace proprio::drivers
