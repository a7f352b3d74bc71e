// Packed scenes (pack.hpp): OpenEXR 3.1 multi-part files, written with its C++ API (as
// core/exr_io.cpp does) and read with OpenEXRCore, its C API: the files are uncompressed, so a
// chunk's bytes are its pixels, and Core gives each chunk's place in the file without decoding
// anything; a load is a read of the chunks it needs and a copy of their lines into the images
// (the C++ API spends more than the copy on its frame-buffer machinery). Every OpenEXR
// exception is caught in the function that called OpenEXR; errors are one line naming the file.
#include "scene/pack.hpp"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIO.h>
#include <OpenEXR/ImfMultiPartOutputFile.h>
#include <OpenEXR/ImfOutputPart.h>
#include <OpenEXR/ImfPartType.h>
#include <OpenEXR/ImfTileDescription.h>
#include <OpenEXR/ImfTiledOutputPart.h>
#include <OpenEXR/openexr.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <memory>
#include <optional>
#include <set>

#include "core/exr_io.hpp"
#include "core/exr_memory.hpp"
#include "core/file_io.hpp"
#include "core/parallel.hpp"
#include "scene/depth_fusion.hpp"
#include "scene/fingerprint.hpp"
#include "scene/scene_detail.hpp"

namespace ibr {
namespace {

namespace fs = std::filesystem;

constexpr const char* kImagePart = "image";
constexpr const char* kProxyPart = "proxy";
constexpr const char* kBoundsPart = "bounds";

int ceil_div(int a, int b) {
  return (a + b - 1) / b;
}

std::string unreadable(const fs::path& path, const std::string& what) {
  std::string w = what;
  std::replace(w.begin(), w.end(), '\n', ' ');
  return path.string() + ": unreadable packed component: " + w;
}

// OpenEXRCore's messages: kept per thread for the error (Core would print them otherwise).
thread_local std::string core_message;
void keep_message(exr_const_context_t, exr_result_t, const char* message) {
  core_message = message ? message : "";
}

struct CoreError {
  std::string what;
};
// Throws CoreError for a failed Core call (caught where the file was opened).
void check(exr_result_t rv) {
  if (rv == EXR_ERR_SUCCESS) return;
  throw CoreError{core_message.empty() ? exr_get_default_error_message(rv) : core_message};
}

float load_le(const unsigned char* p) {  // little-endian float32, whatever the machine
  return std::bit_cast<float>(std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 |
                              std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24);
}

// An open packed file: its parts found and their layout checked.
struct PackedFile {
  exr_context_t ctx = nullptr;
  int image = -1, proxy = -1, bounds = -1;
  int width = 0, height = 0;
  PackedFile() = default;
  PackedFile(PackedFile&& o) noexcept
      : image(o.image), proxy(o.proxy), bounds(o.bounds), width(o.width), height(o.height) {
    std::swap(ctx, o.ctx);
  }
  PackedFile(const PackedFile&) = delete;
  PackedFile& operator=(const PackedFile&) = delete;
  PackedFile& operator=(PackedFile&&) = delete;
  ~PackedFile() {
    if (ctx) exr_finish(&ctx);
  }
};

// Whether part `part` is one uncompressed FLOAT tiled level of `names` (sorted, as EXR sorts
// them) with tiles of `tw` x `th`, over (0, 0) .. (w - 1, h - 1).
bool part_is(const PackedFile& p, int part, std::initializer_list<const char*> names, int w, int h,
             int tw, int th) {
  exr_storage_t storage;
  exr_compression_t compression;
  exr_attr_box2i_t dw;
  const exr_attr_chlist_t* chans = nullptr;
  uint32_t xs = 0, ys = 0;
  exr_tile_level_mode_t level;
  exr_tile_round_mode_t round;
  check(exr_get_storage(p.ctx, part, &storage));
  if (storage != EXR_STORAGE_TILED) return false;
  check(exr_get_compression(p.ctx, part, &compression));
  check(exr_get_data_window(p.ctx, part, &dw));
  check(exr_get_channels(p.ctx, part, &chans));
  check(exr_get_tile_descriptor(p.ctx, part, &xs, &ys, &level, &round));
  if (compression != EXR_COMPRESSION_NONE || level != EXR_TILE_ONE_LEVEL || dw.min.x != 0 ||
      dw.min.y != 0 || (w > 0 && (dw.max.x != w - 1 || dw.max.y != h - 1)) ||
      (tw > 0 && (int(xs) != tw || int(ys) != th)) || chans->num_channels != int(names.size())) {
    return false;
  }
  int k = 0;
  for (const char* n : names) {
    const exr_attr_chlist_entry_t& e = chans->entries[k++];
    if (std::strcmp(e.name.str, n) != 0 || e.pixel_type != EXR_PIXEL_FLOAT || e.x_sampling != 1 ||
        e.y_sampling != 1)
      return false;
  }
  return true;
}

// Opens `path` and checks its layout. Throws CoreError (the caller catches).
Result<PackedFile> open_packed(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return fail(path.string() + ": no such file");
  PackedFile p;
  exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
  init.error_handler_fn = keep_message;
  core_message.clear();
  check(exr_start_read(&p.ctx, path.c_str(), &init));
  int parts = 0;
  check(exr_get_count(p.ctx, &parts));
  for (int k = 0; k < parts; ++k) {
    const char* name = nullptr;
    if (exr_get_name(p.ctx, k, &name) != EXR_ERR_SUCCESS || !name) continue;
    if (std::strcmp(name, kImagePart) == 0) p.image = k;
    if (std::strcmp(name, kProxyPart) == 0) p.proxy = k;
    if (std::strcmp(name, kBoundsPart) == 0) p.bounds = k;
  }
  if (p.image < 0 || p.proxy < 0 || p.bounds < 0)
    return fail(unreadable(path, "not a packed component (parts image, proxy, bounds)"));
  if (!part_is(p, p.image, {"B", "G", "R", "Z"}, 0, 0, kBoundsTile, kBoundsTile))
    return fail(unreadable(path,
                           "the image part is not uncompressed 32 x 32 tiles of float "
                           "R, G, B, Z from (0, 0)"));
  exr_attr_box2i_t dw;
  check(exr_get_data_window(p.ctx, p.image, &dw));
  p.width = dw.max.x + 1;
  p.height = dw.max.y + 1;
  IBR_CHECK(detail::check_decoded_size(path, p.width, p.height, 4));
  const int cw = ceil_div(p.width, kProxyBlock), ch = ceil_div(p.height, kProxyBlock);
  const int bw = ceil_div(p.width, kBoundsTile), bh = ceil_div(p.height, kBoundsTile);
  if (!part_is(p, p.proxy, {"D"}, cw, ch, cw, ch) ||
      !part_is(p, p.bounds, {"Dmax", "Dmin"}, bw, bh, bw, bh)) {
    return fail(unreadable(path, "its proxy or bounds part has the wrong size or channels"));
  }
  return p;
}

// Copies an uncompressed chunk of tile (tx, ty) of `tile` x `tile` pixels (per line, each
// channel's run of floats, channels in `order`) into the images: `dest[c]` the image that
// channel c goes to (null: skipped), at channel offset `off[c]`.
void scatter_chunk(const unsigned char* bytes, const exr_chunk_info_t& ci, int tile,
                   Image* const* dest, const int* off, int channels) {
  const int x0 = ci.start_x * tile, y0 = ci.start_y * tile;
  const std::size_t run = std::size_t(ci.width) * 4;
  for (int l = 0; l < ci.height; ++l) {
    const unsigned char* line = bytes + std::size_t(l) * run * channels;
    for (int c = 0; c < channels; ++c) {
      Image* img = dest[c];
      if (!img) continue;
      const unsigned char* src = line + run * c;
      const std::size_t nc = std::size_t(img->channels);
      float* out = img->pixels.data() + (std::size_t(y0 + l) * img->width + x0) * nc + off[c];
      for (int i = 0; i < ci.width; ++i) out[std::size_t(i) * nc] = load_le(src + 4 * i);
    }
  }
}

// Reads the single tile of a proxy or bounds part: an image of its size, channels in `order`
// (the file's is sorted; `order[c]` = which of them goes to channel c).
Image read_single_tile(const PackedFile& p, int part, int channels, const int* order) {
  exr_attr_box2i_t dw;
  check(exr_get_data_window(p.ctx, part, &dw));
  Image img(dw.max.x + 1, dw.max.y + 1, channels);
  exr_chunk_info_t ci;
  check(exr_read_tile_chunk_info(p.ctx, part, 0, 0, 0, 0, &ci));
  const std::size_t want = img.pixels.size() * 4;
  if (ci.packed_size != want || ci.width != img.width || ci.height != img.height)
    throw CoreError{"a proxy part's chunk has the wrong size"};
  std::vector<unsigned char> bytes(want);
  check(exr_read_chunk(p.ctx, part, &ci, bytes.data()));
  Image* dest[4] = {&img, &img, &img, &img};
  scatter_chunk(bytes.data(), ci, img.width, dest, order, channels);
  return img;
}

Imath::Box2i box(int w, int h) {
  return Imath::Box2i(Imath::V2i(0, 0), Imath::V2i(w - 1, h - 1));
}

// A part of one tile holding the whole `w` x `h` image (one chunk: one read).
Imf::Header single_tile_header(const Imath::Box2i& display, int w, int h, const char* name,
                               std::initializer_list<const char*> channels) {
  Imf::Header hd(display, box(w, h));
  hd.setName(name);
  hd.setType(Imf::TILEDIMAGE);
  hd.setTileDescription(Imf::TileDescription(unsigned(w), unsigned(h), Imf::ONE_LEVEL));
  hd.compression() = Imf::NO_COMPRESSION;
  for (const char* c : channels) hd.channels().insert(c, Imf::Channel(Imf::FLOAT));
  return hd;
}

void write_single_tile_part(Imf::MultiPartOutputFile& file, int part, const Image& img,
                            std::initializer_list<const char*> names) {
  Imf::TiledOutputPart out(file, part);
  const int nc = img.channels;
  const std::size_t xs = sizeof(float) * nc, ys = xs * img.width;
  char* base = const_cast<char*>(reinterpret_cast<const char*>(img.pixels.data()));
  Imf::FrameBuffer fb;
  int c = 0;
  for (const char* n : names)
    fb.insert(n, Imf::Slice(Imf::FLOAT, base + sizeof(float) * c++, xs, ys));
  out.setFrameBuffer(fb);
  out.writeTile(0, 0);
}

// The packed file's bytes: color (3 channels) and raw depth (1) of one size, and the proxy.
Result<std::string> encode_packed(const Image& color, const Image& depth, const DepthProxy& proxy) {
  try {
    const int w = color.width, h = color.height;
    Imf::Header headers[3];
    headers[0] = Imf::Header(w, h);
    headers[0].setName(kImagePart);
    headers[0].setType(Imf::TILEDIMAGE);
    headers[0].setTileDescription(Imf::TileDescription(kBoundsTile, kBoundsTile, Imf::ONE_LEVEL));
    headers[0].compression() = Imf::NO_COMPRESSION;
    for (const char* c : {"R", "G", "B", "Z"})
      headers[0].channels().insert(c, Imf::Channel(Imf::FLOAT));
    const Imath::Box2i display = headers[0].displayWindow();
    headers[1] =
        single_tile_header(display, proxy.coarse.width, proxy.coarse.height, kProxyPart, {"D"});
    headers[2] = single_tile_header(display, proxy.bounds.width, proxy.bounds.height, kBoundsPart,
                                    {"Dmin", "Dmax"});
    detail::MemoryOStream os;
    {
      Imf::MultiPartOutputFile file(os, headers, 3, false, detail::exr_threads());
      {
        Imf::TiledOutputPart out(file, 0);
        Imf::FrameBuffer fb;
        char* cb = const_cast<char*>(reinterpret_cast<const char*>(color.pixels.data()));
        char* db = const_cast<char*>(reinterpret_cast<const char*>(depth.pixels.data()));
        const std::size_t cx = 3 * sizeof(float);
        for (int c = 0; c < 3; ++c)
          fb.insert(std::string(1, "RGB"[c]),
                    Imf::Slice(Imf::FLOAT, cb + c * sizeof(float), cx, cx * w));
        fb.insert("Z", Imf::Slice(Imf::FLOAT, db, sizeof(float), sizeof(float) * w));
        out.setFrameBuffer(fb);
        out.writeTiles(0, out.numXTiles() - 1, 0, out.numYTiles() - 1);
      }
      write_single_tile_part(file, 1, proxy.coarse, {"D"});
      write_single_tile_part(file, 2, proxy.bounds, {"Dmin", "Dmax"});
    }
    return os.take();
  } catch (const std::exception& e) {
    return fail(e.what());
  } catch (...) {
    return fail("unknown OpenEXR error");
  }
}

Status check_tiles(const ComponentInfo& info, const TileSet* tiles) {
  if (!tiles || tiles->empty()) return {};
  const std::size_t n = std::size_t(ceil_div(info.camera.width, kBoundsTile)) *
                        std::size_t(ceil_div(info.camera.height, kBoundsTile));
  if (tiles->size() != n) {
    return fail(info.name + ": the tile set has " + std::to_string(tiles->size()) +
                " entries, the component " + std::to_string(n) + " tiles of 32 x 32");
  }
  return {};
}

// Zeroes the pixels of the tiles not in `tiles` (null or empty: none).
void zero_other_tiles(Image& img, const TileSet* tiles) {
  if (!tiles || tiles->empty() || img.pixels.empty()) return;
  const int tx = ceil_div(img.width, kBoundsTile);
  const std::size_t nc = std::size_t(img.channels);
  for (int j = 0; j < img.height; ++j) {
    const std::size_t trow = std::size_t(j / kBoundsTile) * tx;
    float* row = img.pixels.data() + std::size_t(j) * img.width * nc;
    for (int t = 0; t < tx; ++t) {
      if ((*tiles)[trow + t]) continue;
      const int i0 = t * kBoundsTile, i1 = std::min(img.width, i0 + kBoundsTile);
      std::fill(row + i0 * nc, row + i1 * nc, 0.0f);
    }
  }
}

bool whole(const TileSet* tiles) {
  return !tiles || tiles->empty();
}

}  // namespace

namespace detail {

Result<PackedSize> read_packed_size(const fs::path& path) {
  try {
    IBR_TRY(p, open_packed(path));
    return PackedSize{p.width, p.height};
  } catch (const CoreError& e) {
    return fail(unreadable(path, e.what));
  }
}

Status read_packed_pixels(const ComponentInfo& info, bool color, const TileSet* tiles,
                          Image& color_out, Image& depth_out) {
  const fs::path& path = info.packed_path;
  try {
    IBR_TRY(p, open_packed(path));
    if (p.width != info.camera.width || p.height != info.camera.height)
      return fail(unreadable(path, "its size changed since the scene was loaded"));
    const int w = p.width, h = p.height;
    depth_out = Image(w, h, 1);
    color_out = color ? Image(w, h, 3) : Image();
    // The file's channels B, G, R, Z: where each goes.
    Image* dest[4] = {color ? &color_out : nullptr, color ? &color_out : nullptr,
                      color ? &color_out : nullptr, &depth_out};
    const int off[4] = {2, 1, 0, 0};
    const int tx = ceil_div(w, kBoundsTile), ty = ceil_div(h, kBoundsTile);
    std::vector<exr_chunk_info_t> chunks;
    for (int j = 0; j < ty; ++j) {
      for (int i = 0; i < tx; ++i) {
        if (!whole(tiles) && !(*tiles)[std::size_t(j) * tx + i]) continue;
        exr_chunk_info_t ci;
        check(exr_read_tile_chunk_info(p.ctx, p.image, i, j, 0, 0, &ci));
        if (ci.packed_size != std::uint64_t(ci.width) * ci.height * 16 || ci.start_x != i ||
            ci.start_y != j || ci.width > kBoundsTile || ci.height > kBoundsTile)
          throw CoreError{"tile (" + std::to_string(i) + ", " + std::to_string(j) +
                          ") has the wrong size"};
        chunks.push_back(ci);
      }
    }
    if (chunks.empty()) return {};
    // A row of tiles at a time: its chunks' span of the file read at once when it is mostly
    // wanted (every tile, or the chunks lie close), else chunk by chunk; one buffer of a row's
    // size serves every row, so a load touches the file's bytes in a few hundred KB instead of
    // a buffer of the whole file's size (its pages were faulted in for each component).
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(nullptr, std::fclose);
    std::vector<unsigned char> bytes;
    for (std::size_t r0 = 0, r1 = 0; r0 < chunks.size(); r0 = r1) {
      std::uint64_t lo = chunks[r0].data_offset, hi = 0, sum = 0;
      for (r1 = r0; r1 < chunks.size() && chunks[r1].start_y == chunks[r0].start_y; ++r1) {
        lo = std::min(lo, chunks[r1].data_offset);
        hi = std::max(hi, chunks[r1].data_offset + chunks[r1].packed_size);
        sum += chunks[r1].packed_size;
      }
      if (hi - lo <= 2 * sum) {
        if (!f) f.reset(std::fopen(path.c_str(), "rbe"));
        bytes.resize(std::max<std::size_t>(bytes.size(), hi - lo));
        if (!f || ::fseeko(f.get(), off_t(lo), SEEK_SET) != 0 ||
            std::fread(bytes.data(), 1, hi - lo, f.get()) != hi - lo)
          throw CoreError{"Unexpected end of file."};
        for (std::size_t k = r0; k < r1; ++k)
          scatter_chunk(bytes.data() + (chunks[k].data_offset - lo), chunks[k], kBoundsTile, dest,
                        off, 4);
      } else {
        bytes.resize(
            std::max<std::size_t>(bytes.size(), std::size_t(kBoundsTile) * kBoundsTile * 16));
        for (std::size_t k = r0; k < r1; ++k) {
          check(exr_read_chunk(p.ctx, p.image, &chunks[k], bytes.data()));
          scatter_chunk(bytes.data(), chunks[k], kBoundsTile, dest, off, 4);
        }
      }
    }
    return {};
  } catch (const CoreError& e) {
    return fail(unreadable(path, e.what));
  }
}

}  // namespace detail

Result<DepthProxy> load_proxy(const ComponentInfo& info) {
  if (info.skipped) return fail(info.name + ": component was skipped when the scene was loaded");
  if (!info.packed()) {
    IBR_TRY(depth, read_depth_file(info.depth_path, info.depth_channel));
    IBR_TRY(d, detail::finish_component(info, Image(), std::move(depth), false));
    return make_proxy(d.disparity);
  }
  const fs::path& path = info.packed_path;
  try {
    IBR_TRY(p, open_packed(path));
    DepthProxy out;
    out.width = p.width;
    out.height = p.height;
    const int d[1] = {0}, minmax[2] = {1, 0};  // the file's Dmax, Dmin
    out.coarse = read_single_tile(p, p.proxy, 1, d);
    out.bounds = read_single_tile(p, p.bounds, 2, minmax);
    float lo = 0, hi = 0;
    for (std::size_t t = 0; 2 * t < out.bounds.pixels.size(); ++t) {
      const float a = out.bounds.pixels[2 * t], b = out.bounds.pixels[2 * t + 1];
      if (!(b > 0)) continue;
      lo = hi > 0 ? std::min(lo, a) : a;
      hi = std::max(hi, b);
    }
    out.disparity_min = lo;
    out.disparity_max = hi;
    return out;
  } catch (const CoreError& e) {
    return fail(unreadable(path, e.what));
  }
}

Result<ComponentData> load_component_parts(const ComponentInfo& info, const ComponentParts& parts) {
  if (info.skipped) return fail(info.name + ": component was skipped when the scene was loaded");
  IBR_CHECK(check_tiles(info, parts.tiles));
  Image color, depth;
  if (info.packed()) {
    IBR_CHECK(detail::read_packed_pixels(info, parts.color, parts.tiles, color, depth));
  } else {
    if (parts.color) {
      IBR_TRY(c, read_color_image(info.color_path));
      color = std::move(c);
    }
    IBR_TRY(d, read_depth_file(info.depth_path, info.depth_channel));
    depth = std::move(d);
    if (depth.width == info.camera.width && depth.height == info.camera.height) {
      zero_other_tiles(depth, parts.tiles);
      if (color.width == depth.width && color.height == depth.height)
        zero_other_tiles(color, parts.tiles);
    }
  }
  return detail::finish_component(info, std::move(color), std::move(depth), whole(parts.tiles));
}

Result<Image> load_component_color(const ComponentInfo& info) {
  if (info.skipped) return fail(info.name + ": component was skipped when the scene was loaded");
  if (!info.packed()) return read_color_image(info.color_path);
  Image color, depth;
  IBR_CHECK(detail::read_packed_pixels(info, true, nullptr, color, depth));
  return color;
}

namespace {

// The fused stored depths pack_scene writes: with kFused, of the components whose depth noise
// is declared (scene/depth_fusion.hpp); none when there are none.
Result<std::optional<SceneFusion>> fusion_for(const Scene& scene, PackDepth depth,
                                              ThreadPool& pool) {
  const bool noisy = std::any_of(scene.components.begin(), scene.components.end(),
                                 [](const ComponentInfo& c) { return !c.uncertainty.exact(); });
  if (depth != PackDepth::kFused || !noisy) return std::optional<SceneFusion>();
  IBR_TRY(f, fuse_scene_depths(scene, pool));
  return std::optional<SceneFusion>(std::move(f));
}

}  // namespace

Result<PackStats> pack_scene(const Scene& scene, const Json& manifest, const fs::path& dir,
                             int threads, PackDepth depth) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec) || !fs::is_empty(dir, ec))
      return fail(dir.string() + ": exists and is not an empty folder");
  }
  for (const ComponentInfo& c : scene.components) {
    if (c.skipped) return fail(c.name + ": a skipped component cannot be packed");
  }
  ThreadPool pool(threads);
  IBR_TRY(fusion, fusion_for(scene, depth, pool));
  PackStats stats;
  if (fusion) stats.fusion = fusion->stats;
  fs::path target = dir.lexically_normal();
  if (target.filename().empty()) target = target.parent_path();
  std::string temp_name = target.filename().string();
  temp_name.insert(temp_name.begin(), '.');
  temp_name.append(".tmp-pack");
  const fs::path temp = target.parent_path() / temp_name;
  fs::remove_all(temp, ec);
  if (!fs::create_directories(temp, ec) || ec)
    return fail(temp.string() + ": cannot create folder (" + ec.message() + ")");
  struct Packed {
    std::string file, identity;
    std::uintmax_t bytes = 0;
  };
  const std::size_t n = scene.components.size();
  std::vector<Result<Packed>> done(n, fail(""));
  // File names: the component's name where it is a plain file name, else its index.
  auto file_name = [&](std::size_t k) {
    const std::string& name = scene.components[k].name;
    bool plain = name.size() <= 200 && name != "." && name != "..";
    for (char ch : name)
      plain = plain &&
              (std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_' || ch == '.');
    return (plain ? name : "component" + std::to_string(k)) + ".exr";
  };
  for_each_task(pool, n, [&](std::size_t k) {
    const ComponentInfo& info = scene.components[k];
    // The color and the raw stored depth (before depth_scale), exactly as a load reads them.
    Image color, raw;
    if (info.packed()) {
      if (auto r = detail::read_packed_pixels(info, true, nullptr, color, raw); !r) {
        done[k] = std::unexpected(r.error());
        return;
      }
    } else {
      auto c = read_color_image(info.color_path);
      auto r = c ? read_depth_file(info.depth_path, info.depth_channel) : Result<Image>(fail(""));
      if (!c || !r) {
        done[k] = std::unexpected(!c ? c.error() : r.error());
        return;
      }
      color = std::move(*c);
      raw = std::move(*r);
    }
    if (fusion && fusion->fused[k]) raw = std::move(fusion->stored[k]);
    auto d = detail::finish_component(info, color, raw, true);
    if (!d) {
      done[k] = std::unexpected(d.error());
      return;
    }
    auto bytes = encode_packed(color, raw, make_proxy(d->disparity));
    if (!bytes) {
      done[k] = fail(info.name + ": cannot encode the packed file: " + bytes.error().message);
      return;
    }
    Packed p;
    p.file = file_name(k);
    p.bytes = bytes->size();
    p.identity = std::to_string(bytes->size()) + ":" + [&] {
      char buf[17];
      std::snprintf(buf, sizeof buf, "%016llx", (unsigned long long)xxh64(*bytes));
      return std::string(buf);
    }();
    if (auto w = write_file_atomic(temp / p.file, *bytes); !w) {
      done[k] = std::unexpected(w.error());
      return;
    }
    done[k] = std::move(p);
  });
  Json out = manifest;
  out["name"] = scene.name;
  std::set<std::string> files;
  for (std::size_t k = 0; k < n; ++k) {
    if (!done[k]) {
      fs::remove_all(temp, ec);
      return std::unexpected(done[k].error());
    }
    std::string file = done[k]->file;
    if (!files.insert(file).second) {  // "a.b" and "a.b" cannot both be; index-named collide
      fs::remove_all(temp, ec);
      return fail(scene.components[k].name + ": two components pack to one file " + file);
    }
    Json& c = out["components"][k];
    c.erase("color");
    c.erase("depth");
    c.erase("depth_channel");
    c["packed"] = file;
    c["packed_identity"] = done[k]->identity;
    stats.bytes += done[k]->bytes;
  }
  stats.components = n;
  if (auto w = write_manifest(temp / "scene.json", out); !w) {
    fs::remove_all(temp, ec);
    return std::unexpected(w.error());
  }
  if (fs::exists(target, ec)) fs::remove(target, ec);  // the empty folder
  fs::rename(temp, target, ec);
  if (ec) {
    const std::string why = ec.message();
    fs::remove_all(temp, ec);
    return fail(target.string() + ": cannot rename the packed folder into place (" + why + ")");
  }
  return stats;
}

}  // namespace ibr
