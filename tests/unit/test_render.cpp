// The renderer against its own references and closed-form scenes: exact point-mode
// self-views, triangle-mode PSNR, skins, AOVs and economy counters, docs/design.md §8 hard cases.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <glm/gtc/matrix_transform.hpp>
#include <optional>
#include <random>
#include <set>
#include <thread>

#include "camera/framing.hpp"
#include "core/parallel.hpp"
#include "render/content_key.hpp"
#include "render/disk_cache.hpp"
#include "render/mesh.hpp"
#include "render/post.hpp"
#include "render/prune.hpp"
#include "render/render.hpp"
#include "render/render_context.hpp"
#include "render/render_shortcuts.hpp"
#include "support/analytic.hpp"
#include "support/test_context.hpp"

namespace ibr {
namespace {

struct Component {
  ComponentInfo info;
  ComponentData data;
};

Component analytic_component(const LookAt& la, int w, int h, DepthKind kind,
                             const glm::dvec3& offset = {}, double scale = 1.0) {
  Component c;
  c.info.name = "ref";
  c.info.camera = *camera_from_look_at(la, w, h);
  c.info.depth_kind = kind;
  testdata::Rendered r = testdata::render(c.info.camera, kind, offset, scale);
  c.data.color = r.color;
  c.data.depth = r.depth;
  c.data.disparity = disparity_map(c.info.camera, r.depth, kind, 1.0);
  for (float d : c.data.disparity.pixels) c.data.valid_pixels += d > 0;
  return c;
}

std::vector<DrawItem> items_of(const std::vector<Component>& cs) {
  std::vector<DrawItem> items;
  for (std::size_t k = 0; k < cs.size(); ++k) {
    DrawItem it;
    it.component = std::uint32_t(k);
    it.info = &cs[k].info;
    it.data = &cs[k].data;
    items.push_back(it);
  }
  return items;
}

double psnr(const Image& a, const Image& b, const Image& valid) {
  double se = 0;
  std::size_t n = 0;
  for (int j = 0; j < a.height; ++j) {
    for (int i = 0; i < a.width; ++i) {
      if (valid.at(i, j) <= 0) continue;
      for (int c = 0; c < 3; ++c) {
        double d = linear_to_srgb(a.at(i, j, c)) - linear_to_srgb(b.at(i, j, c));
        se += d * d;
      }
      n += 3;
    }
  }
  return 10 * std::log10(1.0 / std::max(se / n, 1e-20));
}

class RenderTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { ctx_ = new RenderContext(); }
  static void TearDownTestSuite() {
    delete ctx_;
    ctx_ = nullptr;
  }
  static RenderResult run(const std::vector<Component>& cs, const Camera& display,
                          const RenderSettings& s, const RenderShortcuts& x = {}) {
    auto r = render(*ctx_, items_of(cs), display, s, x);
    EXPECT_TRUE(r) << (r ? "" : r.error().message);
    return r ? std::move(*r) : RenderResult{};
  }
  static inline RenderContext* ctx_ = nullptr;  // the suite's: its caches are kept across tests
};

TEST_F(RenderTest, PointModeSelfViewIsExact) {
  std::vector<Component> cs = {analytic_component(testdata::view(1), 160, 120, DepthKind::kRange)};
  RenderSettings s;
  s.mode = RenderMode::kPoint;
  s.aovs.source = true;
  RenderResult r = run(cs, cs[0].info.camera, s);
  ASSERT_EQ(r.color.width, 160);
  std::size_t checked = 0;
  for (int j = 0; j < 120; ++j) {
    for (int i = 0; i < 160; ++i) {
      bool valid = cs[0].data.disparity.at(i, j) > 0;
      ASSERT_EQ(r.color.at(i, j, 3), valid ? 1.f : 0.f) << i << "," << j;
      if (!valid) continue;
      for (int c = 0; c < 3; ++c) ASSERT_EQ(r.color.at(i, j, c), cs[0].data.color.at(i, j, c));
      ASSERT_EQ(r.ids[4 * (std::size_t(j) * 160 + i) + 1], std::uint32_t(j * 160 + i));
      ++checked;
    }
  }
  EXPECT_GT(checked, 15000u);
  EXPECT_EQ(r.stats.triangles_built, 0u);  // economy: point mode builds no triangles
  EXPECT_EQ(r.stats.points_drawn, checked);
}

TEST_F(RenderTest, TriangleModeSelfViewAbove40dB) {
  std::vector<Component> cs = {analytic_component(testdata::view(0), 200, 150, DepthKind::kZ)};
  RenderSettings s;
  RenderResult r = run(cs, cs[0].info.camera, s);
  double p = psnr(r.color, cs[0].data.color, cs[0].data.disparity);
  EXPECT_GE(p, 40.0);
  EXPECT_GT(r.stats.triangles_drawn, 1000u);
  EXPECT_EQ(r.stats.aov_readbacks, 0u);  // economy: no AOV read back unless asked
  EXPECT_TRUE(r.z.pixels.empty());
  EXPECT_TRUE(r.ids.empty());
}

TEST_F(RenderTest, RendersAreDeterministic) {
  std::vector<Component> cs = {analytic_component(testdata::view(0), 128, 96, DepthKind::kZ),
                               analytic_component(testdata::view(2), 128, 96, DepthKind::kRange)};
  Camera d = *camera_from_look_at(testdata::view(1), 150, 100);
  for (RenderMode m : {RenderMode::kPoint, RenderMode::kLine, RenderMode::kTriangle}) {
    RenderSettings s;
    s.mode = m;
    s.aovs = {true, true, true, true};
    RenderResult a = run(cs, d, s), b = run(cs, d, s);
    EXPECT_EQ(a.color.pixels, b.color.pixels);
    EXPECT_EQ(a.z.pixels, b.z.pixels);
    EXPECT_EQ(a.ids, b.ids);
  }
}

// A context with a pool of one thread (a tool's --threads 1) draws the z-buffer's two
// halves one after the other on the caller's context, and builds topologies and covers on
// one thread: the same colors, depths, ids and kept meshes as the default budget, in every
// mode, with a cache (a path) and without.
TEST_F(RenderTest, APoolOfOneThreadGivesTheSameBytes) {
  std::vector<Component> cs = {analytic_component(testdata::view(0), 128, 96, DepthKind::kZ),
                               analytic_component(testdata::view(2), 128, 96, DepthKind::kRange)};
  const Camera displays[] = {*camera_from_look_at(testdata::view(1), 150, 100),
                             *camera_from_look_at(testdata::view(0), 96, 72)};
  for (RenderMode m : {RenderMode::kPoint, RenderMode::kLine, RenderMode::kTriangle}) {
    RenderSettings s;
    s.mode = m;
    s.aovs = {true, true, true, true};
    s.keep_meshes = true;
    RenderContext single({1, {}, gl::Backend::kAuto});
    for (int k = 0; k < 4; ++k) {
      auto one = render(single, items_of(cs), displays[k % 2], s);
      auto all = render(*ctx_, items_of(cs), displays[k % 2], s);
      ASSERT_TRUE(one && all);
      EXPECT_EQ(one->color.pixels, all->color.pixels) << int(m) << " " << k;
      EXPECT_EQ(one->z.pixels, all->z.pixels) << int(m) << " " << k;
      EXPECT_EQ(one->ids, all->ids) << int(m) << " " << k;
      ASSERT_EQ(one->meshes.size(), all->meshes.size());
      for (std::size_t i = 0; i < one->meshes.size(); ++i) {
        EXPECT_EQ(one->meshes[i].triangles, all->meshes[i].triangles) << int(m) << " " << k;
        EXPECT_EQ(one->meshes[i].points, all->meshes[i].points) << int(m) << " " << k;
      }
      if (m != RenderMode::kPoint) {
        EXPECT_GT(one->stats.triangles_drawn, 0u);
      }
    }
  }
}

// Exact depth ties: a component and its copy (another component number) drawn at the same
// place, without pruning, tie at every pixel both cover. One target (a pool of one thread)
// and two merged contexts resolve them alike, to the first item, for its triangles, seams and
// lone points alike: the same colors, depths and ids, in line and triangle mode.
TEST_F(RenderTest, ExactDepthTiesGoToTheFirstItemOnOneContextAndOnTwo) {
  const Component c = analytic_component(testdata::view(0), 128, 96, DepthKind::kZ);
  const std::vector<Component> cs = {c, c};
  const Camera display = *camera_from_look_at(testdata::view(1), 150, 100);
  for (RenderMode m : {RenderMode::kLine, RenderMode::kTriangle}) {
    RenderSettings s;
    s.mode = m;
    s.prune = false;
    s.aovs = {true, true, true, true};
    RenderContext single({1, {}, gl::Backend::kAuto});
    auto one = render(single, items_of(cs), display, s);
    auto two = render(*ctx_, items_of(cs), display, s);
    ASSERT_TRUE(one && two);
    EXPECT_EQ(one->color.pixels, two->color.pixels) << int(m);
    EXPECT_EQ(one->z.pixels, two->z.pixels) << int(m);
    EXPECT_EQ(one->ids, two->ids) << int(m);
    std::size_t covered = 0, first = 0;
    for (std::size_t p = 0; p < one->ids.size(); p += 4) {
      covered += one->ids[p] != ~0u;
      first += one->ids[p] == 0;
    }
    EXPECT_GT(covered, 5000u) << int(m);
    EXPECT_EQ(first, covered) << int(m);
  }
}

// A context's caches (a path's frames) change the work, not the bytes: displays of other sizes
// and positions, and renders that draw only some of the items (its GL objects for the others
// are dropped, then made again), give what a fresh context gives, in every mode and blend.
TEST_F(RenderTest, RendersWithACacheEqualRendersWithout) {
  std::vector<Component> cs = {analytic_component(testdata::view(0), 128, 96, DepthKind::kZ),
                               analytic_component(testdata::view(2), 128, 96, DepthKind::kRange)};
  const std::vector<DrawItem> all = items_of(cs), first = {all[0]};
  const Camera displays[] = {*camera_from_look_at(testdata::view(1), 150, 100),
                             *camera_from_look_at(testdata::view(0), 96, 72),
                             *camera_from_look_at(testdata::view(2), 150, 100)};
  for (RenderMode m : {RenderMode::kPoint, RenderMode::kLine, RenderMode::kTriangle}) {
    for (BlendMode blend : {BlendMode::kZBuffer, BlendMode::kWeighted}) {
      RenderSettings s;
      s.mode = m;
      s.blend = blend;
      s.aovs = {true, true, true, true};
      RenderContext kept;
      for (int k = 0; k < 6; ++k) {
        const std::vector<DrawItem>& items = k % 3 == 1 ? first : all;
        auto a = render(kept, items, displays[k % 3], s);
        RenderContext fresh;
        auto b = render(fresh, items, displays[k % 3], s);
        ASSERT_TRUE(a && b);
        EXPECT_EQ(a->color.pixels, b->color.pixels) << int(m) << " " << k;
        EXPECT_EQ(a->z.pixels, b->z.pixels) << int(m) << " " << k;
        EXPECT_EQ(a->ids, b->ids) << int(m) << " " << k;
      }
    }
  }
}

void expect_same_topology(const ItemTopology& a, const ItemTopology& b) {
  EXPECT_EQ(a.split, b.split);
  EXPECT_EQ(a.triangles_built, b.triangles_built);
  EXPECT_EQ(a.triangles_skin, b.triangles_skin);
  EXPECT_EQ(a.quads_merged, b.quads_merged);
  EXPECT_EQ(a.kept, b.kept);
  for (int p = 0; p < 2; ++p) {
    EXPECT_EQ(a.parts[p].vertices, b.parts[p].vertices) << p;
    EXPECT_EQ(a.parts[p].triangles, b.parts[p].triangles) << p;
    EXPECT_EQ(a.parts[p].blocks, b.parts[p].blocks) << p;
    EXPECT_EQ(a.parts[p].points, b.parts[p].points) << p;
    EXPECT_EQ(a.parts[p].first_seam, b.parts[p].first_seam) << p;
  }
}

// The cache folder's payloads (render/disk_cache.hpp) give back what was encoded; bytes cut
// short, with a byte more, with a triangle corner past the vertices, or of another reference
// (another size: a forged file with a valid header) are refused.
TEST(DiskCache, TopologiesAndCoversSurviveTheirEncoding) {
  const Component c = analytic_component(testdata::view(0), 128, 96, DepthKind::kZ);
  const std::vector<Component> cs = {c};
  const DrawItem item = items_of(cs)[0];
  const ItemTopology t = build_topology(item, kDefaultSkinThreshold, true, -1, testdata::pool());
  ASSERT_GT(t.parts[0].triangles.size() + t.parts[1].triangles.size(), 0u);
  ASSERT_GT(t.parts[0].first_seam, 0u);
  const std::string bytes = encode_topology(t);
  auto back = decode_topology(bytes, 128, 96);
  ASSERT_TRUE(back);
  expect_same_topology(t, *back);
  EXPECT_FALSE(decode_topology(std::string_view(bytes).substr(0, bytes.size() - 1), 128, 96));
  EXPECT_FALSE(decode_topology(bytes + '\0', 128, 96));
  for (auto [w, h] : {std::pair{64, 48}, {96, 128}, {128, 95}, {256, 96}})
    EXPECT_FALSE(decode_topology(bytes, w, h)) << w << "x" << h;
  ItemTopology bad = t;
  bad.parts[0].triangles[0] = std::uint32_t(bad.parts[0].vertices.size());
  EXPECT_FALSE(decode_topology(encode_topology(bad), 128, 96));
  bad = t;
  bad.parts[0].vertices.back() = std::uint32_t(t.kept.size());  // past the image
  EXPECT_FALSE(decode_topology(encode_topology(bad), 128, 96));
  bad = t;
  bad.parts[0].blocks[0][2] = 128;  // a block column past the image
  EXPECT_FALSE(decode_topology(encode_topology(bad), 128, 96));
  bad = t;
  bad.split = 97;
  EXPECT_FALSE(decode_topology(encode_topology(bad), 128, 96));
  PairCover cover;
  cover.triangles[0] = {1, 0, 0, 1};
  cover.triangles[1] = {0, 1};
  auto cover_back = decode_cover(encode_cover(cover));
  ASSERT_TRUE(cover_back);
  EXPECT_EQ(cover_back->triangles, cover.triangles);
  EXPECT_FALSE(decode_cover(encode_cover(cover).substr(1)));
}

// A forged cache file (a valid header and hash under B's key, A's payload: another size) is a
// miss: the renderer builds B's topology instead of indexing past B's pixels.
TEST(DiskCache, AnotherReferencesTopologyIsAMiss) {
  const std::vector<Component> cs = {analytic_component(testdata::view(0), 128, 96, DepthKind::kZ),
                                     analytic_component(testdata::view(1), 64, 48, DepthKind::kZ)};
  std::vector<DrawItem> items = items_of(cs);
  for (DrawItem& it : items) key_item(it);
  const std::filesystem::path dir =
      ::testing::TempDir() + "ibr_test_forged_cache." + std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  const CacheFolder folder(dir);
  const ItemTopology a =
      build_topology(items[0], kDefaultSkinThreshold, true, -1, testdata::pool());
  folder.store_topology(topology_key(items[1], kDefaultSkinThreshold, true, -1), a);
  MeshCache cache;
  const ItemTopology& b =
      cache.get(items[1], kDefaultSkinThreshold, true, -1, testdata::pool(), &folder);
  EXPECT_EQ(cache.loads(), 0u);
  expect_same_topology(b,
                       build_topology(items[1], kDefaultSkinThreshold, true, -1, testdata::pool()));
  std::filesystem::remove_all(dir);
}

// A folder kept across an upgrade misses: the keys hold the version of the code that made
// the values (the library's version and a hash of its meshing, pruning and warp sources).
TEST(DiskCache, AnotherCodeVersionMisses) {
  const std::vector<Component> cs = {analytic_component(testdata::view(0), 64, 48, DepthKind::kZ)};
  DrawItem item = items_of(cs)[0];
  key_item(item);
  const std::string_view now = cache_code_version();
  EXPECT_NE(now.find('+'), std::string_view::npos) << now;  // "<version>+<code hash>"
  const std::uint64_t k = topology_key(item, 0.98, true, -1);
  EXPECT_EQ(topology_key(item, 0.98, true, -1, now), k);
  EXPECT_NE(topology_key(item, 0.98, true, -1, "0.0.0+0000000000000000"), k);
  EXPECT_NE(cover_key(1, 2, "0.0.0+0000000000000000"), cover_key(1, 2));
  const std::filesystem::path dir =
      ::testing::TempDir() + "ibr_test_cache_version." + std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  const CacheFolder folder(dir);
  const ItemTopology t = build_topology(item, 0.98, true, -1, testdata::pool());
  folder.store_topology(topology_key(item, 0.98, true, -1, "0.0.0+0000000000000000"),
                        t);  // an old build's
  EXPECT_FALSE(folder.load_topology(k, 64, 48));
  folder.store_topology(k, t);
  EXPECT_TRUE(folder.load_topology(k, 64, 48));
  std::filesystem::remove_all(dir);
}

// A content key follows the content, not the addresses: a copy of the data and of the mask
// has the key; another mask, camera, threshold, merging or split has another.
TEST(DiskCache, KeysFollowWhatATopologyIsMadeFrom) {
  const std::vector<Component> cs = {analytic_component(testdata::view(0), 64, 48, DepthKind::kZ),
                                     analytic_component(testdata::view(0), 64, 48, DepthKind::kZ)};
  std::vector<DrawItem> items = items_of(cs);
  // The topology key of `it` keyed afresh from its bytes (key_item keys only what is unkeyed).
  auto key = [](DrawItem it, double threshold = 0.98, bool merge = true, int split = -1) {
    it.geometry_key = it.color_key = 0;
    key_item(it);
    return topology_key(it, threshold, merge, split);
  };
  const std::uint64_t k = key(items[0]);
  EXPECT_EQ(key(items[1]), k);  // the same content elsewhere
  std::vector<std::uint8_t> all(64 * 48, 1), some(64 * 48, 1), some_copy;
  some[100] = 0;
  some_copy = some;
  items[1].mask = &all;
  EXPECT_NE(key(items[1]), k);  // a mask, even one of every pixel
  items[0].mask = &some, items[1].mask = &some_copy;
  EXPECT_EQ(key(items[0]), key(items[1]));
  items[1].mask = &all;
  EXPECT_NE(key(items[0]), key(items[1]));
  EXPECT_NE(key(items[0], 0.9), key(items[0]));
  EXPECT_NE(key(items[0], 0.98, false), key(items[0]));
  EXPECT_NE(key(items[0], 0.98, true, 0), key(items[0]));
  ComponentInfo moved = *items[0].info;
  moved.camera.eyep.x += 1e-9;
  DrawItem elsewhere = items[0];
  elsewhere.info = &moved;
  EXPECT_NE(key(elsewhere), key(items[0]));
  // A component key from a scene's fingerprint stands for its bytes; the camera and the mask
  // still count.
  DrawItem a = items[0], b = items[0];
  a.geometry_key = a.color_key = b.geometry_key = b.color_key = 0;
  key_item(a, 7, true), key_item(b, 7, true);
  EXPECT_EQ(a.geometry_key, b.geometry_key);
  EXPECT_EQ(a.color_key, b.color_key);
  DrawItem c = elsewhere;
  c.geometry_key = c.color_key = 0;
  key_item(c, 7, true);
  EXPECT_NE(c.geometry_key, a.geometry_key);
  DrawItem painted = items[0];
  painted.geometry_key = painted.color_key = 0;
  key_item(painted, 7, false);  // colors changed since loading: keyed by their bytes
  EXPECT_NE(painted.color_key, a.color_key);
  EXPECT_NE(cover_key(1, 2), cover_key(2, 1));
}

// A cache folder changes the time, not the bytes: a render in a fresh context stores the
// items' topologies and covers there; the next (another process, as far as it knows) reads
// them and gives the bytes a render without the folder gives. Files whose payload was changed
// are misses (and written again); another skin threshold is another key.
TEST_F(RenderTest, ACacheFolderChangesTheTimeNotTheBytes) {
  namespace fs = std::filesystem;
  const fs::path dir = ::testing::TempDir() + "ibr_test_disk_cache." + std::to_string(::getpid());
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::vector<Component> cs = {analytic_component(testdata::view(0), 128, 96, DepthKind::kZ),
                               analytic_component(testdata::view(2), 128, 96, DepthKind::kRange)};
  const Camera d = *camera_from_look_at(testdata::view(1), 150, 100);
  RenderSettings s;
  s.aovs = {true, true, true, true};
  auto plain = render(*ctx_, items_of(cs), d, s);
  ASSERT_TRUE(plain);
  ASSERT_GT(plain->stats.triangles_pruned, 0u);  // so covers are stored too
  EXPECT_EQ(plain->stats.cache_loads, 0u);
  auto expect_plain = [&](const RenderResult& r, const char* what) {
    EXPECT_EQ(r.color.pixels, plain->color.pixels) << what;
    EXPECT_EQ(r.z.pixels, plain->z.pixels) << what;
    EXPECT_EQ(r.ids, plain->ids) << what;
  };
  auto files = [&](const char* kind) {
    int n = 0;
    for (const auto& e : fs::directory_iterator(dir))
      n += e.path().filename().string().rfind(kind, 0) == 0;
    return n;
  };
  {
    RenderContext fresh({0, dir, gl::Backend::kAuto});
    auto first = render(fresh, items_of(cs), d, s);
    ASSERT_TRUE(first);
    EXPECT_EQ(first->stats.cache_loads, 0u);
    expect_plain(*first, "first");
  }
  EXPECT_EQ(files("topology-"), 2);
  EXPECT_GE(files("cover-"), 1);
  {
    RenderContext fresh({0, dir, gl::Backend::kAuto});
    auto second = render(fresh, items_of(cs), d, s);
    ASSERT_TRUE(second);
    EXPECT_EQ(second->stats.cache_loads, std::uint64_t(2 + files("cover-")));
    expect_plain(*second, "second");
  }
  for (const auto& e : fs::directory_iterator(dir)) {  // the last payload byte changed
    std::fstream f(e.path(), std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(-1, std::ios::end);
    const char last = char(f.get());
    f.seekp(-1, std::ios::end);
    f.put(char(last ^ 0x5a));
  }
  {
    RenderContext fresh({0, dir, gl::Backend::kAuto});
    auto changed = render(fresh, items_of(cs), d, s);
    ASSERT_TRUE(changed);
    EXPECT_EQ(changed->stats.cache_loads, 0u);
    expect_plain(*changed, "changed files");
  }
  {
    RenderContext fresh({0, dir, gl::Backend::kAuto});
    auto again = render(fresh, items_of(cs), d, s);
    ASSERT_TRUE(again);
    EXPECT_GT(again->stats.cache_loads, 0u);  // written again
    RenderSettings other = s;
    other.skin_threshold = 0.9;
    RenderContext fresh2({0, dir, gl::Backend::kAuto});
    auto t = render(fresh2, items_of(cs), d, other);
    ASSERT_TRUE(t);
    EXPECT_EQ(t->stats.cache_loads, 0u);
  }
  fs::remove_all(dir);
}

// Claims (render/disk_cache.hpp): a topology another process has claimed is not built again
// but waited for and read from the folder (the value stored here carries a marker in its
// counts, so the render shows which it drew); one whose claimer ends without storing it is
// built by the waiter, the bytes those of a render without the folder. No lock file stays.
TEST_F(RenderTest, ATopologyAnotherProcessClaimedIsWaitedForThenRead) {
  namespace fs = std::filesystem;
  if (!std::ifstream("/proc/locks")) GTEST_SKIP() << "skipped: needs /proc/locks (Linux)";
  const fs::path dir = ::testing::TempDir() + "ibr_test_claims." + std::to_string(::getpid());
  fs::remove_all(dir);
  std::vector<Component> cs = {analytic_component(testdata::view(0), 128, 96, DepthKind::kZ),
                               analytic_component(testdata::view(2), 128, 96, DepthKind::kRange)};
  const Camera d = *camera_from_look_at(testdata::view(1), 150, 100);
  RenderSettings s;
  auto plain = render(*ctx_, items_of(cs), d, s);
  ASSERT_TRUE(plain);
  std::vector<DrawItem> items = items_of(cs);
  for (DrawItem& it : items) key_item(it);
  const CacheFolder folder(dir);
  const std::uint64_t key = topology_key(items[0], s.skin_threshold, true, -1);
  // A process waits on this claim: /proc/locks lists a blocked flock ("->") on the claim's own
  // lock file, by its inode ("MAJ:MIN:INODE"), so another process's locks never count.
  char name[48];
  std::snprintf(name, sizeof name, "topology-%016llx.bin.lock",
                static_cast<unsigned long long>(key));
  auto someone_waits = [&] {
    struct stat st {};
    if (::stat((dir / name).c_str(), &st) != 0) return false;
    const std::string inode = ":" + std::to_string(st.st_ino) + " ";
    for (int tries = 0; tries < 4000; ++tries) {
      std::ifstream f("/proc/locks");
      std::string line;
      while (std::getline(f, line)) {
        if (line.find("->") != std::string::npos && line.find("FLOCK") != std::string::npos &&
            line.find(inode) != std::string::npos)
          return true;
      }
      ::usleep(2000);
    }
    return false;
  };
  for (const bool stores : {true, false}) {
    fs::remove_all(dir);
    std::optional<CacheClaim> held = folder.try_claim(CacheKind::kTopology, key);
    ASSERT_TRUE(held);
    EXPECT_FALSE(folder.try_claim(CacheKind::kTopology, key)) << "held: not granted again";
    ItemTopology marked = build_topology(items[0], s.skin_threshold, true, -1, testdata::pool());
    marked.triangles_built += 1000000;
    bool waited = false;
    std::thread claimer([&] {
      waited = someone_waits();
      if (stores) folder.store_topology(key, marked);
      held.reset();  // released: the waiter goes on
    });
    RenderContext fresh({0, dir, gl::Backend::kAuto});
    auto r = render(fresh, items, d, s);
    claimer.join();
    ASSERT_TRUE(r);
    EXPECT_TRUE(waited) << stores;
    EXPECT_EQ(r->color.pixels, plain->color.pixels) << stores;
    EXPECT_EQ(r->stats.triangles_built, plain->stats.triangles_built + (stores ? 1000000 : 0))
        << stores;
    EXPECT_EQ(r->stats.cache_loads, stores ? 1u : 0u);
    for (const auto& e : fs::directory_iterator(dir))
      EXPECT_NE(e.path().extension(), ".lock") << e.path();
  }
  fs::remove_all(dir);
}

// Pruning (render/prune.hpp): the reference nearer the display draws whole and the other
// leaves out what it covers. Every pixel keeps its surface (the same coverage, depths within
// the tolerance) while fewer triangles are drawn; colors stay within sampling differences.
TEST_F(RenderTest, PruningDrawsEachSurfaceOnceAndKeepsEveryPixel) {
  std::vector<Component> cs = {analytic_component(testdata::view(0), 200, 150, DepthKind::kZ),
                               analytic_component(testdata::view(2), 200, 150, DepthKind::kRange)};
  for (int size : {120, 200, 320}) {
    const Camera d = *camera_from_look_at(testdata::view(1), size, size * 3 / 4);
    RenderSettings s;
    s.aovs.z = true;
    RenderResult pruned = run(cs, d, s);
    s.prune = false;
    RenderResult whole = run(cs, d, s);
    EXPECT_GT(pruned.stats.triangles_pruned, whole.stats.triangles_drawn / 4) << size;
    EXPECT_EQ(whole.stats.triangles_pruned, 0u);
    EXPECT_LT(pruned.stats.triangles_drawn * 10, whole.stats.triangles_drawn * 8) << size;
    std::size_t covered = 0, coverage_differs = 0, far = 0;
    for (std::size_t p = 0; p < pruned.z.pixels.size(); ++p) {
      const float za = pruned.z.pixels[p], zb = whole.z.pixels[p];
      coverage_differs +=
          (pruned.color.pixels[4 * p + 3] > 0) != (whole.color.pixels[4 * p + 3] > 0);
      if (!(za > 0 && zb > 0)) continue;
      ++covered;
      far += std::abs(za - zb) > 1e-3f * zb;
    }
    EXPECT_GT(covered, std::size_t(size * size / 2)) << size;
    EXPECT_EQ(coverage_differs, 0u) << size;
    EXPECT_EQ(far, 0u) << size;
    EXPECT_GE(psnr(pruned.color, whole.color, whole.z), 35.0) << size;
  }
}

// A reference whose surfaces are not where the nearer one's are (the scene moved by 5 cm up
// and back for it: the ground, the wall and the spheres all move) is not pruned at all; nor is
// one drawn at another transform.
TEST_F(RenderTest, PruningLeavesWhatTheNearestReferenceDoesNotShow) {
  std::vector<Component> cs = {
      analytic_component(testdata::view(0), 160, 120, DepthKind::kZ),
      analytic_component(testdata::view(2), 160, 120, DepthKind::kZ, {0.0, 0.05, -0.05})};
  const Camera d = *camera_from_look_at(testdata::view(0), 160, 120);
  RenderSettings s;
  RenderResult r = run(cs, d, s);
  EXPECT_EQ(r.stats.triangles_pruned, 0u);
  std::vector<Component> same = {analytic_component(testdata::view(0), 160, 120, DepthKind::kZ),
                                 analytic_component(testdata::view(2), 160, 120, DepthKind::kZ)};
  std::vector<DrawItem> items = items_of(same);
  auto moved = render(*ctx_, items, d, s);
  items[1].world_from_object = glm::translate(glm::dmat4(1.0), glm::dvec3(0.0, 1e-9, 0.0));
  auto apart = render(*ctx_, items, d, s);
  ASSERT_TRUE(moved && apart);
  EXPECT_GT(moved->stats.triangles_pruned, 0u);
  EXPECT_EQ(apart->stats.triangles_pruned, 0u);
}

// A reference covers most of a copy of itself (the same pixels at another address), all but
// what lies at its mesh borders; and references rank by the distance from their eye to the
// display's (ties: the first).
TEST_F(RenderTest, PairCoversAndRanks) {
  std::vector<Component> cs = {analytic_component(testdata::view(0), 128, 96, DepthKind::kZ),
                               analytic_component(testdata::view(2), 128, 96, DepthKind::kRange)};
  cs.push_back(cs[0]);
  std::vector<DrawItem> items = items_of(cs);
  for (DrawItem& it : items) key_item(it);
  // Topologies as MeshCache makes them: with their content keys (the covers' keys).
  auto topology = [&](std::size_t k) {
    ItemTopology t = build_topology(items[k], kDefaultSkinThreshold, true, -1, testdata::pool());
    t.content_key = topology_key(items[k], kDefaultSkinThreshold, true, -1);
    return t;
  };
  const ItemTopology ta = topology(0), tc = topology(2);
  const PairCover self = pair_cover(items[0], inner_quads(ta, 128, 96), items[2], tc);
  std::size_t covered = 0, total = 0;
  for (int p = 0; p < 2; ++p) {
    total += self.triangles[p].size();
    for (std::uint8_t c : self.triangles[p]) covered += c != 0;
  }
  EXPECT_GT(covered * 2, total);
  EXPECT_LT(covered, total);  // the quads and blocks at the mesh's border stay
  EXPECT_EQ(prune_order(items, cs[1].info.camera), (std::vector<int>{1, 0, 2}));
  EXPECT_EQ(prune_order(items, cs[0].info.camera), (std::vector<int>{0, 2, 1}));

  // The cache's survivors: the triangles no cover covers, kept while asked for, made again
  // once a cover they were keyed by is dropped.
  PruneCache cache;
  const PairCover* by_a = &cache.get(items[0], ta, items[2], tc, nullptr);
  for (int p = 0; p < 2; ++p) {
    const std::vector<std::uint32_t>& left = cache.survivors(tc, p, {by_a});
    EXPECT_EQ(left.size(),
              std::size_t(std::count(self.triangles[p].begin(), self.triangles[p].end(), 0)));
    for (std::uint32_t q : left) EXPECT_EQ(self.triangles[p][q], 0) << q;
    EXPECT_EQ(&cache.survivors(tc, p, {by_a}), &left);
    EXPECT_EQ(cache.survivors(tc, p, {}).size(), tc.parts[p].triangles.size() / 3);
  }
  cache.drop_unused();  // all were asked for: all stay
  EXPECT_EQ(&cache.get(items[0], ta, items[2], tc, nullptr), by_a);
  EXPECT_EQ(cache.survivors(tc, 0, {by_a}).size(),
            std::size_t(std::count(self.triangles[0].begin(), self.triangles[0].end(), 0)));
  cache.drop_unused();
  cache.drop_unused();  // not asked for since the last call: the cover goes, its survivors too
  const ItemTopology tb = topology(1);
  const PairCover* by_b = &cache.get(items[1], tb, items[2], tc, nullptr);
  const PairCover direct = pair_cover(items[1], inner_quads(tb, 128, 96), items[2], tc);
  EXPECT_EQ(cache.survivors(tc, 0, {by_b}).size(),
            std::size_t(std::count(direct.triangles[0].begin(), direct.triangles[0].end(), 0)));
}

TEST_F(RenderTest, ItemsSharingATopologyDrawAtTheirOwnTransforms) {
  std::vector<Component> cs = {analytic_component(testdata::view(0), 96, 72, DepthKind::kZ)};
  const Camera display = *camera_from_look_at(testdata::view(0), 192, 72);
  DrawItem a = items_of(cs)[0], b = a;
  // The display is twice as wide; b is moved right along the display's image rows by the
  // width of the reference's view at the scene's depth, so the two hardly overlap.
  const glm::dvec3 right = glm::normalize(cs[0].info.camera.P[0]);
  b.world_from_object = glm::translate(glm::dmat4(1.0), right * 2.0);
  for (RenderMode m : {RenderMode::kLine, RenderMode::kTriangle}) {
    RenderSettings s;
    s.mode = m;
    auto both = render(*ctx_, {a, b}, display, s);
    auto only_a = render(*ctx_, {a}, display, s);
    auto only_b = render(*ctx_, {b}, display, s);
    ASSERT_TRUE(both && only_a && only_b);
    std::size_t from_a = 0, from_b = 0, mismatched = 0;
    for (std::size_t p = 0; p < both->color.pixels.size() / 4; ++p) {
      const float wa = only_a->color.pixels[4 * p + 3], wb = only_b->color.pixels[4 * p + 3];
      if ((wa > 0) == (wb > 0)) continue;  // neither, or where the two overlap
      const Image& one = wa > 0 ? only_a->color : only_b->color;
      (wa > 0 ? from_a : from_b) += 1;
      for (int c = 0; c < 4; ++c)
        mismatched += both->color.pixels[4 * p + c] != one.pixels[4 * p + c];
    }
    EXPECT_GT(from_a, 1000u) << int(m);
    EXPECT_GT(from_b, 1000u) << int(m);
    EXPECT_EQ(mismatched, 0u) << int(m);
  }
}

// Culling the triangles that contain no pixel center, and the points off the display, changes
// no pixel, only the work.
TEST_F(RenderTest, CullingEmptyTrianglesChangesNoPixel) {
  std::vector<Component> cs = {analytic_component(testdata::view(0), 200, 150, DepthKind::kZ),
                               analytic_component(testdata::view(2), 200, 150, DepthKind::kRange)};
  for (int size : {120, 200, 320}) {  // display coarser than, equal to and finer than the refs
    Camera d = *camera_from_look_at(testdata::view(1), size, size * 3 / 4);
    RenderSettings s;
    s.aovs = {true, true, true, false};
    RenderResult culled = run(cs, d, s);
    RenderResult all = run(cs, d, s, {.cull_empty = false});
    EXPECT_EQ(culled.color.pixels, all.color.pixels) << size;
    EXPECT_EQ(culled.z.pixels, all.z.pixels) << size;
    EXPECT_GT(culled.stats.triangles_culled, all.stats.triangles_culled) << size;
    EXPECT_LE(culled.stats.points_drawn, all.stats.points_drawn) << size;
  }
}

// Lone points (pixels in no kept quad) are drawn on the CPU after the triangles in z-buffer
// renders (render.cpp): in a self-view each lands on its own pixel with its color, z and ids,
// hidden by a nearer item's triangles and in front of a farther item's.
TEST_F(RenderTest, LonePointsLandOnTheirPixelsInZBufferOrder) {
  constexpr int w = 96, h = 72;
  std::vector<Component> cs = {analytic_component(testdata::view(0), w, h, DepthKind::kZ)};
  cs.push_back(cs[0]);
  std::vector<std::uint8_t> sparse(w * h, 0), left(w * h, 0);
  for (int j = 0; j < h; ++j) {
    for (int i = 0; i < w; ++i) {
      sparse[j * w + i] = i % 2 == 0 && j % 2 == 0;  // isolated: no quad has four on pixels
      left[j * w + i] = i < w / 2;
    }
  }
  for (float& c : cs[1].data.color.pixels) c = 0.25f;
  for (float nearer : {2.f, 0.5f}) {  // the second item's disparity factor: nearer, farther
    cs[1].data.disparity = cs[0].data.disparity;
    for (float& d : cs[1].data.disparity.pixels) d *= nearer;
    std::vector<DrawItem> items = items_of(cs);
    items[0].mask = &sparse;
    items[1].mask = &left;
    RenderSettings s;
    s.aovs = {true, true, true, false};
    auto r = render(*ctx_, items, cs[0].info.camera, s);
    ASSERT_TRUE(r) << r.error().message;
    std::size_t points = 0;
    for (int j = 0; j < h; j += 2) {
      for (int i = 0; i < w; i += 2) {
        const float disparity = cs[0].data.disparity.at(i, j);
        if (!(disparity > 0) || (i >= w / 2 - 2 && i <= w / 2)) continue;  // skip the seam
        const std::size_t p = std::size_t(j) * w + i;
        const bool hidden = nearer > 1 && i < w / 2;
        ASSERT_EQ(r->ids[4 * p], hidden ? 1u : 0u) << i << "," << j << " x" << nearer;
        if (hidden) continue;
        for (int c = 0; c < 3; ++c) ASSERT_EQ(r->color.at(i, j, c), cs[0].data.color.at(i, j, c));
        ASSERT_EQ(r->color.at(i, j, 3), 1.f);
        ASSERT_NEAR(r->z.at(i, j), 1.f / disparity, 1e-5f / disparity) << i << "," << j;
        ASSERT_EQ(r->ids[4 * p + 1], std::uint32_t(p));
        ASSERT_EQ(r->ids[4 * p + 3], ~0u);  // a point, not a triangle
        ++points;
      }
    }
    EXPECT_GT(points, std::size_t(nearer > 1 ? 300 : 700)) << nearer;
    // Between the points of the right half: holes; of the left half: the second item.
    EXPECT_EQ(r->color.at(w - 5, h / 2 + 1, 3), 0.f);
    EXPECT_EQ(r->ids[4 * (std::size_t(h / 2 + 1) * w + 5)], 1u);
  }
}

// Planar quads merged into blocks (render/mesh.hpp) change the rasterizer's work, not the
// image: from a display coarser than, equal to and finer than the references, the same pixels
// are covered (no crack at a T-junction or along a fan) and the image is as close to the
// ground truth (where the two references tie in depth on a wall, merged and unmerged depths
// round differently, so either reference may win a pixel), with several times fewer
// triangles (the analytic room is walls, a floor and a sphere).
TEST_F(RenderTest, MergingPlanarQuadsDrawsFewerTrianglesForTheSameImage) {
  std::vector<Component> cs = {analytic_component(testdata::view(0), 200, 150, DepthKind::kZ),
                               analytic_component(testdata::view(2), 200, 150, DepthKind::kRange)};
  for (int size : {120, 200, 320}) {
    Camera d = *camera_from_look_at(testdata::view(1), size, size * 3 / 4);
    const testdata::Rendered truth = testdata::render(d, DepthKind::kZ, {}, 1.0);
    RenderSettings s;
    s.aovs.z = true;
    RenderResult merged = run(cs, d, s);
    RenderResult quads = run(cs, d, s, {.merge_planar = false});
    std::size_t coverage = 0;
    for (std::size_t p = 0; p < merged.z.pixels.size(); ++p) {
      coverage += merged.color.pixels[4 * p + 3] != quads.color.pixels[4 * p + 3];
    }
    EXPECT_EQ(coverage, 0u) << size;
    EXPECT_GE(psnr(merged.color, truth.color, merged.z),
              psnr(quads.color, truth.color, quads.z) - 0.5)
        << size;
    EXPECT_LT(merged.stats.triangles_drawn * 2, quads.stats.triangles_drawn) << size;
    EXPECT_EQ(merged.stats.triangles_built, quads.stats.triangles_built) << size;
    EXPECT_GT(merged.stats.quads_merged, merged.stats.triangles_built / 4) << size;
    EXPECT_EQ(quads.stats.quads_merged, 0u) << size;
  }
}

// The topology's two parts (render()'s two contexts): split at the tile-row boundary that
// balances their primitives, they hold the one-part topology's triangles and points, each once.
TEST_F(RenderTest, TopologySplitBalancesThePartsAndKeepsEveryPrimitive) {
  Component c = analytic_component(testdata::view(0), 300, 260, DepthKind::kZ);
  DrawItem it;
  it.info = &c.info;
  it.data = &c.data;
  for (bool merge : {false, true}) {
    const ItemTopology one =
        build_topology(it, kDefaultSkinThreshold, merge, 260, testdata::pool());
    const ItemTopology two = build_topology(it, kDefaultSkinThreshold, merge, -1, testdata::pool());
    EXPECT_EQ(two.split % kMaxBlock, 0);
    EXPECT_GT(two.split, 0);
    EXPECT_LT(two.split, 260);
    auto primitives = [](const ItemTopology::Part& p) {
      std::vector<std::array<std::uint32_t, 3>> out;
      for (std::size_t k = 0; k < p.triangles.size(); k += 3) {
        out.push_back({p.vertices[p.triangles[k]], p.vertices[p.triangles[k + 1]],
                       p.vertices[p.triangles[k + 2]]});
      }
      for (std::uint32_t v : p.points) out.push_back({p.vertices[v], p.vertices[v], p.vertices[v]});
      return out;
    };
    auto whole = primitives(one.parts[0]), a = primitives(two.parts[0]),
         b = primitives(two.parts[1]);
    EXPECT_TRUE(one.parts[1].triangles.empty() && one.parts[1].points.empty());
    const double na = double(a.size()), nb = double(b.size());
    EXPECT_LT(std::abs(na - nb), 0.5 * (na + nb)) << merge;
    a.insert(a.end(), b.begin(), b.end());
    std::sort(a.begin(), a.end());
    std::sort(whole.begin(), whole.end());
    EXPECT_EQ(a, whole) << merge;
  }
}

// A merged block is its two corner triangles and, along edges that finer neighbours' corners
// split, seams: triangles of no area in reference pixels (they only fill the rounding
// slivers), after every other triangle of the part (Part::first_seam), so render() draws them
// apart. So llvmpipe shades a block's pixels in whole 4x4 groups, not along long thin
// wedges. The areas of all triangles sum to the kept quads, each once.
TEST_F(RenderTest, MergedBlocksAreTwoTrianglesAndZeroAreaSeams) {
  Component c = analytic_component(testdata::view(0), 300, 260, DepthKind::kZ);
  DrawItem it;
  it.info = &c.info;
  it.data = &c.data;
  const ItemTopology topo = build_topology(it, kDefaultSkinThreshold, true, 260, testdata::pool());
  const ItemTopology::Part& p = topo.parts[0];
  const int w = c.info.camera.width;
  std::size_t big = 0, seams = 0;
  std::set<std::array<std::uint16_t, 4>> wide_blocks;
  double area = 0;
  for (std::size_t t = 0; t < p.blocks.size(); ++t) {
    auto xy = [&](int k) {
      const std::uint32_t px = p.vertices[p.triangles[3 * t + k]];
      return std::array<double, 2>{double(px % unsigned(w)), double(px / unsigned(w))};
    };
    const auto a = xy(0), b = xy(1), q = xy(2);
    const double at = std::abs((b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0])) / 2;
    area += at;
    const std::array<std::uint16_t, 4>& bl = p.blocks[t];
    const int s = bl[2] - bl[0];
    if (t >= p.first_seam) {
      EXPECT_EQ(at, 0.0) << t;
      EXPECT_GT(s, 1) << t;
      // The ends first and last: the middle corner lies between them.
      EXPECT_LT(std::abs(b[0] - a[0]) + std::abs(b[1] - a[1]),
                std::abs(q[0] - a[0]) + std::abs(q[1] - a[1]))
          << t;
      ++seams;
    } else if (s == 1) {
      EXPECT_EQ(at, 0.5) << t;
    } else {
      EXPECT_EQ(at, 0.5 * s * s) << t;
      wide_blocks.insert(bl);
      ++big;
    }
  }
  EXPECT_GT(wide_blocks.size(), 20u);
  EXPECT_EQ(big, 2 * wide_blocks.size());
  EXPECT_GT(seams, wide_blocks.size());  // the walls' blocks meet finer quads at the sphere
  EXPECT_EQ(area, double(std::count_if(topo.kept.begin(), topo.kept.end(),
                                       [](std::uint8_t k) { return k != 0; })));
}

// Seams cover a display pixel center now and then (where their neighbours' edges leave a
// sliver); they take depth and colors from their block's plane (shaders.hpp, SEAM), as a
// rasterizer's plane through three nearly collinear corners did not (it put fragments on the
// near plane). One reference, so nothing ties in depth: over 32 displays a sub-pixel step
// apart, the same coverage as the unmerged mesh, and where its pixel is a triangle's (a lone
// point has its own pixel's depth, not its surface's at the pixel center), its depth within
// 0.1%; no depth under half the least unmerged one.
TEST_F(RenderTest, SeamsKeepTheDepthOfTheirSurface) {
  std::vector<Component> cs = {analytic_component(testdata::view(0), 300, 260, DepthKind::kZ)};
  const Camera base = *camera_from_look_at(testdata::view(1), 200, 150);
  std::size_t off = 0, coverage = 0, seams = 0, compared = 0;
  for (int k = 0; k < 32; ++k) {
    Camera d = base;
    d.P[2] += (k % 8) / 8.0 * d.P[0] + (k / 8) / 4.0 * d.P[1];
    RenderSettings s;
    s.aovs.z = true;
    RenderResult merged = run(cs, d, s);
    s.aovs.source = true;
    RenderResult quads = run(cs, d, s, {.merge_planar = false});
    seams += merged.stats.seams_drawn;
    float zmin = 1e30f;
    for (float z : quads.z.pixels) zmin = z > 0 ? std::min(zmin, z) : zmin;
    for (std::size_t p = 0; p < merged.z.pixels.size(); ++p) {
      const float a = merged.z.pixels[p], b = quads.z.pixels[p];
      coverage += (a > 0) != (b > 0);
      off += a > 0 && a < 0.5f * zmin;
      if (!(a > 0 && b > 0) || quads.ids[4 * p + 3] == ~0u) continue;
      ++compared;
      off += !(std::abs(a - b) <= 1e-3f * b);
    }
  }
  EXPECT_GT(seams, 32u * 20);
  EXPECT_GT(compared, 32u * 20000);
  EXPECT_EQ(coverage, 0u);
  EXPECT_EQ(off, 0u);
}

// The reference colors are a GL texture in line and triangle modes: a reference wider than
// the driver's largest texture is refused, naming it, not drawn wrong; point mode draws it.
TEST_F(RenderTest, AReferenceWiderThanTheLargestTextureIsRefusedInTriangleMode) {
  std::vector<Component> cs = {analytic_component(testdata::view(0), 16385, 2, DepthKind::kZ)};
  cs[0].info.name = "wide";
  Camera d = *camera_from_look_at(testdata::view(0), 64, 48);
  RenderSettings s;
  auto r = render(*ctx_, items_of(cs), d, s);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("wide is 16385x2"), std::string::npos) << r.error().message;
  s.mode = RenderMode::kPoint;
  EXPECT_TRUE(render(*ctx_, items_of(cs), d, s));
}

