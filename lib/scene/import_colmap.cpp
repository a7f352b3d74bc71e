#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "camera/camera.hpp"
#include "core/file_io.hpp"
#include "core/image.hpp"
#include "scene/importers.hpp"
#include "scene/scene.hpp"

namespace ibr {
namespace {

namespace fs = std::filesystem;

// Lines of a COLMAP text file with their 1-based numbers, comments ('#') removed; blank
// lines are kept because images.txt's second line of a record may be empty.
std::vector<std::pair<int, std::string>> text_lines(const std::string& text) {
  std::vector<std::pair<int, std::string>> lines;
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty() && line[0] == '#') continue;
    lines.emplace_back(n, line);
  }
  return lines;
}

// The project folder's name: dense/sparse -> "dense"; trailing separators ignored.
std::string scene_name(const fs::path& sparse_dir) {
  fs::path p = fs::absolute(sparse_dir).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  return p.parent_path().filename().string();
}

bool blank(const std::string& s) {
  return s.find_first_not_of(" \t") == std::string::npos;
}

std::string at_line(const fs::path& p, int n) {
  return p.string() + ":" + std::to_string(n);
}

double finite_number(std::istringstream& in, const std::string& where, const char* what) {
  double v;
  if (!(in >> v) || !std::isfinite(v)) throw_error(where + ": expected a number for " + what);
  return v;
}

std::map<long long, ColmapCamera> parse_cameras(const std::string& source,
                                                const std::string& text) {
  std::map<long long, ColmapCamera> cams;
  for (const auto& [n, line] : text_lines(text)) {
    if (blank(line)) continue;
    std::istringstream in(line);
    long long id;
    std::string model;
    ColmapCamera c;
    if (!(in >> id >> model >> c.width >> c.height)) {
      throw_error(at_line(source, n) + ": expected CAMERA_ID MODEL WIDTH HEIGHT PARAMS...");
    }
    std::string where = at_line(source, n);
    if (model == "PINHOLE") {
      c.fx = finite_number(in, where, "fx");
      c.fy = finite_number(in, where, "fy");
    } else if (model == "SIMPLE_PINHOLE") {
      c.fx = c.fy = finite_number(in, where, "f");
    } else {
      throw_error(where + ": camera model " + model +
                  " is not supported (PINHOLE or SIMPLE_PINHOLE; run colmap image_undistorter)");
    }
    c.cx = finite_number(in, where, "cx");
    c.cy = finite_number(in, where, "cy");
    if (!cams.emplace(id, c).second)
      throw_error(where + ": duplicate CAMERA_ID " + std::to_string(id));
  }
  if (cams.empty()) throw_error(source + ": no cameras");
  return cams;
}

std::vector<ColmapImage> parse_images(const std::string& source, const std::string& text) {
  std::vector<ColmapImage> images;
  auto lines = text_lines(text);
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const auto& [n, line] = lines[k];
    if (blank(line)) continue;
    ++k;  // the POINTS2D line that follows each image line
    std::istringstream s(line);
    std::string where = at_line(source, n);
    long long image_id;
    double q[4], t[3];
    ColmapImage im;
    im.line = n;
    if (!(s >> image_id))
      throw_error(where + ": expected IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME");
    for (double& v : q) v = finite_number(s, where, "the quaternion");
    for (double& v : t) v = finite_number(s, where, "the translation");
    if (!(s >> im.camera_id >> im.name))
      throw_error(where + ": expected CAMERA_ID NAME after the pose");
    // The name becomes a JSON string and a file name (which a NUL byte would cut short).
    if (!is_utf8(im.name) || im.name.find('\0') != std::string::npos)
      throw_error(where + ": NAME must be UTF-8 text without NUL bytes");
    // Normalized after scaling by the largest component: squares of 1e200 would overflow to
    // an infinite norm and the rotation become the identity.
    const double big = std::max({std::abs(q[0]), std::abs(q[1]), std::abs(q[2]), std::abs(q[3])});
    for (double& v : q) v = big > 0 ? v / big : 0.0;
    const double qn = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (!(big * qn > 1e-12)) throw_error(where + ": zero quaternion");
    double w = q[0] / qn, x = q[1] / qn, y = q[2] / qn, z = q[3] / qn;
    // camera_from_world rotation of the Hamilton quaternion (w, x, y, z), rows.
    glm::dmat3 R =
        mat3_from_rows({{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                        {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                        {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}});
    glm::dmat3 Rt = glm::transpose(R);
    glm::dvec3 eye = -(Rt * glm::dvec3(t[0], t[1], t[2]));
    im.world_from_camera = glm::dmat4(Rt);
    im.world_from_camera[3] = glm::dvec4(eye, 1.0);
    images.push_back(std::move(im));
  }
  if (images.empty()) throw_error(source + ": no images");
  return images;
}

fs::path find_depth(const fs::path& dir, const std::string& name) {
  fs::path stem = fs::path(name).replace_extension();
  for (const fs::path& p : {dir / (name + ".geometric.bin"), dir / (name + ".photometric.bin"),
                            dir / (stem.string() + ".exr"), dir / (name + ".exr"),
                            dir / (stem.string() + ".png"), dir / (stem.string() + ".tif")}) {
    std::error_code ec;
    if (fs::exists(p, ec)) return p;
  }
  return {};
}

}  // namespace

