// Family factory for the sony parsers (owned by the sony parser work; nullptr until written).
#include "../families.hpp"

namespace proprio::drivers::detail {

std::unique_ptr<ImuParser> make_sony_parser(std::string_view, const ParserConfig&, std::string&) {
  return nullptr;
}

const DeviceProtocol* find_sony_protocol(std::string_view) noexcept { return nullptr; }

}  // namespace proprio::drivers::detail