TEST_F(RenderTest, SkinTestDropsQuadsAcrossDepthJumps) {
  // The sphere's silhouette against the far wall makes quads that run along the rays.
  Component c = analytic_component(testdata::view(0), 160, 120, DepthKind::kZ);
  DrawItem it;
  it.info = &c.info;
  it.data = &c.data;
  RenderStats keep, drop;
  ItemMesh all = build_mesh(it, 1.0, keep);
  ItemMesh some = build_mesh(it, kDefaultSkinThreshold, drop);
  EXPECT_EQ(keep.triangles_skin, 0u);
  EXPECT_GT(drop.triangles_skin, 200u);
  EXPECT_EQ(all.triangles.size() / 3, some.triangles.size() / 3 + drop.triangles_skin);
  // Pixels the skin test leaves in no triangle are drawn as points instead.
  EXPECT_GT(some.points.size(), all.points.size());
  // Smooth surfaces keep almost every quad.
  EXPECT_LT(drop.triangles_skin, drop.triangles_built / 10);
}

// Captured depth: noise of 1% of z. Quads across the sphere's silhouette (corners' exact
// depths 10% apart or more) are skins with the noise declared (DepthUncertainty) as on exact
// depth (within 1% of them); of the smooth quads (within 0.5%), the plain test drops many, the
// declared one almost none. Exact depth with an all-zero model drops exactly what it dropped.
TEST_F(RenderTest, SkinTestTakesDeclaredDepthNoiseOffItsEdges) {
  const int w = 160, h = 120;
  Component c = analytic_component(testdata::view(0), w, h, DepthKind::kZ);
  Component noisy = c;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n01;
  for (float& d : noisy.data.disparity.pixels) {
    if (d > 0) d = float(d / (1.0 + 0.01 * n01(rng)));  // z (1 + 0.01 N)
  }
  DrawItem it;
  it.info = &noisy.info;
  it.data = &noisy.data;
  const ItemTopology plain = build_topology(it, kDefaultSkinThreshold, false, h, testdata::pool());
  noisy.info.uncertainty.b = 0.01;
  const ItemTopology declared =
      build_topology(it, kDefaultSkinThreshold, false, h, testdata::pool());
  DrawItem e = it;
  e.info = &c.info;
  e.data = &c.data;
  const ItemTopology exact = build_topology(e, kDefaultSkinThreshold, false, h, testdata::pool());
  std::size_t jumps = 0, jump_skins = 0, exact_jump_skins = 0, smooth = 0, plain_drops = 0,
              declared_drops = 0;
  const auto& d = c.data.disparity.pixels;
  for (int j = 0; j + 1 < h; ++j) {
    for (int i = 0; i + 1 < w; ++i) {
      const std::size_t p = std::size_t(j) * w + i;
      const float q[4] = {d[p], d[p + 1], d[p + w], d[p + w + 1]};
      if (*std::min_element(q, q + 4) <= 0) continue;
      const double span = *std::max_element(q, q + 4) / *std::min_element(q, q + 4) - 1;
      if (span > 0.1) {
        ++jumps;
        jump_skins += !declared.kept[p];
        exact_jump_skins += !exact.kept[p];
      } else if (span < 0.005) {
        ++smooth;
        plain_drops += !plain.kept[p];
        declared_drops += !declared.kept[p];
      }
    }
  }
  ASSERT_GT(jumps, 100u);
  EXPECT_GE(jump_skins + jumps / 100, exact_jump_skins) << "a real depth jump kept";
  EXPECT_GT(exact_jump_skins, jumps * 9 / 10);
  EXPECT_GT(plain_drops, smooth / 200) << "the plain test, on noise";
  EXPECT_LT(declared_drops, smooth / 2000 + 1) << "noise taken for edges";
  // A model of zeros is exact depth: the same mesh, bit for bit.
  RenderStats before, after;
  const ItemMesh exact_mesh = build_mesh(e, kDefaultSkinThreshold, before);
  c.info.uncertainty = DepthUncertainty{};
  const ItemMesh same = build_mesh(e, kDefaultSkinThreshold, after);
  EXPECT_EQ(same.triangles, exact_mesh.triangles);
  EXPECT_EQ(after.triangles_skin, before.triangles_skin);
}

