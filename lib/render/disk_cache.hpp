// A folder that keeps, across processes, what render() computes once per reference and is the
// same for every display: the items' topologies (render/mesh.hpp) and the pruning covers of
// their pairs (render/prune.hpp). A camera path's shards are separate processes, often at
// once on one machine, and each used to build every reference's topology and covers again
// before its first frame (docs/design.md §6.1). A file is named by the 64-bit content key of
// what it was made from (the reference's disparity bytes, its mask, its camera, the settings),
// so a changed state or scene makes new keys, never a wrong answer; a file that is not
// exactly what the key and the format say (short, corrupt, another version) is a miss, and
// whatever cannot be written is left unwritten: the cache changes the time, never the bytes,
// and never makes a render fail. Files are written atomically, so processes may share it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "render/mesh.hpp"
#include "render/prune.hpp"

namespace ibr {

// The folder for the rest of the process (empty, the default: none); a tool's --cache, set
// while parsing, before any render. Made (with its parents) when first stored to.
void set_render_cache_dir(const std::filesystem::path& dir);
const std::filesystem::path& render_cache_dir();

// The content key of build_topology(item, threshold, merge, split): XXH64 of a format tag,
// the item's disparity bytes, its mask (or none), its reference camera and the arguments.
std::uint64_t topology_key(const DrawItem& item, double threshold, bool merge, int split);
// The content key of pair_cover(a, inner_quads(ta), b, tb): the two topologies' keys and the
// two reference cameras (the cover is in the references' own pixels: transforms cancel).
std::uint64_t cover_key(std::uint64_t topology_a, const Camera& a, std::uint64_t topology_b,
                        const Camera& b);

// The stored value of a key in render_cache_dir(), or nothing (no folder, no file, or one
// that fails its checks). Thread-safe.
std::optional<ItemTopology> load_topology(std::uint64_t key);
std::optional<PairCover> load_cover(std::uint64_t key);
// Stores a value under its key in render_cache_dir() (nothing without one; errors ignored).
// Thread-safe.
void store_topology(std::uint64_t key, const ItemTopology& t);
void store_cover(std::uint64_t key, const PairCover& c);

// The payloads, exposed for tests: decode(encode(x)) == x; decoding refuses (nothing) bytes
// whose sizes or indices do not fit.
std::string encode_topology(const ItemTopology& t);
std::optional<ItemTopology> decode_topology(std::string_view bytes);
std::string encode_cover(const PairCover& c);
std::optional<PairCover> decode_cover(std::string_view bytes);

}  // namespace ibr
