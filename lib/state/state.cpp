#include "state/state.hpp"

#include <cmath>
#include <set>

#include "core/file_io.hpp"

namespace ibr {

Status check_world_from_object(const glm::dmat4& m) {
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) {
      if (!std::isfinite(m[c][r])) return fail("the transform is not finite");
    }
  }
  if (m[0][3] != 0 || m[1][3] != 0 || m[2][3] != 0 || m[3][3] != 1)
    return fail("the transform is not affine (its last row must be 0 0 0 1)");
  const glm::dmat3 a(m);
  const double axes = glm::length(a[0]) * glm::length(a[1]) * glm::length(a[2]);
  if (!(std::abs(glm::determinant(a)) > 1e-12 * axes)) return fail("the transform is singular");
  return {};
}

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
  return j;
}

Sublayer parse_sublayer(const JsonField& f, const State& s) {
  f.require_object();
  f.allow_only({"world_from_object", "masks", "paint"});
  Sublayer sub;
  sub.world_from_object = mat4_from_rows(f.at("world_from_object").matrix(4, 4));
  if (auto ok = check_world_from_object(sub.world_from_object); !ok)
    f.at("world_from_object").error(ok.error().message);
  JsonField masks = f.at("masks");
  masks.require_object();
  if (masks.json().size() != s.components.size()) {
    masks.error("expected one mask per component (" + std::to_string(s.components.size()) + ")");
  }
  for (const ComponentRef& c : s.components) {
    JsonField mf = masks.at(c.name);
    std::string text = mf.string();
    auto decoded = decode_mask(text, c.width, c.height);
    if (!decoded) mf.error(decoded.error().message);
    sub.masks.push_back(std::move(text));
  }
  if (f.has("paint")) {
    JsonField paint = f.at("paint");
    paint.require_object();
    for (auto it = paint.json().begin(); it != paint.json().end(); ++it) {
      std::uint32_t c = 0;
      while (c < s.components.size() && s.components[c].name != it.key()) ++c;
      JsonField pf = paint.at(it.key());
      if (c == s.components.size()) pf.error("no component \"" + it.key() + "\"");
      std::string text = pf.string();
      auto decoded = decode_paint(text, s.components[c].width, s.components[c].height);
      if (!decoded) pf.error(decoded.error().message);
      sub.paint[c] = std::move(text);
    }
  }
  return sub;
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
    Json cam = camera_to_json(v.camera);
    cam["width"] = v.camera.width;
    cam["height"] = v.camera.height;
    views.push_back({{"name", v.name}, {"camera", cam}});
  }
  Json clip = nullptr;
  if (s.clipboard) {
    Json subs = Json::array();
    for (const Sublayer& sub : s.clipboard->sublayers) subs.push_back(sublayer_json(sub, s));
    clip = {{"source_layer", s.clipboard->source_layer}, {"sublayers", subs}};
  }
  return Json{{"ibr_state", kStateVersion},
              {"scenes", scenes},
              {"components", comps},
              {"layers", layers},
              {"active_layer", s.active_layer},
              {"views", views},
              {"active_view", s.active_view},
              {"clipboard", clip},
              {"render",
               {{"mode", s.render.mode},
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
    if (version != kStateVersion) {
      root.at("ibr_state")
          .error("unsupported state version " + std::to_string(version) + " (this ibr reads " +
                 std::to_string(kStateVersion) + ")");
    }
    root.allow_only({"ibr_state", "scenes", "components", "layers", "active_layer", "views",
                     "active_view", "clipboard", "render"});
    State s;
    JsonField scenes = root.at("scenes");
    if (scenes.size() == 0) scenes.error("no scene");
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
    std::set<std::string> names;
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
      if (!names.insert(c.name).second) f.at("name").error("duplicate component name");
      for (const ComponentRef& e : s.components) {
        if (e.scene == c.scene && e.component == c.component)
          f.error("component \"" + c.component + "\" of scene " + std::to_string(c.scene) +
                  " listed twice");
      }
      s.components.push_back(c);
    }
    JsonField layers = root.at("layers");
    if (layers.size() > kMaxLayers)
      layers.error("more than " + std::to_string(kMaxLayers) + " layers");
    if (layers.size() == 0) layers.error("a state needs at least one layer");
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
    long long active = root.at("active_layer").integer();
    if (active < 0 || active >= (long long)s.layers.size()) {
      root.at("active_layer")
          .error("layer " + std::to_string(active) + " out of range (0.." +
                 std::to_string(s.layers.size() - 1) + ")");
    }
    s.active_layer = std::uint32_t(active);
    JsonField views = root.at("views");
    if (views.size() > kMaxLayers)
      views.error("more than " + std::to_string(kMaxLayers) + " views");
    if (views.size() == 0) views.error("a state needs at least one display view");
    std::set<std::string> view_names;
    for (std::size_t k = 0; k < views.size(); ++k) {
      JsonField f = views.at(k);
      f.allow_only({"name", "camera"});
      DisplayView v;
      v.name = f.at("name").nonempty_string();
      JsonField cam = f.at("camera");
      long long w = cam.at("width").integer(), h = cam.at("height").integer();
      if (w <= 0 || h <= 0 || w > 65536 || h > 65536)
        cam.error("width and height must be in 1..65536");
      v.camera = parse_camera(cam, int(w), int(h));
      if (!view_names.insert(v.name).second) f.at("name").error("duplicate view name");
      s.views.push_back(std::move(v));
    }
    s.active_view = root.at("active_view").nonempty_string();
    if (!view_names.count(s.active_view))
      root.at("active_view").error("no view \"" + s.active_view + "\"");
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
    s.render.mode = r.at("mode").string();
    if (s.render.mode != "point" && s.render.mode != "line" && s.render.mode != "triangle") {
      r.at("mode").error("must be point, line or triangle");
    }
    s.render.skin_threshold = r.at("skin_threshold").number();
    if (!(s.render.skin_threshold > 0 && s.render.skin_threshold <= 1)) {
      r.at("skin_threshold").error("must be in (0, 1]");
    }
    JsonField dis = r.at("disabled");
    for (std::size_t k = 0; k < dis.size(); ++k) {
      std::string n = dis.at(k).string();
      if (!names.count(n)) dis.at(k).error("no component \"" + n + "\"");
      s.render.disabled.push_back(n);
    }
    if (!r.at("dim_inactive").json().is_boolean())
      r.at("dim_inactive").error("expected true or false");
    if (!r.at("show_only_active").json().is_boolean())
      r.at("show_only_active").error("expected true or false");
    s.render.dim_inactive = r.at("dim_inactive").json().get<bool>();
    s.render.show_only_active = r.at("show_only_active").json().get<bool>();
    return s;
  } catch (const ErrorException& e) {
    return std::unexpected(e.error);
  }
}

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

