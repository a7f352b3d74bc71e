#include "state/state.hpp"

#include <cmath>
#include <set>

#include "core/file_io.hpp"
#include "state/check.hpp"

namespace ibr {

State initial_state(const Scene& scene) {
  State s;
  s.scenes.push_back({scene.manifest_path.generic_string(), scene.fingerprint});
  Sublayer sub;
  for (const ComponentInfo& c : scene.components) {
    s.components.push_back({0, c.name, c.name, c.camera.width, c.camera.height});
    sub.masks.push_back("all");
  }
  s.layers.push_back({"layer0", {sub}});
  s.views.push_back({"main", scene.components[0].camera});
  return s;
}

namespace {

Json sublayer_json(const Sublayer& sub, const State& s) {
  Json masks = Json::object();
  for (std::size_t k = 0; k < sub.masks.size(); ++k) masks[s.components[k].name] = sub.masks[k];
  Json j{{"world_from_object", rows_of(sub.world_from_object)}, {"masks", masks}};
  if (!sub.paint.empty()) {
    Json paint = Json::object();
    for (const auto& [c, text] : sub.paint) paint[s.components[c].name] = text;
    j["paint"] = paint;
  }
  if (!sub.surface.empty()) {
    Json surface = Json::object();
    for (const auto& [c, text] : sub.surface) surface[s.components[c].name] = text;
    j["surface"] = surface;
  }
  return j;
}

Sublayer parse_sublayer(const JsonField& f, const State& s) {
  f.require_object();
  f.allow_only({"world_from_object", "masks", "paint", "surface"});
  Sublayer sub;
  sub.world_from_object = mat4_from_rows(f.at("world_from_object").matrix(4, 4));
  JsonField masks = f.at("masks");
  masks.require_object();
  if (masks.json().size() != s.components.size()) {
    masks.error("expected one mask per component (" + std::to_string(s.components.size()) + ")");
  }
  for (const ComponentRef& c : s.components) {
    JsonField mf = masks.at(c.name);
    sub.masks.push_back(mf.string());
  }
  for (const char* key : {"paint", "surface"}) {
    if (!f.has(key)) continue;
    JsonField per = f.at(key);
    per.require_object();
    auto& into = std::string(key) == "paint" ? sub.paint : sub.surface;
    for (auto it = per.json().begin(); it != per.json().end(); ++it) {
      std::uint32_t c = 0;
      while (c < s.components.size() && s.components[c].name != it.key()) ++c;
      JsonField pf = per.at(it.key());
      if (c == s.components.size()) pf.error("no component \"" + it.key() + "\"");
      into[c] = pf.string();
    }
  }
  return sub;
}

// Whether any sublayer (of a layer or the clipboard) has disparities: a version 2 state.
bool holds_surfaces(const State& s) {
  for (const Layer& l : s.layers) {
    for (const Sublayer& sub : l.sublayers) {
      if (!sub.surface.empty()) return true;
    }
  }
  if (s.clipboard) {
    for (const Sublayer& sub : s.clipboard->sublayers) {
      if (!sub.surface.empty()) return true;
    }
  }
  return false;
}

}  // namespace

Json state_to_json(const State& s, const std::filesystem::path& folder) {
  Json scenes = Json::array(), comps = Json::array(), layers = Json::array(), views = Json::array();
  for (std::size_t k = 0; k < s.scenes.size(); ++k) {  // [0]: as given to -s (informational)
    const SceneRef& r = s.scenes[k];
    scenes.push_back({{"path", k == 0 ? r.path : relative_to(r.path, folder)},
                      {"fingerprint", fingerprint_to_json(r.fingerprint)}});
  }
  for (const ComponentRef& c : s.components) {
    Json e{{"scene", c.scene}, {"name", c.name}, {"width", c.width}, {"height", c.height}};
    if (c.component != c.name) e["component"] = c.component;
    comps.push_back(std::move(e));
  }
  for (const Layer& l : s.layers) {
    Json subs = Json::array();
    for (const Sublayer& sub : l.sublayers) subs.push_back(sublayer_json(sub, s));
    layers.push_back({{"name", l.name}, {"sublayers", subs}});
  }
  for (const DisplayView& v : s.views) {
    views.push_back({{"name", v.name}, {"camera", sized_camera_to_json(v.camera)}});
  }
  Json clip = nullptr;
  if (s.clipboard) {
    Json subs = Json::array();
    for (const Sublayer& sub : s.clipboard->sublayers) subs.push_back(sublayer_json(sub, s));
    clip = {{"source_layer", s.clipboard->source_layer}, {"sublayers", subs}};
  }
  return Json{{"ibr_state", holds_surfaces(s) ? kStateVersion : kOldestStateVersion},
              {"scenes", scenes},
              {"components", comps},
              {"layers", layers},
              {"active_layer", s.active_layer},
              {"views", views},
              {"active_view", s.active_view},
              {"clipboard", clip},
              {"render",
               {{"mode", std::string(render_mode_name(s.render.mode))},
                {"skin_threshold", s.render.skin_threshold},
                {"disabled", s.render.disabled},
                {"dim_inactive", s.render.dim_inactive},
                {"show_only_active", s.render.show_only_active}}}};
}

Result<State> parse_state(const Json& j, const std::string& source,
                          const std::filesystem::path& folder) {
  try {
    JsonField root(j, source, "");
    root.require_object();
    if (!root.has("ibr_state")) root.error("not an ibr state (no \"ibr_state\" field)");
    const long long version = root.at("ibr_state").integer();
    if (version < kOldestStateVersion || version > kStateVersion) {
      root.at("ibr_state")
          .error("unsupported state version " + std::to_string(version) + " (this ibr reads " +
                 std::to_string(kOldestStateVersion) + " to " + std::to_string(kStateVersion) +
                 ")");
    }
    root.allow_only({"ibr_state", "scenes", "components", "layers", "active_layer", "views",
                     "active_view", "clipboard", "render"});
    State s;
    JsonField scenes = root.at("scenes");
    for (std::size_t k = 0; k < scenes.size(); ++k) {
      JsonField f = scenes.at(k);
      f.allow_only({"path", "fingerprint"});
      std::filesystem::path p(k == 0 ? f.at("path").string() : f.at("path").path_string());
      if (k > 0 && p.is_relative()) p = (folder / p).lexically_normal();
      s.scenes.push_back({p.generic_string(), fingerprint_from_json(f.at("fingerprint"))});
    }
    JsonField comps = root.at("components");
    if (comps.size() > kMaxComponents)
      comps.error("more than " + std::to_string(kMaxComponents) + " components");
    for (std::size_t k = 0; k < comps.size(); ++k) {
      JsonField f = comps.at(k);
      f.allow_only({"scene", "name", "component", "width", "height"});
      ComponentRef c;
      long long sc = f.at("scene").integer();
      if (sc < 0 || sc >= (long long)s.scenes.size()) f.at("scene").error("no such scene index");
      c.scene = std::uint32_t(sc);
      c.name = f.at("name").nonempty_string();
      c.component = f.has("component") ? f.at("component").nonempty_string() : c.name;
      long long w = f.at("width").integer(), h = f.at("height").integer();
      if (w <= 0 || h <= 0 || w > kMaxImagePixels / h) f.error("bad component size");
      c.width = int(w), c.height = int(h);
      s.components.push_back(c);
    }
    JsonField layers = root.at("layers");
    if (layers.size() > kMaxLayers)
      layers.error("more than " + std::to_string(kMaxLayers) + " layers");
    for (std::size_t k = 0; k < layers.size(); ++k) {
      JsonField f = layers.at(k);
      f.allow_only({"name", "sublayers"});
      Layer l;
      l.name = f.at("name").nonempty_string();
      JsonField subs = f.at("sublayers");
      if (subs.size() > kMaxLayers)
        subs.error("more than " + std::to_string(kMaxLayers) + " sublayers");
      for (std::size_t q = 0; q < subs.size(); ++q)
        l.sublayers.push_back(parse_sublayer(subs.at(q), s));
      s.layers.push_back(std::move(l));
    }
    long long active = root.at("active_layer").integer();  // no layers: check_state says so
    if (!s.layers.empty() && (active < 0 || active >= (long long)s.layers.size())) {
      root.at("active_layer")
          .error("layer " + std::to_string(active) + " out of range (0.." +
                 std::to_string(s.layers.size() - 1) + ")");
    }
    s.active_layer = std::uint32_t(active);
    JsonField views = root.at("views");
    if (views.size() > kMaxLayers)
      views.error("more than " + std::to_string(kMaxLayers) + " views");
    for (std::size_t k = 0; k < views.size(); ++k) {
      JsonField f = views.at(k);
      f.allow_only({"name", "camera"});
      DisplayView v;
      v.name = f.at("name").nonempty_string();
      v.camera = parse_sized_camera(f.at("camera"));
      s.views.push_back(std::move(v));
    }
    s.active_view = root.at("active_view").nonempty_string();
    JsonField clip = root.at("clipboard");
    if (!clip.json().is_null()) {
      clip.allow_only({"source_layer", "sublayers"});
      Clipboard c;
      long long src = clip.at("source_layer").integer();
      if (src < 0 || src >= (long long)s.layers.size())
        clip.at("source_layer").error("layer out of range");
      c.source_layer = std::uint32_t(src);
      JsonField subs = clip.at("sublayers");
      for (std::size_t q = 0; q < subs.size(); ++q)
        c.sublayers.push_back(parse_sublayer(subs.at(q), s));
      s.clipboard = std::move(c);
    }
    JsonField r = root.at("render");
    r.allow_only({"mode", "skin_threshold", "disabled", "dim_inactive", "show_only_active"});
    const auto mode = parse_render_mode(r.at("mode").string());
    if (!mode) r.at("mode").error("must be point, line or triangle");
    s.render.mode = *mode;
    s.render.skin_threshold = r.at("skin_threshold").number();
    JsonField dis = r.at("disabled");
    for (std::size_t k = 0; k < dis.size(); ++k) {
      s.render.disabled.push_back(dis.at(k).string());
    }
    if (!r.at("dim_inactive").json().is_boolean())
      r.at("dim_inactive").error("expected true or false");
    if (!r.at("show_only_active").json().is_boolean())
      r.at("show_only_active").error("expected true or false");
    s.render.dim_inactive = r.at("dim_inactive").json().get<bool>();
    s.render.show_only_active = r.at("show_only_active").json().get<bool>();
    // The fields were of the right types; now what they say (shared with write_state).
    if (auto ok = check_state(s); !ok) return fail_with(source, ok.error());
    return s;
  } catch (const ErrorException& e) {
    return std::unexpected(e.error);
  }
}

Status write_state(const std::filesystem::path& path, const State& state) {
  // A motion that overflowed (or a NaN factor) must not produce a file no tool can read.
  if (auto ok = check_state(state); !ok)
    return fail("not writing an invalid state: " + ok.error().message);
  const std::filesystem::path folder = path == "-" ? std::filesystem::path() : path.parent_path();
  return write_file_atomic(path, dump_json(state_to_json(state, folder)));
}

Result<const DisplayView*> find_view(const State& state, const std::string& name) {
  const std::string& want = name.empty() ? state.active_view : name;
  for (const DisplayView& v : state.views) {
    if (v.name == want) return &v;
  }
  std::string known;
  for (const DisplayView& v : state.views) known += (known.empty() ? "" : ", ") + v.name;
  return fail("no display view \"" + want + "\" (views: " + known + ")");
}

}  // namespace ibr