// docs/design.md §8: the scene 1e5 units from the origin and/or in millimetres renders the same
// image. One reference: same coverage, PSNR >= 60 dB (float rounding of the interpolation
// only). Two overlapping references: where both see a surface the z-test between them may
// go either way (their samples of the same surface tie within float precision), so: same
// coverage, >= 95% of pixels within 2/255 with the z-buffer, all of them with --blend
// weighted (which blends the tied samples instead of picking one).
TEST_F(RenderTest, OffsetAndMillimetreScenesRenderTheSame) {
  BlendMode blend = BlendMode::kZBuffer;
  auto image = [&](const glm::dvec3& offset, double scale, int refs) {
    std::vector<Component> cs = {analytic_component(testdata::view(0, offset, scale), 160, 120,
                                                    DepthKind::kZ, offset, scale)};
    if (refs == 2) {
      cs.push_back(analytic_component(testdata::view(3, offset, scale), 160, 120, DepthKind::kRange,
                                      offset, scale));
    }
    Camera d = *camera_from_look_at(testdata::view(1, offset, scale), 160, 120);
    RenderSettings s;
    s.blend = blend;
    return run(cs, d, s).color;
  };
  for (int refs : {1, 2, 3}) {
    if (refs == 3) blend = BlendMode::kWeighted, refs = 2;
    Image base = image({0, 0, 0}, 1.0, refs);
    for (auto [offset, scale] :
         {std::pair{glm::dvec3(1e5, 1e5, -1e5), 1.0}, std::pair{glm::dvec3(0.0), 1000.0},
          std::pair{glm::dvec3(1e5, -1e5, 1e5), 1000.0}}) {
      Image other = image(offset, scale, refs);
      std::size_t alpha_differs = 0, close = 0, covered_n = 0;
      Image covered(base.width, base.height, 1);
      for (int j = 0; j < base.height; ++j) {
        for (int i = 0; i < base.width; ++i) {
          alpha_differs += base.at(i, j, 3) != other.at(i, j, 3);
          covered.at(i, j) = base.at(i, j, 3);
          if (base.at(i, j, 3) == 0) continue;
          ++covered_n;
          float worst = 0;
          for (int c = 0; c < 3; ++c) {
            worst = std::max(worst, std::abs(linear_to_srgb(base.at(i, j, c)) -
                                             linear_to_srgb(other.at(i, j, c))));
          }
          close += worst <= 2.f / 255;
        }
      }
      EXPECT_EQ(alpha_differs, 0u) << refs << " refs, offset " << offset.x << " scale " << scale;
      if (refs == 1) {
        EXPECT_GE(psnr(base, other, covered), 60.0) << "offset " << offset.x << " scale " << scale;
      } else {
        // Measured: z-buffer 96.6% (the mm scene flips ties), weighted blend 100%.
        std::size_t need = blend == BlendMode::kWeighted ? covered_n : covered_n * 95 / 100;
        EXPECT_GE(close, need) << "blend " << int(blend) << " offset " << offset.x << " scale "
                               << scale;
      }
    }
  }
}

