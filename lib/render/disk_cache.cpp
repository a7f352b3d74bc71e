// render/disk_cache.hpp. A file: the 8 bytes "ibrcache", then in native byte order (the
// folder is one machine's) u32 format version, u32 kind (1 topology, 2 cover), u64 key,
// u64 payload length, u64 XXH64 of the payload, then the payload: arrays as a u64 count and
// their elements. Files are named "<kind>-<16 hex digits of the key>.bin"; a write in progress
// is "<that name>.tmp<pid>-<n>" beside it, and a claim on making it "<that name>.lock".
#include "render/disk_cache.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <type_traits>

#include "core/file_io.hpp"
#include "scene/fingerprint.hpp"

namespace ibr {
namespace {

constexpr char kMagic[8] = {'i', 'b', 'r', 'c', 'a', 'c', 'h', 'e'};
constexpr std::uint32_t kVersion = 1;
constexpr std::uint32_t kTopology = 1, kCover = 2;
constexpr std::size_t kHeader = 8 + 4 + 4 + 8 + 8 + 8;

class Writer {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    out.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T, class A>
  void array(const std::vector<T, A>& v) {
    put(std::uint64_t(v.size()));
    if (!v.empty()) out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  std::string out;
};

class Reader {
 public:
  explicit Reader(std::string_view b) : bytes(b) {}
  template <class T>
  bool get(T& v) {
    if (bytes.size() - at < sizeof(T)) return false;
    std::memcpy(&v, bytes.data() + at, sizeof(T));
    at += sizeof(T);
    return true;
  }
  template <class T, class A>
  bool array(std::vector<T, A>& v) {
    std::uint64_t n = 0;
    if (!get(n) || n > (bytes.size() - at) / sizeof(T)) return false;
    v.resize(std::size_t(n));
    if (n)
      std::memcpy(v.data(), bytes.data() + at, std::size_t(n) * sizeof(T));  // (data() may be null)
    at += std::size_t(n) * sizeof(T);
    return true;
  }
  bool done() const { return at == bytes.size(); }

