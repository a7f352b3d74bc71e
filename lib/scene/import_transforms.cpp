#include <cmath>
#include <set>

#include "camera/camera.hpp"
#include "core/file_io.hpp"
#include "core/image.hpp"
#include "scene/importers.hpp"
#include "scene/scene.hpp"

namespace ibr {
namespace {

namespace fs = std::filesystem;

// Intrinsics may sit at the top level or in the frame; the frame wins (nerfstudio).
std::optional<JsonField> lookup(const JsonField& frame, const JsonField& root, const char* key) {
  if (auto v = frame.find(key)) return v;
  return root.find(key);
}

std::string unique_name(std::string base, std::set<std::string>& used) {
  std::string name = base;
  for (int k = 2; !used.insert(name).second; ++k) name = base + "_" + std::to_string(k);
  return name;
}

}  // namespace

Result<Json> manifest_from_transforms(const fs::path& transforms, const fs::path& out_manifest) {
  IBR_TRY(doc, read_json_file(transforms));
  Json out;
  try {
    JsonField root(doc, transforms.string(), "");
    root.require_object();
    fs::path base = transforms.parent_path();
    fs::path out_dir = out_manifest.parent_path();
    double depth_scale = 1.0;
    if (auto s = root.find("depth_unit_scale_factor")) depth_scale = s->positive_number();
    JsonField frames = root.at("frames");
    if (frames.size() == 0) frames.error("no frames");
    Json components = Json::array();
    std::set<std::string> used;
    for (std::size_t k = 0; k < frames.size(); ++k) {
      JsonField fr = frames.at(k);
      fr.require_object();
      for (const char* d : {"k1", "k2", "k3", "k4", "p1", "p2"}) {
        if (auto v = lookup(fr, root, d); v && v->number() != 0.0) {
          v->error("lens distortion is not supported (undistort the images first)");
        }
      }
      fs::path color = base / fr.at("file_path").path_string();
      std::error_code ec;
      if (!fs::exists(color, ec) && fs::exists(fs::path(color.string() + ".png"), ec)) {
        color += ".png";  // NeRF-synthetic style paths without extension
      }
      if (!fr.has("depth_file_path")) {
        fr.error("no depth_file_path (ibr needs depth for every reference image)");
      }
      fs::path depth = base / fr.at("depth_file_path").path_string();
      if (auto d = read_image_info(depth); !d) fr.at("depth_file_path").error(d.error().message);

      auto info = read_image_info(color);
      if (!info) fr.at("file_path").error(info.error().message);
      double w = info->width, h = info->height;
      auto wf = lookup(fr, root, "w"), hf = lookup(fr, root, "h");
      if (wf && hf && (wf->number() != w || hf->number() != h)) {
        fr.error("w, h (" + wf->json().dump() + "x" + hf->json().dump() + ") differ from " +
                 color.string() + " (" + std::to_string(info->width) + "x" +
                 std::to_string(info->height) + ")");
      }
      double fx, fy;
      if (auto f = lookup(fr, root, "fl_x")) {
        fx = f->number();
      } else if (auto a = lookup(fr, root, "camera_angle_x")) {
        fx = 0.5 * w / std::tan(0.5 * a->positive_number());
      } else {
        fr.error("no focal length (fl_x or camera_angle_x)");
      }
      if (auto f = lookup(fr, root, "fl_y")) {
        fy = f->number();
      } else if (auto a = lookup(fr, root, "camera_angle_y")) {
        fy = 0.5 * h / std::tan(0.5 * a->positive_number());
      } else {
        fy = fx;
      }
      double cx = w / 2, cy = h / 2;
      if (auto c = lookup(fr, root, "cx")) cx = c->number();
      if (auto c = lookup(fr, root, "cy")) cy = c->number();
      auto m = fr.at("transform_matrix").matrix(4, 4);
      Pinhole ph{fx, fy, cx, cy, mat4_from_rows(m), CameraAxes::kOpenGL};
      if (auto cam = camera_from_pinhole(ph, info->width, info->height); !cam) {
        fr.error(cam.error().message);
      }

      Json comp;
      comp["name"] = unique_name(fs::path(fr.at("file_path").string()).stem().string(), used);
      comp["color"] = relative_to(color, out_dir);
      comp["depth"] = relative_to(depth, out_dir);
      comp["depth_kind"] = "z";
      if (depth_scale != 1.0) comp["depth_scale"] = depth_scale;
      comp["camera"] = {{"pinhole",
                         {{"fx", fx},
                          {"fy", fy},
                          {"cx", cx},
                          {"cy", cy},
                          {"world_from_camera", m},
                          {"axes", "opengl"}}}};
      components.push_back(std::move(comp));
    }
    out = Json{{"ibr_scene", kSceneVersion},
               {"name", fs::absolute(transforms).parent_path().filename().string()},
               {"units", "m"},
               {"components", std::move(components)}};
  } catch (const ErrorException& e) {
    return std::unexpected(e.error);
  }
  if (auto s = scene_from_json(out, out_manifest); !s) {
    return fail(transforms.string() + ": converted scene is invalid: " + s.error().message);
  }
  return out;
}

}  // namespace ibr
