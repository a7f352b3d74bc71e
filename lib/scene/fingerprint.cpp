// Scene fingerprints (fingerprint.hpp): XXH64 (Yann Collet's xxHash, 64-bit, seed 0) over
// canonical manifest fields and over each referenced file's bytes, and the comparison that
// names what changed.
#include "scene/fingerprint.hpp"

#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>

#include "core/parallel.hpp"
#include "scene/scene.hpp"

namespace ibr {
namespace {

namespace fs = std::filesystem;

constexpr std::uint64_t kP1 = 0x9E3779B185EBCA87ull, kP2 = 0xC2B2AE3D27D4EB4Full,
                        kP3 = 0x165667B19E3779F9ull, kP4 = 0x85EBCA77C2B2AE63ull,
                        kP5 = 0x27D4EB2F165667C5ull;

std::uint64_t read64(const unsigned char* p) {  // little-endian, whatever the machine
  std::uint64_t v = 0;
  for (int k = 7; k >= 0; --k) v = (v << 8) | p[k];
  return v;
}
std::uint64_t read32(const unsigned char* p) {
  return std::uint64_t(p[0]) | std::uint64_t(p[1]) << 8 | std::uint64_t(p[2]) << 16 |
         std::uint64_t(p[3]) << 24;
}
std::uint64_t round64(std::uint64_t acc, std::uint64_t input) {
  return std::rotl(acc + input * kP2, 31) * kP1;
}
std::uint64_t merge64(std::uint64_t h, std::uint64_t v) {
  return (h ^ round64(0, v)) * kP1 + kP4;
}

std::string hex16(std::uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", (unsigned long long)h);
  return buf;
}

// Each field of an object but `except`, as "<16 hex>" of its canonical JSON; the file-name
// fields lexically normalized first ("./a.png" and "a.png" are one file).
std::map<std::string, std::string> field_hashes(const Json& object, const char* except) {
  std::map<std::string, std::string> out;
  for (const auto& [key, value] : object.items()) {
    if (key == except) continue;
    Json v = value;
    if ((key == "color" || key == "depth" || key == "packed") && v.is_string())
      v = fs::path(v.get<std::string>()).lexically_normal().generic_string();
    out[key] = hex16(xxh64(canonical_json(v)));
  }
  return out;
}

// "a, b, c" (at most 4 names, then "...").
std::string some_names(const std::vector<ComponentFingerprint>& cs) {
  std::string s;
  for (std::size_t k = 0; k < cs.size() && k < 4; ++k) s += (k ? ", " : "") + cs[k].name;
  return cs.size() > 4 ? s + ", ..." : s;
}

std::string field_difference(const std::map<std::string, std::string>& was,
                             const std::map<std::string, std::string>& now,
                             const std::string& where) {
  for (const auto& [key, h] : now) {
    auto it = was.find(key);
    if (it == was.end()) return where + "field \"" + key + "\" was added";
    if (it->second != h) return where + "field \"" + key + "\" changed";
  }
  for (const auto& [key, h] : was) {
    if (!now.count(key)) return where + "field \"" + key + "\" was removed";
  }
  return {};
}

std::string file_difference(const std::string& was, const std::string& now, const fs::path& path,
                            const std::string& what) {
  if (was.empty() || now.empty() || was == now) return {};
  const std::string was_size = was.substr(0, was.find(':')),
                    now_size = now.substr(0, now.find(':'));
  return what + " file " + path.string() + " changed (" +
         (was_size == now_size ? "same size, other bytes"
                               : "size " + was_size + " -> " + now_size + " bytes") +
         ")";
}

}  // namespace

void Xxh64::update(const void* data, std::size_t size) {
  const auto* p = static_cast<const unsigned char*>(data);
  total_ += size;
  if (buffered_ + size < 32) {
    std::memcpy(buf_ + buffered_, p, size);
    buffered_ += size;
    return;
  }
  if (buffered_) {
    const std::size_t take = 32 - buffered_;
    std::memcpy(buf_ + buffered_, p, take);
    for (int k = 0; k < 4; ++k) v_[k] = round64(v_[k], read64(buf_ + 8 * k));
    p += take, size -= take, buffered_ = 0;
  }
  for (; size >= 32; p += 32, size -= 32) {
    for (int k = 0; k < 4; ++k) v_[k] = round64(v_[k], read64(p + 8 * k));
  }
  std::memcpy(buf_, p, size);
  buffered_ = size;
}

std::uint64_t Xxh64::digest() const {
  std::uint64_t h;
  if (total_ >= 32) {
    h = std::rotl(v_[0], 1) + std::rotl(v_[1], 7) + std::rotl(v_[2], 12) + std::rotl(v_[3], 18);
    for (int k = 0; k < 4; ++k) h = merge64(h, v_[k]);
  } else {
    h = kP5;  // seed 0
  }
  h += total_;
  const unsigned char* p = buf_;
  std::size_t n = buffered_;
  for (; n >= 8; p += 8, n -= 8) h = std::rotl(h ^ round64(0, read64(p)), 27) * kP1 + kP4;
  if (n >= 4) h = std::rotl(h ^ (read32(p) * kP1), 23) * kP2 + kP3, p += 4, n -= 4;
  for (; n > 0; ++p, --n) h = std::rotl(h ^ (*p * kP5), 11) * kP1;
  h ^= h >> 33, h *= kP2, h ^= h >> 29, h *= kP3, h ^= h >> 32;
  return h;
}

std::uint64_t xxh64(std::string_view bytes) {
  Xxh64 x;
  x.update(bytes.data(), bytes.size());
  return x.digest();
}

std::string canonical_json(const Json& v) {
  if (v.is_object()) {  // nlohmann::json keeps object keys sorted
    std::string s = "{";
    for (const auto& [key, value] : v.items()) {
      if (s.size() > 1) s += ',';
      s += Json(key).dump();
      s += ':';
      s += canonical_json(value);
    }
    return s + "}";
  }
  if (v.is_array()) {
    std::string s = "[";
    for (std::size_t k = 0; k < v.size(); ++k) {
      if (k) s += ',';
      s += canonical_json(v[k]);
    }
    return s + "]";
  }
  if (v.is_number()) {
    const double d = v.get<double>();
    char buf[40];
    if (std::trunc(d) == d && std::abs(d) < 9007199254740992.0)
      std::snprintf(buf, sizeof buf, "%lld", (long long)d);
    else
      std::snprintf(buf, sizeof buf, "%.17g", d);
    return buf;
  }
  return v.dump();  // strings (escaped), booleans, null
}

Result<std::string> file_identity(const fs::path& path) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), std::fclose);
  if (!f) return fail(path.string() + ": cannot be read for the scene's fingerprint");
  Xxh64 x;
  // 256 KiB: a small buffer, served by malloc's free lists, not a fresh mapping per file (a
  // 2 MiB huge page zeroed per file hashed cost 0.3 ms a file, 19 ms for 64 references).
  std::vector<unsigned char> buf(std::size_t(1) << 18);
  std::uint64_t size = 0;
  for (std::size_t n; (n = std::fread(buf.data(), 1, buf.size(), f.get())) > 0;) {
    x.update(buf.data(), n);
    size += n;
  }
  if (std::ferror(f.get())) return fail(path.string() + ": read error (scene fingerprint)");
  return std::to_string(size) + ":" + hex16(x.digest());
}

