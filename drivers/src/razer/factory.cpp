// Family factory for the Razer Hydra (documented layout only; see hydra.hpp).
#include "../families.hpp"
#include "proprio/drivers/razer/hydra.hpp"
#include "proprio/drivers/razer/hydra_protocol.hpp"

namespace proprio::drivers::detail {

std::unique_ptr<ImuParser> make_razer_parser(std::string_view name, const ParserConfig& config, std::string& error) {
  if (name != "hydra") return nullptr;
  if (!config.config_json.empty() || !config.feature_reports.empty()) {
    error = "the Hydra parser takes no calibration (it reports absolute poses)";
    return nullptr;
  }
  return std::make_unique<razer::HydraParser>();
}

const DeviceProtocol* find_razer_protocol(std::string_view name) noexcept {
  return name == razer::kProtocol.name ? &razer::kProtocol : nullptr;
}

}  // namespace proprio::drivers::detail
