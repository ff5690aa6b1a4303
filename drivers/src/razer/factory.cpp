// Family factory for the razer parsers (owned by the razer parser work; nullptr until written).
#include "../families.hpp"

namespace proprio::drivers::detail {

std::unique_ptr<ImuParser> make_razer_parser(std::string_view, const ParserConfig&, std::string&) {
  return nullptr;
}

const DeviceProtocol* find_razer_protocol(std::string_view) noexcept { return nullptr; }

}  // namespace proprio::drivers::detail
