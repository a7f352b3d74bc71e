// `ibr-scene --check --json` (scene/check_json.hpp).
#include "scene/check_json.hpp"

namespace ibr {

Json check_lines_json(const std::vector<ComponentCheck>& checks, const std::string& units) {
  Json out = Json::array();
  for (const ComponentCheck& c : checks) {
    Json j{{"name", c.name},
           {"width", c.width},
           {"height", c.height},
           {"depth_kind", depth_kind_name(c.depth_kind)},
           {"valid_fraction", c.valid_fraction},
           {"sky_fraction", c.sky_fraction},
           {"depth_min", c.depth_min},
           {"depth_max", c.depth_max},
           {"units", units}};
    // What the manifest's "depth_uncertainty" would say.
    if (!c.estimated.exact()) j["depth_uncertainty_estimated"] = uncertainty_json(c.estimated);
    out.push_back(std::move(j));
  }
  return out;
}

}  // namespace ibr
