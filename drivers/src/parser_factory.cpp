#include "proprio/drivers/parser_factory.hpp"

#include <array>

#include "families.hpp"

namespace proprio::drivers {

namespace {
constexpr std::array<std::string_view, 15> kNames{
    "vive-hmd",     "index-hmd",    "index-controller", "watchman-vive-wand", "watchman-index-controller",
    "ds4-usb",      "ds4-bt",
    "dualsense-usb", "dualsense-bt", "joycon-left",      "joycon-right", "psmove-zcm1",
    "psmove-zcm2",  "psvr",         "hydra"};
}

std::span<const std::string_view> parser_names() noexcept { return kNames; }

std::unique_ptr<ImuParser> make_parser(std::string_view name, const ParserConfig& config,
                                       std::string& error) {
  error.clear();
  using Factory = std::unique_ptr<ImuParser> (*)(std::string_view, const ParserConfig&, std::string&);
  for (Factory f : {&detail::make_valve_parser, &detail::make_sony_parser,
                    &detail::make_nintendo_parser, &detail::make_razer_parser}) {
    if (auto parser = f(name, config, error)) return parser;
    if (!error.empty()) return nullptr;
  }
  error = "unknown device '" + std::string(name) + "' (proprio decode --help lists the names)";
  return nullptr;
}

const DeviceProtocol* find_protocol(std::string_view name) noexcept {
  for (auto f : {&detail::find_valve_protocol, &detail::find_sony_protocol,
                 &detail::find_nintendo_protocol, &detail::find_razer_protocol}) {
    if (const DeviceProtocol* p = f(name)) return p;
  }
  return nullptr;
}

}  // namespace proprio::drivers