Result<std::map<long long, ColmapCamera>> parse_colmap_cameras(const std::string& text,
                                                               const std::string& source) {
  try {
    return parse_cameras(source, text);
  } catch (const ErrorException& e) {
    return std::unexpected(e.error);
  }
}

Result<std::vector<ColmapImage>> parse_colmap_images(const std::string& text,
                                                     const std::string& source) {
  try {
    return parse_images(source, text);
  } catch (const ErrorException& e) {
    return std::unexpected(e.error);
  }
}

Result<Json> manifest_from_colmap(const ColmapImport& in, const fs::path& out_manifest) {
  fs::path cam_path = in.sparse_dir / "cameras.txt", img_path = in.sparse_dir / "images.txt";
  IBR_TRY(cam_text, read_text_file(cam_path, 64u << 20));
  IBR_TRY(img_text, read_text_file(img_path, 1u << 30));
  fs::path image_dir = in.image_dir;
  if (image_dir.empty()) {
    std::error_code ec;
    image_dir = in.sparse_dir / ".." / "images";
    if (!fs::is_directory(image_dir, ec)) image_dir = in.sparse_dir / ".." / ".." / "images";
    if (!fs::is_directory(image_dir, ec)) {
      return fail(in.sparse_dir.string() + ": no images folder beside it (give --image-dir)");
    }
  }
  Json components = Json::array();
  fs::path out_dir = out_manifest.parent_path();
  try {
    auto cams = parse_cameras(cam_path.string(), cam_text);
    auto images = parse_images(img_path.string(), img_text);
    std::set<std::string> names;
    for (const ColmapImage& im : images) {
      const std::string where = at_line(img_path, im.line);
      const std::string& name = im.name;
      const long long cam_id = im.camera_id;
      auto cam = cams.find(cam_id);
      if (cam == cams.end()) throw_error(where + ": unknown CAMERA_ID " + std::to_string(cam_id));
      const glm::dmat4& world_from_camera = im.world_from_camera;

      const ColmapCamera& c = cam->second;
      fs::path color = image_dir / name;
      auto info = read_image_info(color);
      if (!info) throw_error(where + ": " + info.error().message);
      if (info->width != c.width || info->height != c.height) {
        throw_error(where + ": " + color.string() + " is " + std::to_string(info->width) + "x" +
                    std::to_string(info->height) + " but CAMERA_ID " + std::to_string(cam_id) +
                    " in cameras.txt is " + std::to_string(c.width) + "x" +
                    std::to_string(c.height));
      }
      fs::path depth = find_depth(in.depth_dir, name);
      if (depth.empty()) {
        throw_error(where + ": no depth map for " + name + " in " + in.depth_dir.string() +
                    " (tried NAME.geometric.bin, NAME.photometric.bin, STEM.exr, NAME.exr, "
                    "STEM.png, STEM.tif)");
      }
      std::string cname = fs::path(name).stem().string();
      for (int d = 2; !names.insert(cname).second; ++d) {
        cname = fs::path(name).stem().string() + "_" + std::to_string(d);
      }
      Json comp{{"name", cname},
                {"color", relative_to(color, out_dir)},
                {"depth", relative_to(depth, out_dir)},
                {"depth_kind", "z"},
                {"camera",
                 {{"pinhole",
                   {{"fx", c.fx},
                    {"fy", c.fy},
                    {"cx", c.cx},
                    {"cy", c.cy},
                    {"world_from_camera", rows_of(world_from_camera)},
                    {"axes", "opencv"}}}}}};
      if (in.depth_scale != 1.0) comp["depth_scale"] = in.depth_scale;
      components.push_back(std::move(comp));
    }
  } catch (const ErrorException& e) {
    return std::unexpected(e.error);
  }
  Json out{{"ibr_scene", kSceneVersion},
           {"name", scene_name(in.sparse_dir)},
           {"units", "m"},
           {"components", std::move(components)}};
  if (auto s = scene_from_json(out, out_manifest); !s) {
    return fail(in.sparse_dir.string() + ": converted scene is invalid: " + s.error().message);
  }
  return out;
}

}  // namespace ibr
