// A folder that keeps, across processes, what render() computes once per reference and is the
// same for every display: the items' topologies (render/mesh.hpp) and the pruning covers of
// their pairs (render/prune.hpp). A camera path's shards are separate processes, often at
// once on one machine, and each used to build every reference's topology and covers again
// before its first frame (docs/design.md §6.1). A file is named by the 64-bit content key of
// what it was made from and of the code that made it (render/content_key.hpp), so a changed
// state, scene or build makes new keys, never a wrong answer; a file that is not
// exactly what the key and the format say (short, corrupt, another version) is a miss, and
// whatever cannot be written is left unwritten: the cache changes the time, never the bytes,
// and never makes a render fail. Files are written atomically, so processes may share it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "render/mesh.hpp"
#include "render/prune.hpp"

namespace ibr {

// Claims, so that processes sharing the folder make each value once (the shards of a path
// that start together, on one machine or on a cluster's shared disk, used to each make every
// value the first frames need): a process about to make a value claims its key, an advisory
// lock (flock) on "<the value's file name>.lock" in the folder, which the kernel drops when
// the process ends, however it ends. One that finds the key claimed does its other work
// first, then waits for the claim and reads the value (or makes it, when the holder ended
// without storing it). A claim is granted at once where the folder cannot be locked (then each
// process makes what it needs, as without claims). Values do not depend on who made them, so claims
// change the time, never the bytes. A process must not wait for a claim while it holds one.
enum class CacheKind { kTopology = 1, kCover = 2 };
class CacheClaim {
 public:
  CacheClaim() = default;  // holds nothing
  CacheClaim(CacheClaim&& o) noexcept;
  CacheClaim& operator=(CacheClaim&& o) noexcept;
  CacheClaim(const CacheClaim&) = delete;
  CacheClaim& operator=(const CacheClaim&) = delete;
  // Removes the lock file, then releases the lock (store the value first).
  ~CacheClaim();

 private:
  friend class CacheFolder;
  static std::optional<CacheClaim> take(const std::filesystem::path& dir, CacheKind kind,
                                        std::uint64_t key, bool wait);
  int fd_ = -1;
  std::filesystem::path path_;
};

// The folder (made, with its parents, when first stored to), its values and its claims. Every
// member is thread-safe.
class CacheFolder {
 public:
  explicit CacheFolder(std::filesystem::path dir) : dir_(std::move(dir)) {}
  const std::filesystem::path& dir() const { return dir_; }

  // The stored value of a key, or nothing (no file, or one that fails its checks: a
  // topology's sizes and indices must fit its reference's width x height pixels).
  std::optional<ItemTopology> load_topology(std::uint64_t key, int width, int height) const;
  std::optional<PairCover> load_cover(std::uint64_t key) const;
  // Stores a value under its key (errors ignored: a miss later).
  void store_topology(std::uint64_t key, const ItemTopology& t) const;
  void store_cover(std::uint64_t key, const PairCover& c) const;

  // The claim on making the value of `key`, or nothing while another process holds it.
  std::optional<CacheClaim> try_claim(CacheKind kind, std::uint64_t key) const;
  // The claim on making the value of `key`, once no other process holds it (blocks till then).
  CacheClaim claim(CacheKind kind, std::uint64_t key) const;

 private:
  std::filesystem::path dir_;
};

// The payloads, exposed for tests: decode(encode(x)) == x; decoding refuses (nothing) bytes
// whose sizes or indices do not fit (a topology: those of a width x height reference).
std::string encode_topology(const ItemTopology& t);
std::optional<ItemTopology> decode_topology(std::string_view bytes, int width, int height);
std::string encode_cover(const PairCover& c);
std::optional<PairCover> decode_cover(std::string_view bytes);

}  // namespace ibr
