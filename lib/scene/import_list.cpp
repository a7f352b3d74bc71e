#include <set>
#include <sstream>

#include "camera/camera.hpp"
#include "core/file_io.hpp"
#include "core/image.hpp"
#include "scene/importers.hpp"
#include "scene/scene.hpp"

namespace ibr {

namespace fs = std::filesystem;

Result<std::vector<ListEntry>> parse_list(const std::string& text, const std::string& source) {
  std::vector<ListEntry> entries;
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream s(line);
    ListEntry e;
    e.line = n;
    std::string extra;
    if (!(s >> e.image)) continue;  // blank or comment line
    if (!(s >> e.depth_camera) || (s >> extra)) {
      return fail(source + ":" + std::to_string(n) +
                  ": expected two paths: IMAGE DEPTH_CAMERA_EXR");
    }
    // The paths become JSON strings and file names (which a NUL byte would cut short).
    for (const std::string& p : {e.image, e.depth_camera}) {
      if (!is_utf8(p) || p.find('\0') != std::string::npos) {
        return fail(source + ":" + std::to_string(n) +
                    ": paths must be UTF-8 text without NUL bytes");
      }
    }
    entries.push_back(std::move(e));
  }
  if (entries.empty()) return fail(source + ": lists no image");
  return entries;
}

Result<Json> manifest_from_list(const fs::path& list, const fs::path& out_manifest) {
  IBR_TRY(text, read_text_file(list, 64u << 20));
  IBR_TRY(entries, parse_list(text, list.string()));
  fs::path base = list.parent_path(), out_dir = out_manifest.parent_path();
  Json components = Json::array();
  std::set<std::string> names;
  for (const ListEntry& entry : entries) {
    std::string where = list.string() + ":" + std::to_string(entry.line);
    const std::string &image = entry.image, &depthcam = entry.depth_camera;
    fs::path color = base / image, depth = base / depthcam;
    IBR_TRY(cinfo, read_image_info(color));
    auto info = read_image_info(depth);
    if (!info) return fail(where + ": " + info.error().message);
    auto eyep = info->numeric_attributes.find("ibr:eyep");
    auto P = info->numeric_attributes.find("ibr:P");
    if (eyep == info->numeric_attributes.end() || eyep->second.size() != 3) {
      return fail(where + ": " + depth.string() + ": no 3-number header attribute ibr:eyep");
    }
    if (P == info->numeric_attributes.end() || P->second.size() != 9) {
      return fail(where + ": " + depth.string() + ": no 9-number header attribute ibr:P");
    }
    const auto& p = P->second;
    glm::dmat3 Pm = mat3_from_rows({{p[0], p[1], p[2]}, {p[3], p[4], p[5]}, {p[6], p[7], p[8]}});
    glm::dvec3 e(eyep->second[0], eyep->second[1], eyep->second[2]);
    if (auto cam = camera_from_eyep_P(e, Pm, cinfo.width, cinfo.height); !cam) {
      return fail(where + ": " + depth.string() + ": " + cam.error().message);
    }
    std::string name = fs::path(image).stem().string();
    for (int d = 2; !names.insert(name).second; ++d) {
      name = fs::path(image).stem().string() + "_" + std::to_string(d);
    }
    // P is written as read (any scale); the manifest loader canonicalizes it.
    components.push_back(Json{{"name", name},
                              {"color", relative_to(color, out_dir)},
                              {"depth", relative_to(depth, out_dir)},
                              {"depth_kind", "range"},
                              {"camera", {{"eyep", {e.x, e.y, e.z}}, {"P", rows_of(Pm)}}}});
  }
  Json out{{"ibr_scene", kSceneVersion},
           {"name", list.stem().string()},
           {"units", "m"},
           {"components", std::move(components)}};
  if (auto s = scene_from_json(out, out_manifest); !s) {
    return fail(list.string() + ": converted scene is invalid: " + s.error().message);
  }
  return out;
}

}  // namespace ibr
