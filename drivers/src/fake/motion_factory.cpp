#include "proprio/drivers/fake/motion_factory.hpp"

#include <cctype>

#include "proprio/drivers/fake/bvh_motion.hpp"
#include "proprio/drivers/fake/scenarios.hpp"

namespace proprio::drivers::fake {

namespace {
bool ends_with_bvh(std::string_view s) {
  if (s.size() < 4) return false;
  const std::string_view ext = s.substr(s.size() - 4);
  return ext[0] == '.' && std::tolower(static_cast<unsigned char>(ext[1])) == 'b' &&
         std::tolower(static_cast<unsigned char>(ext[2])) == 'v' && std::tolower(static_cast<unsigned char>(ext[3])) == 'h';
}
}  // namespace

std::unique_ptr<MotionSource> make_motion_source(std::string_view spec, float height_m, std::string& error) {
  if (ends_with_bvh(spec)) return BvhMotionSource::load(std::string(spec), error);
  return make_scenario(spec.empty() ? std::string_view("demo") : spec, height_m, error);
}

}  // namespace proprio::drivers::fake