// Two planes 0.1% apart in depth, at 1e-3 and at 1e4 units, in one view: the nearer plane
// wins everywhere (reversed float z keeps its relative precision over the whole range).
TEST_F(RenderTest, DepthRangeWithoutZFighting) {
  const int w = 64, h = 32;
  Camera cam = *camera_from_look_at({{0, 0, 0}, {0, 0, -1}, {0, 1, 0}, 60.0}, w, h);
  auto plane = [&](double scale, float red) {
    Component c;
    c.info.camera = cam;
    c.data.color = Image(w, h, 3, 0.f);
    Image depth(w, h, 1);
    for (int j = 0; j < h; ++j) {
      for (int i = 0; i < w; ++i) {
        depth.at(i, j) = float((i < w / 2 ? 1e-3 : 1e4) * scale);
        c.data.color.at(i, j, 0) = red;
      }
    }
    c.data.disparity = disparity_map(cam, depth, DepthKind::kZ, 1.0);
    return c;
  };
  std::vector<Component> far_first = {plane(1.001, 0.25f), plane(1.0, 1.0f)};
  std::vector<Component> near_first = {plane(1.0, 1.0f), plane(1.001, 0.25f)};
  for (const auto& cs : {far_first, near_first}) {
    RenderSettings s;
    s.aovs.z = true;
    RenderResult r = run(cs, cam, s);
    for (int j = 1; j < h - 1; ++j) {
      for (int i = 1; i < w - 1; ++i) {
        if (r.color.at(i, j, 3) == 0) continue;
        ASSERT_EQ(r.color.at(i, j, 0), 1.f) << i << "," << j;
        double want = i < w / 2 ? 1e-3 : 1e4;
        ASSERT_NEAR(r.z.at(i, j), want, want * 1e-5);
      }
    }
  }
}

