#include "scene/describe.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

#include "core/file_io.hpp"
#include "core/parallel.hpp"
#include "core/thumbnails.hpp"
#include "scene/depth_noise_estimate.hpp"
#include "scene/pack.hpp"

namespace ibr {

namespace fs = std::filesystem;

const char* depth_kind_name(DepthKind k) {
  return k == DepthKind::kRange ? "range" : "z";
}

Result<std::vector<ComponentCheck>> check_scene(const Scene& scene) {
  std::vector<ComponentCheck> out;
  // A few components at a time, decoded in parallel: a capture of hundreds never sits in
  // memory whole.
  const std::size_t chunk = 2 * std::size_t(hardware_threads());
  std::vector<Result<ComponentData>> loaded;
  for (std::size_t k = 0; k < scene.components.size(); ++k) {
    const ComponentInfo& info = scene.components[k];
    if (k % chunk == 0) {
      std::vector<const ComponentInfo*> next;
      for (std::size_t q = k; q < std::min(k + chunk, scene.components.size()); ++q)
        next.push_back(&scene.components[q]);
      loaded = load_components(next);
    }
    auto& data = loaded[k % chunk];
    if (!data) return fail_with(scene.manifest_path.string() + ": " + info.name, data.error());
    ComponentCheck c;
    c.name = info.name;
    c.width = info.camera.width;
    c.height = info.camera.height;
    c.depth_kind = info.depth_kind;
    c.valid_fraction = double(data->valid_pixels - data->sky_pixels) / (double(c.width) * c.height);
    c.sky_fraction = double(data->sky_pixels) / (double(c.width) * c.height);
    c.depth_min = data->depth_min;
    c.depth_max = data->depth_max;
    c.estimated = estimate_depth_uncertainty(data->disparity);
    c.declared = info.uncertainty;
    out.push_back(c);
  }
  return out;
}

// "0.25% z", "1.5e-03 z^2", "0.001 + 0.25% z + 1.5e-03 z^2" (the terms that are not 0).
std::string sigma_text(const DepthUncertainty& u) {
  std::string s;
  char buf[48];
  auto term = [&](double v, const char* fmt) {
    if (v == 0) return;
    std::snprintf(buf, sizeof buf, fmt, v);
    s += (s.empty() ? "" : " + ") + std::string(buf);
  };
  term(u.a, "%.3g");
  term(100 * u.b, "%.3g%% z");
  term(u.c, "%.2e z^2");
  return s.empty() ? "0" : s;
}

std::string format_check_line(const ComponentCheck& c, const std::string& units) {
  char buf[512], sky[32] = "";
  if (c.sky_fraction > 0) std::snprintf(sky, sizeof sky, "  sky %.2f%%", 100.0 * c.sky_fraction);
  std::snprintf(buf, sizeof buf, "%s  %dx%d  %s  valid %.2f%%%s  depth %.6g .. %.6g %s",
                c.name.c_str(), c.width, c.height, depth_kind_name(c.depth_kind),
                100.0 * c.valid_fraction, sky, c.depth_min, c.depth_max, units.c_str());
  std::string line = buf;
  if (!c.estimated.exact()) line += "  noise sigma " + sigma_text(c.estimated);
  if (!c.declared.exact() && c.declared != c.estimated)
    line += " (declared " + sigma_text(c.declared) + ")";
  return line;
}

Json describe_scene(const Scene& scene) {
  Json comps = Json::array();
  fs::path base = scene.manifest_path.parent_path();
  for (const ComponentInfo& c : scene.components) {
    glm::dvec3 n = c.camera.axis();
    Json cam = camera_to_json(c.camera);
    cam["axis"] = {n.x, n.y, n.z};
    cam["fov_x_deg"] = c.camera.fov_x_deg();
    Json comp{{"name", c.name},
              {"width", c.camera.width},
              {"height", c.camera.height},
              {"color", relative_to(c.color_path, base)},
              {"depth", relative_to(c.depth_path, base)},
              {"depth_kind", depth_kind_name(c.depth_kind)},
              {"depth_scale", c.depth_scale},
              {"camera", cam}};
    if (!c.uncertainty.exact()) comp["depth_uncertainty"] = uncertainty_json(c.uncertainty);
    comps.push_back(std::move(comp));
  }
  return Json{{"name", scene.name},
              {"units", scene.units},
              {"manifest", scene.manifest_path.string()},
              {"components", comps}};
}

std::string format_description(const Json& d) {
  std::string s;
  char buf[1024];
  std::snprintf(buf, sizeof buf, "scene \"%s\" (%s), units %s, %zu component%s\n",
                d["name"].get<std::string>().c_str(), d["manifest"].get<std::string>().c_str(),
                d["units"].get<std::string>().c_str(), d["components"].size(),
                d["components"].size() == 1 ? "" : "s");
  s += buf;
  int k = 0;
  for (const Json& c : d["components"]) {
    const Json& cam = c["camera"];
    std::snprintf(buf, sizeof buf,
                  "  %d %s  %dx%d  depth %s x %g  eye (%.6g, %.6g, %.6g)  axis (%.4f, %.4f, "
                  "%.4f)  fov %.2f deg  %s + %s\n",
                  k++, c["name"].get<std::string>().c_str(), c["width"].get<int>(),
                  c["height"].get<int>(), c["depth_kind"].get<std::string>().c_str(),
                  c["depth_scale"].get<double>(), cam["eyep"][0].get<double>(),
                  cam["eyep"][1].get<double>(), cam["eyep"][2].get<double>(),
                  cam["axis"][0].get<double>(), cam["axis"][1].get<double>(),
                  cam["axis"][2].get<double>(), cam["fov_x_deg"].get<double>(),
                  c["color"].get<std::string>().c_str(), c["depth"].get<std::string>().c_str());
    s += buf;
    if (c.contains("depth_uncertainty")) {  // a line of its own, under the component's
      const Json& u = c["depth_uncertainty"];
      std::snprintf(buf, sizeof buf, "    depth sigma %.6g + %.6g z + %.6g z^2, step %.6g\n",
                    u["sigma"][0].get<double>(), u["sigma"][1].get<double>(),
                    u["sigma"][2].get<double>(), u["step"].get<double>());
      s += buf;
    }
  }
  return s;
}

namespace {

// Draws image k of n (read(k): Result<Image>) into cell k of `sheet`, images read on every
// hardware thread (decoding is the cost): cells are disjoint, so the sheet does not depend on
// the thread count. Returns the error of the first image, in order, that could not be read.
template <class Read>
Status draw_cells(Image& sheet, int n, int cols, int thumb, Read read) {
  std::vector<std::optional<Error>> errors(static_cast<std::size_t>(n));
  ThreadPool pool;
  for_each_task(pool, std::size_t(n), [&](std::size_t k) {
    auto img = read(k);
    if (!img) {
      errors[k] = img.error();
      return;
    }
    draw_thumbnail(sheet, thumb, int(k) % cols, int(k) / cols, img->width, img->height,
                   [&](int i, int j, int c) { return double(img->at(i, j, c)); });
  });
  for (const std::optional<Error>& e : errors) {
    if (e) return std::unexpected(*e);
  }
  return {};
}

}  // namespace

Result<Image> contact_sheet(const Scene& scene, int thumb) {
  const int n = static_cast<int>(scene.components.size());
  const int cols = static_cast<int>(std::ceil(std::sqrt(double(n))));
  const int rows = (n + cols - 1) / cols;
  Image sheet = thumbnail_sheet(cols, rows, thumb);
  IBR_CHECK(draw_cells(sheet, n, cols, thumb, [&](std::size_t k) -> Result<Image> {
    const ComponentInfo& info = scene.components[k];
    auto img = load_component_color(info);
    if (!img) return fail_with(scene.manifest_path.string() + ": " + info.name, img.error());
    return img;
  }));
  return sheet;
}

Result<Image> images_sheet(std::span<const std::filesystem::path> files, int thumb) {
  const int n = static_cast<int>(files.size());
  if (n == 0) return fail("no image to put on a sheet");
  const int cols = static_cast<int>(std::ceil(std::sqrt(double(n))));
  const int rows = (n + cols - 1) / cols;
  Image sheet = thumbnail_sheet(cols, rows, thumb);
  IBR_CHECK(
      draw_cells(sheet, n, cols, thumb, [&](std::size_t k) { return read_color_image(files[k]); }));
  return sheet;
}

}  // namespace ibr
