// Reading the scene and the state an editing tool starts from (-s, -i), shared by the tools.
#pragma once

#include <string>

#include "scene/scene.hpp"
#include "state/state.hpp"

namespace ibr::tool {

struct Loaded {
  Scene scene;
  State state;
};

// The scene, and the state of `state_path` ("-" = stdin), or the initial state when empty.
inline Result<Loaded> load_scene_and_state(const std::string& scene_path,
                                           const std::string& state_path) {
  IBR_TRY(scene, load_scene(scene_path));
  Loaded l{std::move(scene), {}};
  if (state_path.empty()) {
    l.state = initial_state(l.scene);
  } else {
    IBR_TRY(st, read_state(state_path, l.scene));
    l.state = std::move(st);
  }
  return l;
}

}  // namespace ibr::tool
