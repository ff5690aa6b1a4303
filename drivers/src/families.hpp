// Internal: one factory per protocol family; each returns nullptr for a name it does not own
// (leaving `error` empty) or for a bad config (setting `error`).
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "proprio/drivers/parser_factory.hpp"

namespace proprio::drivers::detail {

std::unique_ptr<ImuParser> make_valve_parser(std::string_view name, const ParserConfig&, std::string& error);
std::unique_ptr<ImuParser> make_sony_parser(std::string_view name, const ParserConfig&, std::string& error);
std::unique_ptr<ImuParser> make_nintendo_parser(std::string_view name, const ParserConfig&, std::string& error);
std::unique_ptr<ImuParser> make_razer_parser(std::string_view name, const ParserConfig&, std::string& error);

}  // namespace proprio::drivers::detail
