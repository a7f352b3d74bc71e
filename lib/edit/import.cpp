// Import of scenes and edited scenes: thesis §5.10 (enlarging the masks of every layer with
// all-off masks for the new reference images, the import as a new layer) and §5.11 (importing
// a saved, edited scene: its layers appended, placed by C_new = C_current · C_init⁻¹ · C_old).
// Here the placement is one world_from_object per sublayer, composed in double.
#include "edit/import.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "edit/layers.hpp"
#include "state/check.hpp"

namespace ibr {

std::optional<double> metres_per_unit(const std::string& units) {
  static const std::map<std::string, double> table = {
      {"m", 1.0}, {"cm", 0.01}, {"mm", 0.001}, {"km", 1000.0}, {"in", 0.0254}, {"ft", 0.3048}};
  auto it = table.find(units);
  if (it == table.end()) return std::nullopt;
  return it->second;
}

Result<double> unit_scale(const Scene& base, const Scene& imported) {
  if (base.units == imported.units) return 1.0;
  auto b = metres_per_unit(base.units), i = metres_per_unit(imported.units);
  if (b && i) return *i / *b;
  const Scene& unknown = b ? imported : base;
  return fail(unknown.manifest_path.string() + ": units \"" + unknown.units +
              "\" cannot be converted to \"" + (b ? base.units : imported.units) +
              "\" (known: m, cm, mm, km, in, ft); place the import with --transform");
}

glm::dmat4 view_placement(const Camera& current, const Camera& initial, double scale) {
  // x_base = e_cur + scale · R_cur · R_initᵀ · (x_imported − e_init), R = camera_axes.
  const glm::dmat3 A = scale * camera_axes(current) * glm::transpose(camera_axes(initial));
  glm::dmat4 m(A);
  m[3] = glm::dvec4(current.eyep - A * initial.eyep, 1.0);
  // The same camera (a scene imported into itself) gives identity up to rounding: make it
  // exact, so the import is "not moved" and draws as one mesh with the base.
  double off = 0;
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) off = std::max(off, std::abs(m[c][r] - (c == r ? 1.0 : 0.0)));
  }
  const double size = 1.0 + glm::length(current.eyep) + glm::length(initial.eyep);
  return off <= 1e-12 * size ? glm::dmat4(1.0) : m;
}

namespace {

bool same_scene(const Scene& a, const Scene& b) {
  std::error_code e1, e2;
  const auto pa = std::filesystem::weakly_canonical(a.manifest_path, e1);
  const auto pb = std::filesystem::weakly_canonical(b.manifest_path, e2);
  return !e1 && !e2 && pa == pb && fingerprint_difference(a.fingerprint, b.fingerprint, b).empty();
}

std::string unique_component_name(const State& s, const std::string& want) {
  auto taken = [&](const std::string& n) {
    for (const ComponentRef& c : s.components) {
      if (c.name == n) return true;
    }
    return false;
  };
  std::string name = want;
  for (int k = 2; taken(name); ++k) name = want + "-" + std::to_string(k);
  return name;
}

std::string unique_layer_name(const State& s, const std::string& want) {
  std::string name = want;
  for (int k = 2; !check_layer_name(s, name, -1); ++k) name = want + "-" + std::to_string(k);
  return name;
}

}  // namespace

