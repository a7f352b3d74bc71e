// ibr-synth's dining room as a test scene with ground truth (tests of ibr-cut --whole and
// ibr-fill): its references, their object ids, ground-truth selections of an object, and a cut
// of an object selected by its ground-truth mask.
#pragma once

#include <filesystem>
#include <vector>

#include "gl/context.hpp"
#include "raster/selection.hpp"
#include "scene/scene.hpp"
#include "state/state.hpp"
#include "synth/synth.hpp"

namespace ibr::testdata {

struct Room {
  synth::Scene truth;
  Scene scene;
  std::vector<Image> ids;  // per reference, object ids
};

// The dining room's `views` references of 640x480 written to `dir`; with `noise`
// (synth/depth_noise.hpp), its depth degraded as a capture's and packed as ibr-scene --pack packs
// it (fused). Failures are test failures.
Room make_room(const std::filesystem::path& dir, synth::Layout layout, int views, gl::Context& gl,
               const char* noise = "none");

// The object's id (a test failure and -1 for an unknown name).
float object_id(const Room& room, const std::string& name);

// The ground-truth mask of object `id` in `view`.
Selection truth_selection(const Room& room, const Camera& view, float id, gl::Context& gl);

// Cuts object `id` selected by its ground-truth mask in `view` (edit/take.hpp), with `whole`
// (ibr-cut --whole) or not, and `more` or not.
State cut_object(const Room& room, State state, const DisplayView& view, float id, bool whole,
                 bool more, gl::Context& gl);

}  // namespace ibr::testdata
