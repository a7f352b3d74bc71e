// Import (thesis §5.10-5.11, docs/design.md §6.7): another scene, or an edited scene (its state),
// becomes part of this one. Its components are appended (each scene and component once:
// importing one scene twice shares its pixels, image-based clip art), every existing sublayer
// and the clipboard gain all-off masks for them, and the import becomes a new layer placed by
// a world_from_object transform: nothing is added but masks and transforms.
#pragma once

#include <glm/glm.hpp>
#include <optional>
#include <string>

#include "state/workspace.hpp"

namespace ibr {

enum class Placement {
  kView,       // the display camera sees the import as the imported scene's view saw it
  kWorld,      // keep the imported scene's world coordinates (scenes captured in one frame)
  kTransform,  // an explicit world_from_object
};

struct ImportOptions {
  std::string name;  // the new layer's name; empty: the imported scene's name (made unique)
  Placement place = Placement::kView;
  glm::dmat4 transform{1.0};  // kTransform: base world from imported world, affine
  bool keep_layers = false;   // one layer per imported layer instead of one for all
};

// Metres per unit for the manifest's "units" ("m", "cm", "mm", "km", "in", "ft"); nullopt for
// any other (or empty) name.
std::optional<double> metres_per_unit(const std::string& units);

// The scale from the imported scene's units to the base scene's: 1 for the same name, the
// ratio of metres_per_unit when both are known; an error naming the unknown one when the names
// differ and one is not known (a silent 1 would put a "yd" scene into an "m" one unscaled).
Result<double> unit_scale(const Scene& base, const Scene& imported);

// kView's transform, base world from imported world (thesis C_new = C_current · C_init⁻¹ ·
// C_old, applied to poses so the import keeps its shape): the point the imported view `initial`
// sees at camera-frame position q is put where `current` has q · `scale`. With equal
// intrinsics the display shows exactly what `initial` showed; `scale` (unit_scale) keeps the
// import its physical size (about the display eye, so the view still looks the same).
glm::dmat4 view_placement(const Camera& current, const Camera& initial, double scale);

struct ImportSummary {
  std::uint32_t scenes_added = 0, components_added = 0, layers_added = 0, sublayers = 0;
  glm::dmat4 placement{1.0};
};

// Imports `other` (a scene with its initial state, or an edited scene: all its layers, with
// their transforms composed with the placement; its clipboard, views and render settings are
// not taken) into `base`, placed for the display view `current`. The new layer is active.
// Components that the imported layers never show are not added. In place.
Result<ImportSummary> apply_import(Workspace& base, const Workspace& other,
                                   const DisplayView& current, const ImportOptions& options);

}  // namespace ibr