Result<SceneFingerprint> fingerprint_scene(const Json& manifest, std::string_view bytes,
                                           const Scene& scene, int threads) {
  SceneFingerprint fp;
  fp.legacy = fingerprint_of(bytes);
  fp.fields = field_hashes(manifest, "components");
  const Json& comps = manifest.at("components");
  fp.components.resize(scene.components.size());
  for (std::size_t k = 0; k < scene.components.size(); ++k) {
    fp.components[k].name = scene.components[k].name;
    fp.components[k].fields = field_hashes(comps.at(k), "");
  }
  // Task 2k hashes component k's color file, 2k + 1 its depth file.
  const std::size_t n = scene.components.size();
  ThreadPool pool(threads);
  std::vector<Result<std::string>> ids(2 * n, std::string());
  for_each_task(pool, 2 * n, [&](std::size_t t) {
    const ComponentInfo& c = scene.components[t / 2];
    if (c.skipped) return;
    // A packed file's identity is the one --pack recorded (its size checked by load_scene).
    ids[t] =
        c.packed() ? c.packed_identity : file_identity(t % 2 == 0 ? c.color_path : c.depth_path);
  });
  for (std::size_t t = 0; t < 2 * n; ++t) {
    if (!ids[t]) return std::unexpected(ids[t].error());
    (t % 2 == 0 ? fp.components[t / 2].color : fp.components[t / 2].depth) = *ids[t];
  }
  return fp;
}