// --fill-holes fills every pixel, supersampled or not: a novel view of the analytic scene has
// holes and partly covered edge pixels, and with the fill every alpha is 1 in both modes.
TEST_F(RenderTest, FilledHolesHaveAlphaOneAtEverySupersampling) {
  std::vector<Component> cs = {analytic_component(testdata::view(1), 160, 120, DepthKind::kRange)};
  const Camera display = *camera_from_look_at(testdata::view(0), 96, 72);
  for (RenderMode mode : {RenderMode::kPoint, RenderMode::kTriangle}) {
    for (int ss : {1, 2, 3}) {
      RenderSettings s;
      s.mode = mode, s.supersample = ss;
      std::size_t partial = 0;
      const Image plain = run(cs, display, s).color;
      for (std::size_t p = 0; p < plain.pixels.size(); p += 4) partial += plain.pixels[p + 3] < 1.f;
      EXPECT_GT(partial, 0u) << "no hole to fill: the case tests nothing";
      s.fill_holes = HoleFill::kAll;
      const Image filled = run(cs, display, s).color;
      std::size_t left = 0;
      for (std::size_t p = 0; p < filled.pixels.size(); p += 4) left += filled.pixels[p + 3] != 1.f;
      EXPECT_EQ(left, 0u) << "mode " << int(mode) << ", supersample " << ss;
    }
  }
}