 private:
  std::string_view bytes;
  std::size_t at = 0;
};

std::filesystem::path file_of(const std::filesystem::path& dir, std::uint32_t kind,
                              std::uint64_t key) {
  char name[40];
  std::snprintf(name, sizeof name, "%s-%016llx.bin", kind == kTopology ? "topology" : "cover",
                static_cast<unsigned long long>(key));
  return dir / name;
}

// The whole file, when its header checks against the key and its payload (from kHeader on).
std::optional<std::string> load(const std::filesystem::path& dir, std::uint32_t kind,
                                std::uint64_t key) {
  auto bytes = read_text_file(file_of(dir, kind, key), std::size_t(1) << 32);
  if (!bytes || bytes->size() < kHeader) return std::nullopt;
  Reader r(std::string_view(*bytes).substr(8));
  std::uint32_t version = 0, k = 0;
  std::uint64_t stored_key = 0, length = 0, hash = 0;
  if (std::memcmp(bytes->data(), kMagic, 8) != 0 || !r.get(version) || !r.get(k) ||
      !r.get(stored_key) || !r.get(length) || !r.get(hash))
    return std::nullopt;
  const std::string_view payload = std::string_view(*bytes).substr(kHeader);
  if (version != kVersion || k != kind || stored_key != key || length != payload.size() ||
      xxh64(payload) != hash)
    return std::nullopt;
  return std::move(*bytes);
}

std::string_view payload_of(const std::string& file) {
  return std::string_view(file).substr(kHeader);
}

void store(const std::filesystem::path& dir, std::uint32_t kind, std::uint64_t key,
           const std::string& payload) {
  Writer header;
  header.out.append(kMagic, 8);
  header.put(kVersion), header.put(kind), header.put(key);
  header.put(std::uint64_t(payload.size())), header.put(xxh64(payload));
  // Written beside, then renamed over the name: readers see all of a file or none of it. Not
  // flushed to the disk (a file a crash truncates fails its checks: a miss); a failed write
  // is a miss later too.
  static std::atomic<unsigned> serial{0};
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);  // made on first use
  const std::filesystem::path path = file_of(dir, kind, key);
  std::filesystem::path temp = path;
  temp += ".tmp" + std::to_string(::getpid()) + "-" + std::to_string(serial++);
  {
    std::ofstream f(temp, std::ios::binary);
    f.write(header.out.data(), std::streamsize(header.out.size()));
    f.write(payload.data(), std::streamsize(payload.size()));
    if (!f.flush()) {
      f.close();
      std::filesystem::remove(temp, ec);
      return;
    }
  }
  std::filesystem::rename(temp, path, ec);
  if (ec) std::filesystem::remove(temp, ec);
}

// The lock file of a claim on (kind, key), opened (made when missing, with the folder), or
// -1 where it cannot be.
int open_lock(const std::filesystem::path& dir, std::uint32_t kind, std::uint64_t key,
              std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  path = file_of(dir, kind, key);
  path += ".lock";
  int fd = -1;
  do {
    fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  } while (fd < 0 && errno == EINTR);
  return fd;
}

}  // namespace

CacheClaim::CacheClaim(CacheClaim&& o) noexcept : fd_(o.fd_), path_(std::move(o.path_)) {
  o.fd_ = -1;
}

CacheClaim& CacheClaim::operator=(CacheClaim&& o) noexcept {
  if (this != &o) {
    CacheClaim gone(std::move(*this));
    fd_ = o.fd_, path_ = std::move(o.path_);
    o.fd_ = -1;
  }
  return *this;
}

CacheClaim::~CacheClaim() {
  if (fd_ < 0) return;
  // Removed while held: a process that opened it before waits on this file, then finds the
  // value stored; one that opens the name after makes a new file, and finds the value too.
  std::error_code ec;
  std::filesystem::remove(path_, ec);
  ::close(fd_);
}

std::optional<CacheClaim> CacheClaim::take(const std::filesystem::path& dir, CacheKind kind,
                                           std::uint64_t key, bool wait) {
  CacheClaim c;
  c.fd_ = open_lock(dir, std::uint32_t(kind), key, c.path_);
  if (c.fd_ < 0) return c;  // no lock to be had: granted
  int r = 0;
  do {
    r = ::flock(c.fd_, wait ? LOCK_EX : LOCK_EX | LOCK_NB);
  } while (r != 0 && errno == EINTR);
  if (r == 0) return c;
  const bool held = errno == EWOULDBLOCK;
  ::close(c.fd_);
  c.fd_ = -1;  // another process holds it (not this one's file to remove), or no locks here
  if (held) return std::nullopt;
  return c;  // a file system without locks: granted, nothing to release
}

std::optional<CacheClaim> CacheFolder::try_claim(CacheKind kind, std::uint64_t key) const {
  return CacheClaim::take(dir_, kind, key, false);
}

CacheClaim CacheFolder::claim(CacheKind kind, std::uint64_t key) const {
  return std::move(*CacheClaim::take(dir_, kind, key, true));
}

std::string encode_topology(const ItemTopology& t) {
  Writer w;
  w.put(std::int32_t(t.split));
  w.put(t.triangles_built), w.put(t.triangles_skin), w.put(t.quads_merged);
  w.array(t.kept);
  for (const ItemTopology::Part& p : t.parts) {
    w.put(p.first_seam);
    w.array(p.vertices), w.array(p.triangles), w.array(p.blocks), w.array(p.points);
  }
  return std::move(w.out);
}

std::optional<ItemTopology> decode_topology(std::string_view bytes, int width, int height) {
  Reader r(bytes);
  ItemTopology t;
  std::int32_t split = 0;
  if (!r.get(split) || !r.get(t.triangles_built) || !r.get(t.triangles_skin) ||
      !r.get(t.quads_merged) || !r.array(t.kept))
    return std::nullopt;
  t.split = split;
  // Of this reference: a payload of another (a forged or mixed-up file with a valid header)
  // would index past its pixels.
  const std::size_t pixels = std::size_t(width) * std::size_t(height);
  if (width <= 0 || height <= 0 || split < 0 || split > height || t.kept.size() != pixels)
    return std::nullopt;
  for (ItemTopology::Part& p : t.parts) {
    if (!r.get(p.first_seam) || !r.array(p.vertices) || !r.array(p.triangles) ||
        !r.array(p.blocks) || !r.array(p.points))
      return std::nullopt;
    // What render() indexes with these must stay in range.
    const std::size_t n = p.vertices.size(), ntri = p.triangles.size() / 3;
    if (p.triangles.size() % 3 != 0 || p.blocks.size() != ntri || p.first_seam > ntri)
      return std::nullopt;
    for (std::uint32_t v : p.triangles) {
      if (v >= n) return std::nullopt;
    }
    for (std::uint32_t v : p.points) {
      if (v >= n) return std::nullopt;
    }
    for (std::size_t k = 1; k < n; ++k) {
      if (p.vertices[k] <= p.vertices[k - 1]) return std::nullopt;
    }
    if (n > 0 && p.vertices.back() >= t.kept.size()) return std::nullopt;  // kept: per pixel
    for (const auto& b : p.blocks) {  // i0, j0, i1, j1: pixel columns and rows
      if (b[0] > b[2] || b[1] > b[3] || b[2] >= width || b[3] >= height) return std::nullopt;
    }
  }
  if (!r.done()) return std::nullopt;
  return t;
}

std::string encode_cover(const PairCover& c) {
  Writer w;
  for (const auto& part : c.triangles) w.array(part);
  return std::move(w.out);
}

std::optional<PairCover> decode_cover(std::string_view bytes) {
  Reader r(bytes);
  PairCover c;
  for (auto& part : c.triangles) {
    if (!r.array(part)) return std::nullopt;
  }
  if (!r.done()) return std::nullopt;
  return c;
}

std::optional<ItemTopology> CacheFolder::load_topology(std::uint64_t key, int width,
                                                       int height) const {
  auto file = load(dir_, kTopology, key);
  if (!file) return std::nullopt;
  auto t = decode_topology(payload_of(*file), width, height);
  if (t) t->content_key = key;
  return t;
}

std::optional<PairCover> CacheFolder::load_cover(std::uint64_t key) const {
  auto file = load(dir_, kCover, key);
  if (!file) return std::nullopt;
  auto c = decode_cover(payload_of(*file));
  if (c) c->key = key;
  return c;
}

void CacheFolder::store_topology(std::uint64_t key, const ItemTopology& t) const {
  store(dir_, kTopology, key, encode_topology(t));
}

void CacheFolder::store_cover(std::uint64_t key, const PairCover& c) const {
  store(dir_, kCover, key, encode_cover(c));
}

}  // namespace ibr