Result<ImportSummary> apply_import(Workspace& base, const Workspace& other,
                                   const DisplayView& current, const ImportOptions& opt) {
  State& s = base.state;
  const State& o = other.state;
  ImportSummary out;
  switch (opt.place) {
    case Placement::kView: {
      IBR_TRY(init, find_view(o, ""));
      IBR_TRY(scale, unit_scale(base.scenes[0], other.scenes[0]));
      out.placement = view_placement(current.camera, init->camera, scale);
      break;
    }
    case Placement::kWorld: {
      IBR_TRY(scale, unit_scale(base.scenes[0], other.scenes[0]));
      out.placement = glm::dmat4(scale);
      out.placement[3][3] = 1.0;
      break;
    }
    case Placement::kTransform:
      out.placement = opt.transform;
      break;
  }
  IBR_CHECK(check_world_from_object(out.placement));
  std::string name = opt.name;
  if (name.empty()) {
    const Scene& os = other.scenes[0];
    name = unique_layer_name(s, os.name.empty() ? "import" : os.name);
  } else {
    IBR_CHECK(check_layer_name(s, name, -1));
  }

  // Which imported components the imported layers show; the others are not brought.
  std::vector<bool> shown(o.components.size(), false);
  for (const Layer& l : o.layers) {
    for (const Sublayer& sub : l.sublayers) {
      for (std::size_t c = 0; c < o.components.size(); ++c)
        shown[c] = shown[c] || sub.masks[c] != "none";
    }
  }
  // Imported scenes -> base scene indices (each scene once).
  std::vector<std::int64_t> scene_map(o.scenes.size(), -1);
  auto scene_index = [&](std::size_t k) {
    if (scene_map[k] >= 0) return std::uint32_t(scene_map[k]);
    for (std::size_t b = 0; b < base.scenes.size(); ++b) {
      if (same_scene(base.scenes[b], other.scenes[k])) return std::uint32_t(scene_map[k] = b);
    }
    s.scenes.push_back(
        {other.scenes[k].manifest_path.generic_string(), other.scenes[k].fingerprint});
    base.scenes.push_back(other.scenes[k]);
    ++out.scenes_added;
    return std::uint32_t(scene_map[k] = std::int64_t(base.scenes.size() - 1));
  };
  // Imported components -> base component indices (each component of a scene once).
  const std::size_t before = s.components.size();
  std::vector<std::int64_t> comp_map(o.components.size(), -1);
  for (std::size_t c = 0; c < o.components.size(); ++c) {
    if (!shown[c]) continue;
    const ComponentRef& oc = o.components[c];
    const std::uint32_t sc = scene_index(oc.scene);
    for (std::size_t b = 0; b < s.components.size(); ++b) {
      if (s.components[b].scene == sc && s.components[b].component == oc.component) comp_map[c] = b;
    }
    if (comp_map[c] >= 0) continue;
    const Scene& scene = base.scenes[sc];
    std::string prefix =
        scene.name.empty() ? scene.manifest_path.parent_path().filename().string() : scene.name;
    ComponentRef nc = oc;
    nc.scene = sc;
    nc.name = unique_component_name(s, sc == 0 ? oc.component : prefix + "/" + oc.component);
    comp_map[c] = std::int64_t(s.components.size());
    s.components.push_back(nc);
  }
  out.components_added = std::uint32_t(s.components.size() - before);
  const std::size_t n = s.components.size();
  auto widen = [&](std::vector<Sublayer>& subs) {
    for (Sublayer& sub : subs) sub.masks.resize(n, "none");
  };
  for (Layer& l : s.layers) widen(l.sublayers);
  if (s.clipboard) widen(s.clipboard->sublayers);

  // The imported layers, placed.
  auto placed = [&](const Sublayer& sub) {
    Sublayer p;
    p.world_from_object = out.placement * sub.world_from_object;
    p.masks.assign(n, "none");
    for (std::size_t c = 0; c < o.components.size(); ++c) {
      if (comp_map[c] >= 0) p.masks[comp_map[c]] = sub.masks[c];
    }
    for (const auto& [c, text] : sub.paint) {  // paint comes with its pixels
      if (comp_map[c] >= 0) p.paint[std::uint32_t(comp_map[c])] = text;
    }
    for (const auto& [c, text] : sub.surface) {  // and the surfaces ibr-fill made
      if (comp_map[c] >= 0) p.surface[std::uint32_t(comp_map[c])] = text;
    }
    return p;
  };
  const std::uint32_t first = std::uint32_t(s.layers.size());
  if (opt.keep_layers) {
    for (const Layer& l : o.layers) {
      Layer nl{unique_layer_name(s, name + "/" + l.name), {}};
      for (const Sublayer& sub : l.sublayers) nl.sublayers.push_back(placed(sub));
      s.layers.push_back(std::move(nl));
    }
    s.active_layer = first + o.active_layer;
  } else {
    Layer nl{name, {}};
    for (const Layer& l : o.layers) {
      for (const Sublayer& sub : l.sublayers) nl.sublayers.push_back(placed(sub));
    }
    s.layers.push_back(std::move(nl));
    s.active_layer = first;
  }
  out.layers_added = std::uint32_t(s.layers.size() - first);
  for (std::size_t l = first; l < s.layers.size(); ++l)
    out.sublayers += s.layers[l].sublayers.size();
  return out;
}

}  // namespace ibr
