// What an editing tool works on: the base scene (-s), the state (-i, or the initial state) and
// the scenes the state imported (thesis §5.10-5.11, docs/design.md §5.2, §6.7), each loaded once.
// Imported scenes' paths are resolved against the state file's folder (the working directory
// when the state comes from standard input); a scene that moved, or whose manifest changed
// since the import, is refused with a message naming it.
#pragma once

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "scene/scene.hpp"
#include "state/state.hpp"

namespace ibr {

struct Workspace {
  std::vector<Scene> scenes;  // scenes[k] for state.scenes[k]; [0] = the base scene
  State state;
};

// Loads the base scene and the state of `state_path` ("-" = standard input; empty = the
// initial state) with every scene it imports. Economy (docs/design.md §7): components that no layer
// or clipboard sublayer has on, and those disabled (the state's list and `disabled`, state
// component names), are loaded with `skip` (their files are never opened), except the base
// scene's component 0 when it is not in `disabled` (it gives the initial display view).
Result<Workspace> open_workspace(const std::filesystem::path& scene_path,
                                 const std::string& state_path,
                                 const std::set<std::string>& disabled = {});

// The manifest entry of state component `c`.
const ComponentInfo& component_info(std::span<const Scene> scenes, const State& state,
                                    std::size_t c);

}  // namespace ibr