Status write_state(const std::filesystem::path& path, const State& state) {
  // A motion that overflowed (or a NaN factor) must not produce a file no tool can read.
  auto finite = [](const double* v, int n) {
    for (int k = 0; k < n; ++k) {
      if (!std::isfinite(v[k])) return false;
    }
    return true;
  };
  auto check = [&](const std::vector<Sublayer>& subs, const std::string& where) -> Status {
    for (const Sublayer& sub : subs) {
      if (!finite(&sub.world_from_object[0][0], 16))
        return fail(where + ": a transform is not finite");
    }
    return {};
  };
  for (const Layer& l : state.layers) IBR_CHECK(check(l.sublayers, "layer \"" + l.name + "\""));
  if (state.clipboard) IBR_CHECK(check(state.clipboard->sublayers, "clipboard"));
  for (const DisplayView& v : state.views) {
    if (!finite(&v.camera.eyep[0], 3) || !finite(&v.camera.P[0][0], 9)) {
      return fail("view \"" + v.name + "\": the camera is not finite");
    }
  }
  const std::filesystem::path folder = path == "-" ? std::filesystem::path() : path.parent_path();
  return write_file_atomic(path, dump_json(state_to_json(state, folder)));
}

namespace {

Json describe_sublayers(const std::vector<Sublayer>& subs, const State& s) {
  Json out = Json::array();
  for (const Sublayer& sub : subs) {
    Json on = Json::object();
    for (std::size_t c = 0; c < s.components.size(); ++c) {
      const ComponentRef& cr = s.components[c];
      std::uint64_t n = 0;
      const Mask mask = *decode_mask(sub.masks[c], cr.width, cr.height);  // valid: checked on read
      for (std::uint8_t v : mask) n += v != 0;
      on[cr.name] = n;
    }
    Json painted = Json::object();
    for (const auto& [c, text] : sub.paint) {
      const ComponentRef& cr = s.components[c];
      std::uint64_t n = 0;
      const Paint paint = *decode_paint(text, cr.width, cr.height);  // valid: checked on read
      for (std::uint8_t v : paint.painted) n += v != 0;
      painted[cr.name] = n;
    }
    const glm::dmat4& m = sub.world_from_object;
    out.push_back({{"on_pixels", on},
                   {"painted_pixels", painted},
                   {"moved", m != glm::dmat4(1.0)},
                   {"translation", {m[3].x, m[3].y, m[3].z}}});
  }
  return out;
}

}  // namespace