// ibr-render's default fill (HoleFill::kNear): holes near what a reference saw are filled,
// holes farther than 1% of the display's larger side stay; filled pixels keep a hole's ids,
// so the component AOV tells them from what a reference saw.
TEST(Post, NearFillLeavesFarHolesAndMarksWhatItFilled) {
  // A 200 x 10 display covered in its left 100 columns (z = 2) but for a 1-pixel crack at
  // column 50: the crack is filled, the right half is filled only 2 pixels deep (1% of 200).
  Image color(200, 10, 4), z(200, 10, 1);
  std::vector<std::uint32_t> ids(4 * 200 * 10, ~0u);
  for (int j = 0; j < 10; ++j) {
    for (int i = 0; i < 100; ++i) {
      if (i == 50) continue;
      color.at(i, j, 0) = 0.5f, color.at(i, j, 3) = 1.f, z.at(i, j) = 2.f;
      ids[4 * (std::size_t(j) * 200 + i)] = 7;
    }
  }
  fill_holes(color, z, 2);
  for (int j = 0; j < 10; ++j) {
    EXPECT_EQ(color.at(50, j, 3), 1.f);
    EXPECT_EQ(color.at(101, j, 3), 1.f);
    EXPECT_EQ(color.at(102, j, 3), 0.f) << "filled beyond the reach";
    EXPECT_EQ(color.at(199, j, 3), 0.f);
    EXPECT_EQ(ids[4 * (std::size_t(j) * 200 + 50)], ~0u);  // fill_holes leaves the ids
  }
}

