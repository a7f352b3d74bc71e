// Binding a parsed state to its loaded scenes (state/state.hpp): fingerprints, components and
// their sizes; reading a state of one scene; the components a state never needs.
#include <set>

#include "core/file_io.hpp"
#include "state/state.hpp"

namespace ibr {

Status check_state_scenes(State& s, std::span<const Scene> scenes, const std::string& source) {
  if (scenes.size() != s.scenes.size()) {
    return fail(source + ": the state draws from " + std::to_string(s.scenes.size()) + " scenes, " +
                std::to_string(scenes.size()) + " given");
  }
  for (std::size_t k = 0; k < scenes.size(); ++k) {
    const SceneRef& r = s.scenes[k];
    const Scene& sc = scenes[k];
    const std::string what = fingerprint_difference(r.fingerprint, sc.fingerprint, sc);
    if (what.empty()) continue;
    if (k == 0 && r.path == sc.manifest_path.generic_string()) {
      return fail(source + ": scenes[0]: scene " + r.path +
                  " has changed since the state was made: " + what);
    }
    if (k == 0) {
      return fail(source + ": scenes[0]: the state was made from scene " + r.path + ", not from " +
                  sc.manifest_path.string() + ": " + what);
    }
    return fail(source + ": scenes[" + std::to_string(k) + "]: imported scene " +
                sc.manifest_path.string() + " has changed since the import: " + what);
  }
  for (std::size_t k = 0; k < scenes.size(); ++k)
    s.scenes[k].fingerprint = merge_fingerprints(s.scenes[k].fingerprint, scenes[k].fingerprint);
  for (std::size_t k = 0; k < s.components.size(); ++k) {
    const ComponentRef& c = s.components[k];
    const Scene& sc = scenes[c.scene];
    const ComponentInfo* info = nullptr;
    for (const ComponentInfo& ci : sc.components) info = ci.name == c.component ? &ci : info;
    const std::string where = source + ": components[" + std::to_string(k) + "]";
    if (!info) {
      return fail(where + ": no component \"" + c.component + "\" in " + sc.manifest_path.string());
    }
    if (!info->skipped && (info->camera.width != c.width || info->camera.height != c.height)) {
      return fail(where + ": size " + std::to_string(c.width) + "x" + std::to_string(c.height) +
                  " differs from the scene's component (" + std::to_string(info->camera.width) +
                  "x" + std::to_string(info->camera.height) + ")");
    }
  }
  s.scenes[0].path = scenes[0].manifest_path.generic_string();
  return {};
}

Result<State> state_from_json(const Json& j, const std::string& source, const Scene& base) {
  IBR_TRY(s, parse_state(j, source, {}));
  IBR_CHECK(check_state_scenes(s, std::span<const Scene>(&base, 1), source));
  return s;
}

Result<State> read_state(const std::filesystem::path& path, const Scene& base) {
  IBR_TRY(j, read_json_file(path));
  return state_from_json(j, path == "-" ? "standard input" : path.string(), base);
}

std::set<std::string> unused_components(const State& s, std::uint32_t scene,
                                        const std::set<std::string>& disabled) {
  std::set<std::string> out;
  auto on = [&](std::size_t c, const std::vector<Sublayer>& subs) {
    for (const Sublayer& sub : subs) {
      if (sub.masks[c] != "none") return true;
    }
    return false;
  };
  for (std::size_t c = 0; c < s.components.size(); ++c) {
    const ComponentRef& cr = s.components[c];
    if (cr.scene != scene) continue;
    bool used = false;
    for (const Layer& l : s.layers) used = used || on(c, l.sublayers);
    if (s.clipboard) used = used || on(c, s.clipboard->sublayers);
    if (!used || disabled.count(cr.name)) out.insert(cr.component);
  }
  return out;
}

}  // namespace ibr
