#include "state/workspace.hpp"

#include "core/json_io.hpp"

namespace ibr {

Result<Workspace> open_workspace(const std::filesystem::path& scene_path,
                                 const std::string& state_path,
                                 const std::set<std::string>& disabled) {
  Workspace w;
  if (state_path.empty()) {
    auto base = load_scene(scene_path, disabled);
    if (base && base->components[0].skipped) {  // it gives the initial display view
      std::set<std::string> skip = disabled;
      skip.erase(base->components[0].name);
      base = load_scene(scene_path, skip);
    }
    if (!base) return std::unexpected(base.error());
    w.state = initial_state(*base);
    w.scenes.push_back(std::move(*base));
    return w;
  }
  const std::string source = state_path == "-" ? "standard input" : state_path;
  IBR_TRY(j, read_json_file(state_path));
  const std::filesystem::path folder =
      state_path == "-" ? std::filesystem::path() : std::filesystem::path(state_path).parent_path();
  IBR_TRY(state, parse_state(j, source, folder));
  std::set<std::string> off(state.render.disabled.begin(), state.render.disabled.end());
  off.insert(disabled.begin(), disabled.end());
  for (std::uint32_t k = 0; k < state.scenes.size(); ++k) {
    std::set<std::string> skip = unused_components(state, k, off);
    const std::filesystem::path p =
        k == 0 ? scene_path : std::filesystem::path(state.scenes[k].path);
    auto scene = load_scene(p, skip);
    // The base scene's first component gives the initial display view (ibr-view reset):
    // read its header too unless it is disabled here.
    if (scene && k == 0 && scene->components[0].skipped &&
        !disabled.count(scene->components[0].name)) {
      skip.erase(scene->components[0].name);
      scene = load_scene(p, skip);
    }
    if (!scene) {
      if (k == 0) return std::unexpected(scene.error());
      return fail(source + ": scenes[" + std::to_string(k) + "]: imported scene: " +
                  scene.error().message);
    }
    w.scenes.push_back(std::move(*scene));
  }
  IBR_CHECK(check_state_scenes(state, w.scenes, source));
  w.state = std::move(state);
  return w;
}

const ComponentInfo& component_info(std::span<const Scene> scenes, const State& state,
                                    std::size_t c) {
  const ComponentRef& ref = state.components[c];
  for (const ComponentInfo& info : scenes[ref.scene].components) {
    if (info.name == ref.component) return info;
  }
  return scenes[ref.scene].components.front();  // unreachable after check_state_scenes
}

}  // namespace ibr
