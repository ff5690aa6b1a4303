// Family factory for the valve parsers (owned by the valve parser work; nullptr until written).
#include "../families.hpp"

namespace proprio::drivers::detail {

std::unique_ptr<ImuParser> make_valve_parser(std::string_view, const ParserConfig&, std::string&) {
  return nullptr;
}

const DeviceProtocol* find_valve_protocol(std::string_view) noexcept { return nullptr; }

}  // namespace proprio::drivers::detail
