// Internal: one factory per protocol family; each returns nullptr for a name it does not own
// (leaving `error` empty) or for a bad config (setting `error`).
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "proprio/drivers/parser_factory.hpp"
#include "proprio/drivers/protocol.hpp"

namespace proprio::drivers::detail {

std::unique_ptr<ImuParser> make_valve_parser(std::string_view name, const ParserConfig&, std::string& error);
std::unique_ptr<ImuParser> make_sony_parser(std::string_view name, const ParserConfig&, std::string& error);
std::unique_ptr<ImuParser> make_nintendo_parser(std::string_view name, const ParserConfig&, std::string& error);
std::unique_ptr<ImuParser> make_razer_parser(std::string_view name, const ParserConfig&, std::string& error);

// Each family's start-up/keep-alive table; nullptr for names it does not own.
const DeviceProtocol* find_valve_protocol(std::string_view name) noexcept;
const DeviceProtocol* find_sony_protocol(std::string_view name) noexcept;
const DeviceProtocol* find_nintendo_protocol(std::string_view name) noexcept;
const DeviceProtocol* find_razer_protocol(std::string_view name) noexcept;

}  // namespace proprio::drivers::detail
