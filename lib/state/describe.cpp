// The summary of a state that ibr-info prints (state/state.hpp: describe_state, format_state).
#include <cstdio>
#include <sstream>

#include "state/state.hpp"
#include "state/surface.hpp"

namespace ibr {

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
      // valid: checked on read
      painted[cr.name] = decode_packed_paint(text, cr.width, cr.height)->colors.size();
    }
    Json made = Json::object();
    for (const auto& [c, text] : sub.surface) {
      const ComponentRef& cr = s.components[c];
      made[cr.name] = decode_packed_surface(text, cr.width, cr.height)->disparity.size();
    }
    const glm::dmat4& m = sub.world_from_object;
    out.push_back({{"on_pixels", on},
                   {"painted_pixels", painted},
                   {"surface_pixels", made},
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
      const Json& made = list[q]["surface_pixels"];
      for (auto it = made.begin(); it != made.end(); ++it) {
        out += (it == made.begin() ? "; filled: " : ", ") + it.key() + " " +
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

}  // namespace ibr