// Through render(): with the near fill, the pixels it filled have alpha 1 and a hole's ids.
TEST_F(RenderTest, NearFillMarksFilledPixelsInTheIds) {
  std::vector<Component> cs = {analytic_component(testdata::view(1), 160, 120, DepthKind::kRange)};
  const Camera display = *camera_from_look_at(testdata::view(0), 96, 72);
  RenderSettings s;
  s.aovs.component = true;
  auto marked = [&](HoleFill fill) {
    s.fill_holes = fill;
    const RenderResult r = run(cs, display, s);
    std::size_t n = 0;
    for (std::size_t p = 0; p < r.ids.size() / 4; ++p)
      n += r.color.pixels[4 * p + 3] == 1.f && r.ids[4 * p] == ~0u;
    return n;
  };
  EXPECT_EQ(marked(HoleFill::kNone), 0u);
  EXPECT_GT(marked(HoleFill::kNear), 0u);
}

TEST_F(RenderTest, MagnifyCentersTheRegion) {
  Camera d = *camera_from_look_at(testdata::view(0), 200, 100);
  auto m = magnified(d, 50, 30, 4.0, 80, 60);
  ASSERT_TRUE(m);
  glm::dvec3 world = d.eyep + d.ray(50, 30) * 3.0;
  Projected p = project(*m, world);
  EXPECT_NEAR(p.x, 40, 1e-9);
  EXPECT_NEAR(p.y, 30, 1e-9);
  Projected q = project(*m, d.eyep + d.ray(51, 30) * 3.0);
  EXPECT_NEAR(q.x - p.x, 4.0, 1e-9);  // one display pixel is `zoom` magnified pixels
  EXPECT_FALSE(magnified(d, 500, 30, 2, 10, 10));
}