Json describe_state(const State& s) {
  Json layers = Json::array();
  for (const Layer& l : s.layers)
    layers.push_back({{"name", l.name}, {"sublayers", describe_sublayers(l.sublayers, s)}});
  Json views = Json::array();
  for (const DisplayView& v : s.views) {
    views.push_back({{"name", v.name}, {"width", v.camera.width}, {"height", v.camera.height}});
  }
  Json clip = nullptr;
  if (s.clipboard) {
    clip = {{"source_layer", s.clipboard->source_layer},
            {"sublayers", describe_sublayers(s.clipboard->sublayers, s)}};
  }
  Json scenes = Json::array();
  for (std::size_t k = 0; k < s.scenes.size(); ++k) {
    std::uint64_t n = 0;
    for (const ComponentRef& c : s.components) n += c.scene == k;
    scenes.push_back({{"path", s.scenes[k].path}, {"components", n}});
  }
  return Json{{"scenes", scenes},
              {"layers", layers},
              {"active_layer", s.active_layer},
              {"views", views},
              {"active_view", s.active_view},
              {"clipboard", clip},
              {"render", state_to_json(s)["render"]}};
}

std::string format_state(const Json& d) {
  std::string out;
  auto subs = [&](const Json& list) {
    for (std::size_t q = 0; q < list.size(); ++q) {
      out += "    sublayer " + std::to_string(q) +
             (list[q]["moved"].get<bool>() ? " (moved)" : "") + ":";
      for (auto it = list[q]["on_pixels"].begin(); it != list[q]["on_pixels"].end(); ++it) {
        out += " " + it.key() + " " + std::to_string(it.value().get<std::uint64_t>());
      }
      const Json& painted = list[q]["painted_pixels"];
      for (auto it = painted.begin(); it != painted.end(); ++it) {
        out += (it == painted.begin() ? "; painted: " : ", ") + it.key() + " " +
               std::to_string(it.value().get<std::uint64_t>());
      }
      out += "\n";
    }
  };
  const Json& layers = d["layers"];
  out += "state: " + std::to_string(layers.size()) + " layer" + (layers.size() == 1 ? "" : "s") +
         ", active " + std::to_string(d["active_layer"].get<std::uint32_t>()) + "; view \"" +
         d["active_view"].get<std::string>() + "\" of " + std::to_string(d["views"].size()) + "\n";
  const Json& scenes = d["scenes"];
  for (std::size_t k = 1; k < scenes.size(); ++k) {
    out += "  imported scene " + std::to_string(k) + ": " + scenes[k]["path"].get<std::string>() +
           " (" + std::to_string(scenes[k]["components"].get<std::uint64_t>()) + " components)\n";
  }
  for (std::size_t k = 0; k < layers.size(); ++k) {
    out += "  " + std::to_string(k) + " " + layers[k]["name"].get<std::string>() + "\n";
    subs(layers[k]["sublayers"]);
  }
  if (d["clipboard"].is_null()) {
    out += "  clipboard: empty\n";
  } else {
    out += "  clipboard (from layer " +
           std::to_string(d["clipboard"]["source_layer"].get<std::uint32_t>()) + "):\n";
    subs(d["clipboard"]["sublayers"]);
  }
  return out;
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
