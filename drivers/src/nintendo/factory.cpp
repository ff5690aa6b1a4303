// Family factory for the nintendo parsers (owned by the nintendo parser work; nullptr until written).
#include "../families.hpp"

namespace proprio::drivers::detail {

std::unique_ptr<ImuParser> make_nintendo_parser(std::string_view, const ParserConfig&, std::string&) {
  return nullptr;
}

const DeviceProtocol* find_nintendo_protocol(std::string_view) noexcept { return nullptr; }

}  // namespace proprio::drivers::detail
