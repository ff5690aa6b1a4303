// Reader for the `.hex` report files of shared/data/hid/README.md: lines starting with '#'
// are comments, blank lines are ignored, every other line is one report as hex bytes
// separated by whitespace, report id first. A bad line does not stop the reader: it is
// reported with its line number and the rest of the file is still read.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace proprio::drivers {

struct HexReport {
  std::size_t line = 0;  // 1-based line number in the file
  std::vector<std::uint8_t> bytes;
};

struct HexLineError {
  std::size_t line = 0;
  std::string message;  // one line, e.g. "'zz' is not a hex byte (column 7)"
};

struct HexFile {
  std::vector<HexReport> reports;
  std::vector<HexLineError> errors;
  std::vector<std::string> comments;  // comment lines without the leading '#', trimmed
};

// Parses the text of a .hex file. Never throws for bad content (only std::bad_alloc).
[[nodiscard]] HexFile parse_hex(std::string_view text);

// Reads and parses a file; false with a one-line `error` when it cannot be read.
bool read_hex_file(const std::string& path, HexFile& out, std::string& error);

// "line 17: message" for printing.
[[nodiscard]] std::string to_string(const HexLineError& e);

}  // namespace proprio::drivers