TEST(Post, FillHolesTakesTheBackground) {
  // A hole between a near (z=1, red) and a far (z=5, blue) region is filled blue.
  Image color(5, 1, 4), z(5, 1, 1);
  auto set = [&](int i, float r, float b, float zz) {
    color.at(i, 0, 0) = r, color.at(i, 0, 2) = b, color.at(i, 0, 3) = 1, z.at(i, 0) = zz;
  };
  set(0, 1, 0, 1);
  set(4, 0, 1, 5);
  fill_holes(color, z, 5);
  for (int i = 1; i < 4; ++i) {
    EXPECT_EQ(color.at(i, 0, 3), 1.f);
  }
  EXPECT_EQ(color.at(2, 0, 2), 1.f);  // the middle pixel sees both fronts; the far one wins
  EXPECT_EQ(color.at(1, 0, 0), 1.f);  // next to the near region only
  EXPECT_EQ(color.at(3, 0, 2), 1.f);
}

TEST(Post, DownsampleAveragesCoveredSamples) {
  Image color(4, 2, 4), z(4, 2, 1);
  std::vector<std::uint32_t> ids(4 * 8, ~0u);
  for (int i = 0; i < 3; ++i) {
    color.at(i, 0, 0) = float(i), color.at(i, 0, 3) = 1, z.at(i, 0) = float(3 - i);
    ids[4 * i] = std::uint32_t(i);
  }
  downsample(2, color, z, ids);
  ASSERT_EQ(color.width, 2);
  EXPECT_FLOAT_EQ(color.at(0, 0, 0), 0.5f);  // samples 0 and 1
  EXPECT_FLOAT_EQ(color.at(0, 0, 3), 0.5f);  // 2 of 4 covered
  EXPECT_FLOAT_EQ(z.at(0, 0), 2.f);          // nearest
  EXPECT_EQ(ids[0], 1u);                     // ids of the nearest sample
  EXPECT_FLOAT_EQ(color.at(1, 0, 3), 0.25f);
}

}  // namespace
}  // namespace ibr
