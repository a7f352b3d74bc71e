#include "scene/scene.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <set>

#include "core/file_io.hpp"
#include "core/parallel.hpp"
#include "scene/scene_detail.hpp"

namespace ibr {
namespace {

namespace fs = std::filesystem;

bool is_colmap_bin(const fs::path& p) {
  return p.extension() == ".bin";
}

// COLMAP's dense depth maps: ASCII "width&height&channels&" then float32 data, row-major
// per channel (colmap/mvs/mat.h).
struct ColmapHeader {
  long long width = 0, height = 0, channels = 0;
  std::size_t data_offset = 0;
};

// `bytes` holds at least the header; `file_size` is the whole file's size.
Result<ColmapHeader> read_colmap_header(const std::string& bytes, std::size_t file_size,
                                        const fs::path& path) {
  ColmapHeader h;
  long long* fields[3] = {&h.width, &h.height, &h.channels};
  std::size_t pos = 0;
  for (auto* f : fields) {
    std::size_t amp = bytes.find('&', pos);
    if (amp == std::string::npos || amp - pos > 10 || amp == pos) {
      return fail(path.string() + ": not a COLMAP depth map (bad header)");
    }
    for (std::size_t k = pos; k < amp; ++k) {
      if (bytes[k] < '0' || bytes[k] > '9')
        return fail(path.string() + ": not a COLMAP depth map (bad header)");
    }
    *f = std::stoll(bytes.substr(pos, amp - pos));
    pos = amp + 1;
  }
  if (h.width <= 0 || h.height <= 0 || h.channels != 1 || h.width > kMaxImagePixels / h.height) {
    return fail(path.string() + ": COLMAP depth map has unsupported size " +
                std::to_string(h.width) + "x" + std::to_string(h.height) + "x" +
                std::to_string(h.channels));
  }
  h.data_offset = pos;
  std::size_t need = static_cast<std::size_t>(h.width * h.height) * sizeof(float);
  if (file_size - pos < need) return fail(path.string() + ": COLMAP depth map is truncated");
  return h;
}

// A depth file's size, and for an integer image (PNG, 8/16-bit TIFF...) its largest stored
// value (0 for float data and COLMAP maps).
struct DepthHeader {
  int width = 0, height = 0;
  double integer_max = 0;
};

Result<DepthHeader> depth_header(const fs::path& path, const std::string& channel) {
  if (is_colmap_bin(path)) {  // the header only: at most 3 fields of 10 digits
    std::error_code ec;
    if (!fs::exists(path, ec)) return fail(path.string() + ": no such file");
    std::ifstream in(path, std::ios::binary);
    std::string head(40, '\0');
    in.read(head.data(), head.size());
    head.resize(static_cast<std::size_t>(in.gcount()));
    IBR_TRY(h, read_colmap_header(head, fs::file_size(path, ec), path));
    return DepthHeader{int(h.width), int(h.height), 0.0};
  }
  IBR_TRY(info, read_image_info(path));
  if (!channel.empty()) {
    bool found = false;
    for (const auto& n : info.channel_names) found = found || n == channel;
    if (!found) {
      std::string names;
      for (const auto& n : info.channel_names) names += (names.empty() ? "" : ",") + n;
      return fail(path.string() + ": no depth channel \"" + channel + "\" (has " + names + ")");
    }
  }
  return DepthHeader{info.width, info.height, info.is_float ? 0.0 : info.integer_max};
}

// A packed component's file: its size checked against "packed_identity" (not its bytes:
// a packed scene is an immutable product of --pack), its layout and size from its headers.
detail::PackedSize parse_packed(const JsonField& f, ComponentInfo& c, const fs::path& base) {
  c.packed_path = base / f.at("packed").path_string();
  c.color_path = c.depth_path = c.packed_path;
  c.packed_identity = f.at("packed_identity").nonempty_string();
  const std::string& id = c.packed_identity;
  const std::size_t colon = id.find(':');
  bool ok = colon != std::string::npos && colon > 0 && colon <= 20 && id.size() == colon + 17;
  for (std::size_t k = 0; ok && k < id.size(); ++k) {
    const char ch = id[k];
    ok = k == colon || (ch >= '0' && ch <= '9') || (k > colon && ch >= 'a' && ch <= 'f');
  }
  if (!ok)
    f.at("packed_identity").error("expected \"<bytes>:<16 hex digits>\", got \"" + id + "\"");
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(c.packed_path, ec);
  if (ec) f.at("packed").error(c.packed_path.string() + ": no such file");
  const std::string want = id.substr(0, colon);
  if (std::to_string(size) != want) {
    f.at("packed").error(c.packed_path.string() + ": size " + std::to_string(size) +
                         " bytes, the manifest's packed_identity says " + want +
                         " (a packed scene is not edited; pack it again)");
  }
  auto dim = detail::read_packed_size(c.packed_path);
  if (!dim) f.at("packed").error(dim.error().message);
  return *dim;
}

// "depth_uncertainty": {"sigma": [a, b, c], "step": s}, every number >= 0, both optional.
DepthUncertainty parse_uncertainty(const JsonField& f) {
  f.require_object();
  f.allow_only({"sigma", "step"});
  DepthUncertainty u;
  auto nonnegative = [](const JsonField& v, double x) {
    if (!(x >= 0)) v.error("must be >= 0, got " + std::to_string(x));
    return x;
  };
  if (auto s = f.find("sigma")) {
    const std::vector<double> abc = s->numbers(3);
    for (std::size_t k = 0; k < 3; ++k) nonnegative(s->at(k), abc[k]);
    u.a = abc[0], u.b = abc[1], u.c = abc[2];
  }
  if (auto s = f.find("step")) u.step = nonnegative(*s, s->number());
  return u;
}

}  // namespace

Json uncertainty_json(const DepthUncertainty& u) {
  return Json{{"sigma", {u.a, u.b, u.c}}, {"step", u.step}};
}

namespace {

ComponentInfo parse_component(const JsonField& f, const fs::path& base,
                              const std::set<std::string>& skip) {
  f.require_object();
  f.allow_only({"name", "color", "depth", "depth_kind", "depth_scale", "depth_channel", "depth_max",
                "depth_uncertainty", "camera", "packed", "packed_identity"});
  ComponentInfo c;
  c.name = f.at("name").nonempty_string();
  const bool packed = f.has("packed");
  const bool unpacked_field = f.has("color") || f.has("depth") || f.has("depth_channel");
  if (packed && unpacked_field) {
    f.error("component \"" + c.name + "\" gives both \"packed\" and \"" +
            (f.has("color")   ? "color"
             : f.has("depth") ? "depth"
                              : "depth_channel") +
            "\": a component is either packed or color + depth files");
  }
  if (!packed && f.has("packed_identity"))
    f.error("component \"" + c.name + "\" gives \"packed_identity\" without \"packed\"");
  if (!packed && !f.has("color") && !f.has("depth")) {
    f.error("component \"" + c.name +
            "\" gives neither \"color\" and \"depth\" nor \"packed\": one of them is needed");
  }
  if (!packed) {
    c.color_path = base / f.at("color").path_string();
    c.depth_path = base / f.at("depth").path_string();
  }
  std::string kind = f.at("depth_kind").string();
  if (kind == "range") {
    c.depth_kind = DepthKind::kRange;
  } else if (kind == "z") {
    c.depth_kind = DepthKind::kZ;
  } else {
    f.at("depth_kind").error("must be \"range\" or \"z\", got \"" + kind + "\"");
  }
  if (auto s = f.find("depth_scale")) c.depth_scale = s->positive_number();
  if (auto s = f.find("depth_channel")) c.depth_channel = s->nonempty_string();
  if (auto s = f.find("depth_max")) c.depth_max = s->positive_number();
  if (auto u = f.find("depth_uncertainty")) c.uncertainty = parse_uncertainty(*u);
  if (skip.count(c.name)) {
    // Not opened at all; the camera form is still checked (at a nominal 1x1 size).
    c.skipped = true;
    if (packed) {
      c.packed_path = base / f.at("packed").path_string();
      c.color_path = c.depth_path = c.packed_path;
      c.packed_identity = f.at("packed_identity").nonempty_string();
    }
    c.camera = parse_camera(f.at("camera"), 1, 1);
    return c;
  }
  if (packed) {
    const detail::PackedSize size = parse_packed(f, c, base);
    c.camera = parse_camera(f.at("camera"), size.width, size.height);
    return c;
  }

  auto info = read_image_info(c.color_path);
  if (!info) f.at("color").error(info.error().message);
  auto dsize = depth_header(c.depth_path, c.depth_channel);
  if (!dsize) f.at("depth").error(dsize.error().message);
  if (dsize->width != info->width || dsize->height != info->height) {
    f.error("color and depth sizes differ (" + std::to_string(info->width) + "x" +
            std::to_string(info->height) + " vs " + std::to_string(dsize->width) + "x" +
            std::to_string(dsize->height) + ")");
  }
  // Integer depth is almost always millimetres (Kinect, RealSense, TUM, ScanNet): taken as
  // scene units it would be a scene a thousand times too large. The manifest says which.
  if (dsize->integer_max > 0 && !f.find("depth_scale")) {
    f.at("depth").error(c.depth_path.string() + ": integer depth (" +
                        std::to_string(int(dsize->integer_max) == 255 ? 8 : 16) +
                        "-bit) without \"depth_scale\": its values are likely millimetres; set "
                        "\"depth_scale\": 0.001 (or 1 if they are scene units)");
  }
  c.camera = parse_camera(f.at("camera"), info->width, info->height);
  return c;
}

}  // namespace

Result<Scene> scene_from_json(const Json& j, const fs::path& manifest,
                              const std::set<std::string>& skip) {
  try {
    JsonField root(j, manifest.string(), "");
    root.require_object();
    if (!root.has("ibr_scene")) root.error("not an ibr scene manifest (no \"ibr_scene\" field)");
    long long version = root.at("ibr_scene").integer();
    if (version != kSceneVersion) {
      root.at("ibr_scene")
          .error("unsupported manifest version " + std::to_string(version) + " (this ibr reads " +
                 std::to_string(kSceneVersion) + ")");
    }
    root.allow_only({"ibr_scene", "name", "units", "components"});
    Scene scene;
    scene.manifest_path = manifest;
    scene.name = root.find("name") ? root.at("name").string() : manifest.stem().string();
    scene.units = root.find("units") ? root.at("units").nonempty_string() : "m";
    JsonField comps = root.at("components");
    if (comps.size() > kMaxComponents)
      comps.error("more than " + std::to_string(kMaxComponents) + " components");
    if (comps.size() == 0) comps.error("a scene needs at least one component");
    fs::path base = manifest.parent_path();
    std::set<std::string> names;
    for (std::size_t k = 0; k < comps.size(); ++k) {
      ComponentInfo c = parse_component(comps.at(k), base, skip);
      if (!names.insert(c.name).second) {
        comps.at(k).at("name").error("duplicate component name \"" + c.name + "\"");
      }
      scene.components.push_back(std::move(c));
    }
    return scene;
  } catch (const ErrorException& e) {
    return std::unexpected(e.error);
  }
}

std::string fingerprint_of(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a, 64 bit
  for (unsigned char ch : bytes) h = (h ^ ch) * 0x100000001b3ull;
  char buf[32];
  std::snprintf(buf, sizeof buf, "fnv1a64:%016llx", (unsigned long long)h);
  return buf;
}

Result<Scene> load_scene(const fs::path& manifest, const std::set<std::string>& skip) {
  IBR_TRY(text, read_text_file(manifest, JsonLimits{}.max_bytes));
  IBR_TRY(j, parse_json(text, manifest.string()));
  IBR_TRY(scene, scene_from_json(j, manifest, skip));
  IBR_TRY(fp, fingerprint_scene(j, text, scene));
  scene.fingerprint = std::move(fp);
  return scene;
}

Result<Image> read_depth_file(const fs::path& path, const std::string& channel) {
  if (is_colmap_bin(path)) {
    IBR_TRY(bytes, read_text_file(path, std::size_t(kMaxImagePixels) * 4 + 64));
    IBR_TRY(h, read_colmap_header(bytes, bytes.size(), path));
    Image img(int(h.width), int(h.height), 1);
    std::memcpy(img.pixels.data(), bytes.data() + h.data_offset, img.pixels.size() * sizeof(float));
    return img;
  }
  int index = 0;
  if (!channel.empty()) {
    IBR_TRY(info, read_image_info(path));
    index = -1;
    for (std::size_t k = 0; k < info.channel_names.size(); ++k) {
      if (info.channel_names[k] == channel) index = static_cast<int>(k);
    }
    if (index < 0) return fail(path.string() + ": no depth channel \"" + channel + "\"");
    return read_image_raw(path, index);
  }
  IBR_TRY(all, read_image_raw(path, -1));
  // A color image given as depth: its first three channels differ somewhere (a gray image
  // stored as RGB has three equal ones and is accepted).
  if (all.channels >= 3) {
    for (std::size_t p = 0; p < all.pixels.size(); p += std::size_t(all.channels)) {
      if (all.pixels[p] != all.pixels[p + 1] || all.pixels[p] != all.pixels[p + 2]) {
        return fail(path.string() + ": a color image given as depth (" +
                    std::to_string(all.channels) +
                    " channels that differ); give a depth image, or name its depth channel "
                    "with \"depth_channel\"");
      }
    }
  }
  if (all.channels == 1) return all;
  Image first(all.width, all.height, 1);
  for (std::size_t p = 0; p < first.pixels.size(); ++p)
    first.pixels[p] = all.pixels[p * std::size_t(all.channels)];
  return first;
}

namespace detail {

Result<ComponentData> finish_component(const ComponentInfo& info, Image color, Image depth,
                                       bool whole, bool keep_depth) {
  ComponentData d;
  const bool no_color = color.pixels.empty() && color.width == 0;
  if (depth.width != info.camera.width || depth.height != info.camera.height ||
      (!no_color && (depth.width != color.width || depth.height != color.height))) {
    return fail(info.name + ": color and depth sizes differ (" + std::to_string(color.width) + "x" +
                std::to_string(color.height) + " vs " + std::to_string(depth.width) + "x" +
                std::to_string(depth.height) + ")");
  }
  // disparity_map's values, into their own image or over the depth they are computed from.
  if (keep_depth) d.disparity = Image(depth.width, depth.height, 1);
  float* disparity = keep_depth ? d.disparity.pixels.data() : depth.pixels.data();
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  for (int j = 0; j < depth.height; ++j) {
    for (int i = 0; i < depth.width; ++i) {
      const std::size_t k = std::size_t(j) * depth.width + i;
      const double stored = depth.pixels[k];
      const float scaled = static_cast<float>(stored * info.depth_scale);
      const float disp = stored_disparity(info.camera, i, j, stored, info.depth_kind,
                                          info.depth_scale, info.depth_max);
      if (is_sky(disp)) {
        ++d.valid_pixels, ++d.sky_pixels;
      } else if (disp > 0) {
        ++d.valid_pixels;
        lo = std::min(lo, double(scaled));
        hi = std::max(hi, double(scaled));
      }
      if (keep_depth) depth.pixels[k] = scaled;
      disparity[k] = disp;
    }
  }
  if (whole && d.valid_pixels == 0) {
    return fail(info.depth_path.string() + ": depth has no valid pixel (all <= 0, NaN, Inf" +
                std::string(info.depth_max > 0 ? " or >= depth_max" : "") + ")");
  }
  if (d.valid_pixels > d.sky_pixels) d.depth_min = lo, d.depth_max = hi;
  d.color = std::move(color);
  if (keep_depth) {
    d.depth = std::move(depth);
  } else {
    d.disparity = std::move(depth);
  }
  return d;
}

}  // namespace detail

Result<ComponentData> load_component(const ComponentInfo& info) {
  if (info.skipped) return fail(info.name + ": component was skipped when the scene was loaded");
  if (info.packed()) {
    Image color, depth;
    IBR_CHECK(detail::read_packed_pixels(info, true, nullptr, color, depth));
    return detail::finish_component(info, std::move(color), std::move(depth), true);
  }
  IBR_TRY(color, read_color_image(info.color_path));
  IBR_TRY(depth, read_depth_file(info.depth_path, info.depth_channel));
  return detail::finish_component(info, std::move(color), std::move(depth), true);
}

std::vector<Result<ComponentData>> load_components(std::span<const ComponentInfo* const> infos,
                                                   int threads, bool keep_depth) {
  // Task 2k decodes component k's color, 2k + 1 its depth (a packed component: task 2k reads
  // both, its tiles in OpenEXR's pool); then each component is finished.
  const std::size_t n = infos.size();
  ThreadPool pool(threads);
  std::vector<Result<Image>> files(2 * n, fail(""));
  for_each_task(pool, 2 * n, [&](std::size_t t) {
    const ComponentInfo& info = *infos[t / 2];
    if (info.skipped) return;
    if (info.packed()) {
      if (t % 2 == 1) return;
      Image color, depth;
      if (auto r = detail::read_packed_pixels(info, true, nullptr, color, depth); !r) {
        files[t] = std::unexpected(r.error());
      } else {
        files[t] = std::move(color);
        files[t + 1] = std::move(depth);
      }
      return;
    }
    files[t] = t % 2 == 0 ? read_color_image(info.color_path)
                          : read_depth_file(info.depth_path, info.depth_channel);
  });
  std::vector<Result<ComponentData>> out(n, fail(""));
  for_each_task(pool, n, [&](std::size_t k) {
    const ComponentInfo& info = *infos[k];
    if (info.skipped) {
      out[k] = fail(info.name + ": component was skipped when the scene was loaded");
    } else if (!files[2 * k]) {
      out[k] = std::unexpected(files[2 * k].error());
    } else if (!files[2 * k + 1]) {
      out[k] = std::unexpected(files[2 * k + 1].error());
    } else {
      out[k] = detail::finish_component(info, std::move(*files[2 * k]),
                                        std::move(*files[2 * k + 1]), true, keep_depth);
    }
  });
  return out;
}

Status write_manifest(const fs::path& path, const Json& manifest) {
  return write_file_atomic(path, dump_json(manifest));
}

}  // namespace ibr