std::string fingerprint_difference(const SceneFingerprint& recorded,
                                   const SceneFingerprint& current, const Scene& scene) {
  if (recorded.fields.empty() && recorded.components.empty()) {  // legacy: the bytes
    if (recorded.legacy == current.legacy) return {};
    return "the state predates content fingerprints; its fingerprint " + recorded.legacy +
           " is of the manifest's bytes, now " + current.legacy +
           " (restore the manifest, or, if the state's edits still apply to it, write \"" +
           current.legacy + "\" as the state's fingerprint of this scene)";
  }
  bool same_names = recorded.components.size() == current.components.size();
  for (const ComponentFingerprint& c : current.components) {
    bool found = false;
    for (const ComponentFingerprint& r : recorded.components) found = found || r.name == c.name;
    same_names = same_names && found;
  }
  if (!same_names) {
    return "its components are " + some_names(current.components) + "; the state's were " +
           some_names(recorded.components);
  }
  if (auto d = field_difference(recorded.fields, current.fields, ""); !d.empty()) return d;
  for (std::size_t k = 0; k < current.components.size(); ++k) {
    const ComponentFingerprint& c = current.components[k];
    const ComponentFingerprint* r = nullptr;
    for (const ComponentFingerprint& q : recorded.components) r = q.name == c.name ? &q : r;
    const std::string where = "component \"" + c.name + "\": ";
    if (auto d = field_difference(r->fields, c.fields, where); !d.empty()) return d;
    const ComponentInfo& info = scene.components[k];
    if (auto d = file_difference(r->color, c.color, info.color_path, "color"); !d.empty())
      return where + d;
    if (auto d = file_difference(r->depth, c.depth, info.depth_path, "depth"); !d.empty())
      return where + d;
  }
  return {};
}

SceneFingerprint merge_fingerprints(const SceneFingerprint& recorded,
                                    const SceneFingerprint& current) {
  SceneFingerprint out = current;
  for (ComponentFingerprint& c : out.components) {
    for (const ComponentFingerprint& r : recorded.components) {
      if (r.name != c.name) continue;
      if (c.color.empty()) c.color = r.color;
      if (c.depth.empty()) c.depth = r.depth;
    }
  }
  return out;
}

Json fingerprint_to_json(const SceneFingerprint& fp) {
  if (fp.fields.empty() && fp.components.empty()) return fp.legacy;
  Json comps = Json::array();
  for (const ComponentFingerprint& c : fp.components) {
    Json j = {{"name", c.name}, {"fields", c.fields}};
    if (!c.color.empty()) j["color"] = c.color;
    if (!c.depth.empty()) j["depth"] = c.depth;
    comps.push_back(std::move(j));
  }
  return {{"fields", fp.fields}, {"components", std::move(comps)}};
}

SceneFingerprint fingerprint_from_json(const JsonField& f) {
  SceneFingerprint fp;
  if (f.json().is_string()) {
    fp.legacy = f.nonempty_string();
    if (fp.legacy.rfind("fnv1a64:", 0) != 0)
      f.error("expected a fingerprint object or a \"fnv1a64:...\" string");
    return fp;
  }
  f.require_object();
  f.allow_only({"fields", "components"});
  const auto hashes = [](const JsonField& m) {
    m.require_object();
    std::map<std::string, std::string> out;
    for (const auto& [key, value] : m.json().items()) out[key] = m.at(key).nonempty_string();
    return out;
  };
  fp.fields = hashes(f.at("fields"));
  const JsonField comps = f.at("components");
  comps.require_array();
  if (comps.size() > kMaxComponents)
    comps.error("more than " + std::to_string(kMaxComponents) + " components");
  for (std::size_t k = 0; k < comps.size(); ++k) {
    const JsonField c = comps.at(k);
    c.require_object();
    c.allow_only({"name", "fields", "color", "depth"});
    ComponentFingerprint cf;
    cf.name = c.at("name").nonempty_string();
    cf.fields = hashes(c.at("fields"));
    if (auto s = c.find("color")) cf.color = s->nonempty_string();
    if (auto s = c.find("depth")) cf.depth = s->nonempty_string();
    fp.components.push_back(std::move(cf));
  }
  return fp;
}

}  // namespace ibr
