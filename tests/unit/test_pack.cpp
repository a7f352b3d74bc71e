// Packed scenes (scene/pack.hpp): a packed scene loads bit-identical to its source (z and range
// depth, 16-bit PNG depth with depth_scale, depth_max), its stored proxy equals the computed
// one, partial loads (tiles, no color) agree between packed and unpacked, and the manifest's
// refusals (both forms, neither, a changed size).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/file_io.hpp"
#include "scene/pack.hpp"
#include "scene/scene.hpp"
#include "support/analytic.hpp"
#include "support/scratch.hpp"

namespace ibr {
namespace {

namespace fs = std::filesystem;

const fs::path kDir = testdata::scratch("pack");
constexpr int kW = 70, kH = 50;  // partial tiles and proxy blocks at the right and bottom

Json read_json(const fs::path& p) {
  std::ifstream in(p);
  return Json::parse(in);
}

void expect_same(const ComponentData& a, const ComponentData& b) {
  EXPECT_EQ(a.color.width, b.color.width);
  EXPECT_EQ(a.color.height, b.color.height);
  EXPECT_EQ(a.color.pixels, b.color.pixels);
  EXPECT_EQ(a.depth.pixels, b.depth.pixels);
  EXPECT_EQ(a.disparity.pixels, b.disparity.pixels);
  EXPECT_EQ(a.valid_pixels, b.valid_pixels);
  EXPECT_EQ(a.depth_min, b.depth_min);
  EXPECT_EQ(a.depth_max, b.depth_max);
}

void expect_same(const DepthProxy& a, const DepthProxy& b) {
  EXPECT_EQ(a.width, b.width);
  EXPECT_EQ(a.height, b.height);
  EXPECT_EQ(a.coarse.width, b.coarse.width);
  EXPECT_EQ(a.coarse.pixels, b.coarse.pixels);
  EXPECT_EQ(a.bounds.width, b.bounds.width);
  EXPECT_EQ(a.bounds.pixels, b.bounds.pixels);
  EXPECT_EQ(a.disparity_min, b.disparity_min);
  EXPECT_EQ(a.disparity_max, b.disparity_max);
}

class PackTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    fs::remove_all(kDir);
    ASSERT_TRUE(testdata::write_native_scene(kDir / "native", 4, kW, kH));
    // Component 0's depth also as millimetres in a 16-bit PNG (depth_scale 0.001), and a
    // depth_max that cuts component 1's far pixels: every form a pack stores raw.
    auto s = load_scene(kDir / "native" / "scene.json");
    ASSERT_TRUE(s) << s.error().message;
    auto ref = load_component(s->components[0]);
    ASSERT_TRUE(ref);
    Image mm(kW, kH, 1);
    for (std::size_t k = 0; k < mm.pixels.size(); ++k)
      mm.pixels[k] = float(std::lround(ref->depth.pixels[k] * 1000)) / 65535.f;
    WriteOptions opt;
    opt.png_bits = 16;
    ASSERT_TRUE(write_image(kDir / "native" / "d16.png", mm, opt));
    Json m = read_json(kDir / "native" / "scene.json");
    m["components"][0]["depth"] = "d16.png";
    m["components"][0]["depth_scale"] = 0.001;
    auto one = load_component(s->components[1]);
    ASSERT_TRUE(one);
    m["components"][1]["depth_max"] = 0.5 * (one->depth_min + one->depth_max);
    ASSERT_TRUE(write_file_atomic(kDir / "native" / "mixed.json", dump_json(m)));
    auto src = load_scene(kDir / "native" / "mixed.json");
    ASSERT_TRUE(src) << src.error().message;
    auto pk = pack_scene(*src, m, kDir / "packed", 3);
    ASSERT_TRUE(pk) << pk.error().message;
    ASSERT_EQ(pk->components, 4u);
  }
  static Scene source() { return *load_scene(kDir / "native" / "mixed.json"); }
  static Scene packed() { return *load_scene(kDir / "packed" / "scene.json"); }
  static Result<Scene> load(const Json& m) {
    fs::path p = kDir / "packed" / "t.json";
    EXPECT_TRUE(write_file_atomic(p, dump_json(m)));
    return load_scene(p);
  }
};

TEST_F(PackTest, PackedLoadsBitIdenticalToItsSource) {
  const Scene a = source(), b = packed();
  ASSERT_EQ(a.components.size(), b.components.size());
  EXPECT_EQ(a.name, b.name);
  std::vector<const ComponentInfo*> infos;
  for (std::size_t k = 0; k < b.components.size(); ++k) {
    const ComponentInfo& p = b.components[k];
    EXPECT_TRUE(p.packed());
    EXPECT_EQ(p.camera.width, kW);
    EXPECT_EQ(p.camera.height, kH);
    EXPECT_EQ(p.depth_kind, a.components[k].depth_kind);
    EXPECT_EQ(p.depth_scale, a.components[k].depth_scale);
    EXPECT_EQ(p.depth_max, a.components[k].depth_max);
    auto da = load_component(a.components[k]);
    auto db = load_component(p);
    ASSERT_TRUE(da && db) << k;
    expect_same(*da, *db);
    infos.push_back(&p);
    // The fingerprint is the identity recorded, which is the file's.
    auto id = file_identity(p.packed_path);
    ASSERT_TRUE(id);
    EXPECT_EQ(b.fingerprint.components[k].color, *id);
    EXPECT_EQ(b.fingerprint.components[k].depth, *id);
  }
  EXPECT_EQ(b.components[1].depth_kind, DepthKind::kRange);
  auto all = load_components(infos, 2);
  for (std::size_t k = 0; k < all.size(); ++k) {
    ASSERT_TRUE(all[k]);
    expect_same(*all[k], *load_component(a.components[k]));
  }
  // Without the depth (what a render loads), packed or not: the same disparity, colors and
  // statistics, the depth left empty.
  std::vector<const ComponentInfo*> sources;
  for (const ComponentInfo& c : a.components) sources.push_back(&c);
  for (const auto& set : {infos, sources}) {
    auto bare = load_components(set, 2, false);
    for (std::size_t k = 0; k < bare.size(); ++k) {
      ASSERT_TRUE(bare[k]) << bare[k].error().message;
      EXPECT_TRUE(bare[k]->depth.pixels.empty());
      ComponentData full = *load_component(*set[k]);
      EXPECT_FALSE(full.depth.pixels.empty());
      full.depth = Image();
      expect_same(*bare[k], full);
    }
  }
}

TEST_F(PackTest, PackingIsDeterministicAndKeepsTheSource) {
  const Scene a = source();
  const Json m = read_json(kDir / "native" / "mixed.json");
  auto again = pack_scene(a, m, kDir / "packed1", 1);
  ASSERT_TRUE(again) << again.error().message;
  for (const char* f : {"scene.json", "ref0.exr", "ref3.exr"}) {
    auto x = read_text_file(kDir / "packed" / f, 1 << 26);
    auto y = read_text_file(kDir / "packed1" / f, 1 << 26);
    ASSERT_TRUE(x && y);
    EXPECT_EQ(*x, *y) << f;
  }
  // A packed scene packs again to the same files.
  const Scene b = packed();
  auto twice = pack_scene(b, read_json(kDir / "packed" / "scene.json"), kDir / "packed2");
  ASSERT_TRUE(twice) << twice.error().message;
  EXPECT_EQ(*read_text_file(kDir / "packed" / "ref1.exr", 1 << 26),
            *read_text_file(kDir / "packed2" / "ref1.exr", 1 << 26));
  // Into a non-empty folder: refused, nothing left beside it.
  auto full = pack_scene(a, m, kDir / "packed");
  ASSERT_FALSE(full);
  EXPECT_NE(full.error().message.find("exists and is not an empty folder"), std::string::npos);
  EXPECT_FALSE(fs::exists(kDir / ".packed.tmp-pack"));
}

TEST_F(PackTest, ProxyIsStoredAndEqualsTheComputedOne) {
  const Scene a = source(), b = packed();
  for (std::size_t k = 0; k < b.components.size(); ++k) {
    auto d = load_component(a.components[k]);
    ASSERT_TRUE(d);
    const DepthProxy want = make_proxy(d->disparity);
    auto pa = load_proxy(a.components[k]);
    auto pb = load_proxy(b.components[k]);
    ASSERT_TRUE(pa && pb) << k;
    expect_same(*pa, want);
    expect_same(*pb, want);
    EXPECT_GT(pb->disparity_max, 0);
    EXPECT_EQ(pb->tiles_x(), 3);
    EXPECT_EQ(pb->tiles_y(), 2);
  }
}

TEST_F(PackTest, PartialLoadsReadOnlyWhatIsAskedAndAgree) {
  const Scene a = source(), b = packed();
  TileSet tiles = {0, 1, 0, 1, 0, 1};  // 3 x 2 tiles: (1, 0), (0, 1), (2, 1)
  for (std::size_t k = 0; k < b.components.size(); ++k) {
    auto whole = load_component(a.components[k]);
    ASSERT_TRUE(whole);
    for (bool color : {true, false}) {
      ComponentParts parts{color, &tiles};
      auto pa = load_component_parts(a.components[k], parts);
      auto pb = load_component_parts(b.components[k], parts);
      ASSERT_TRUE(pa && pb) << k;
      expect_same(*pa, *pb);
      if (!color) {
        EXPECT_EQ(pb->color.width, 0);
        EXPECT_TRUE(pb->color.pixels.empty());
      }
      std::size_t valid = 0;
      for (int j = 0; j < kH; ++j) {
        for (int i = 0; i < kW; ++i) {
          const std::size_t p = std::size_t(j) * kW + i;
          const bool in = tiles[std::size_t(j / 32) * 3 + i / 32] != 0;
          const float disp = pb->disparity.pixels[p];
          if (in) {
            ASSERT_EQ(disp, whole->disparity.pixels[p]);
            ASSERT_EQ(pb->depth.pixels[p], whole->depth.pixels[p]);
            if (color) {
              ASSERT_EQ(pb->color.at(i, j, 1), whole->color.at(i, j, 1));
            }
          } else {
            ASSERT_EQ(disp, 0.f);
            ASSERT_EQ(pb->depth.pixels[p], 0.f);
            if (color) {
              ASSERT_EQ(pb->color.at(i, j, 0), 0.f);
            }
          }
          valid += disp > 0;
        }
      }
      EXPECT_EQ(pb->valid_pixels, valid);
    }
    // No tile: nothing loaded, and not refused for it.
    TileSet none(6, 0);
    auto empty = load_component_parts(b.components[k], {false, &none});
    ASSERT_TRUE(empty) << empty.error().message;
    EXPECT_EQ(empty->valid_pixels, 0u);
    // Every tile (a null set): the whole component.
    auto all = load_component_parts(b.components[k], {true, nullptr});
    ASSERT_TRUE(all);
    expect_same(*all, *whole);
  }
  TileSet wrong(5, 1);
  auto bad = load_component_parts(b.components[0], {true, &wrong});
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("the tile set has 5 entries"), std::string::npos);
}

TEST_F(PackTest, ManifestRefusals) {
  const Json m = read_json(kDir / "packed" / "scene.json");
  {
    Json both = m;
    both["components"][2]["color"] = "../native/ref2.png";
    auto s = load(both);
    ASSERT_FALSE(s);
    EXPECT_NE(s.error().message.find("components[2]: component \"ref2\" gives both \"packed\" and "
                                     "\"color\""),
              std::string::npos)
        << s.error().message;
  }
  {
    Json neither = m;
    neither["components"][1].erase("packed");
    neither["components"][1].erase("packed_identity");
    auto s = load(neither);
    ASSERT_FALSE(s);
    EXPECT_NE(s.error().message.find("component \"ref1\" gives neither \"color\" and \"depth\" "
                                     "nor \"packed\""),
              std::string::npos)
        << s.error().message;
  }
  {
    Json no_id = m;
    no_id["components"][0].erase("packed_identity");
    auto s = load(no_id);
    ASSERT_FALSE(s);
    EXPECT_NE(s.error().message.find("packed_identity"), std::string::npos) << s.error().message;
  }
  {
    Json size = m;
    std::string id = size["components"][3]["packed_identity"];
    size["components"][3]["packed_identity"] = "1" + id;
    auto s = load(size);
    ASSERT_FALSE(s);
    EXPECT_NE(s.error().message.find(
                  "components[3].packed: " + (kDir / "packed" / "ref3.exr").string() + ": size "),
              std::string::npos)
        << s.error().message;
    EXPECT_NE(s.error().message.find("the manifest's packed_identity says 1"), std::string::npos);
  }
  {
    Json missing = m;
    missing["components"][0]["packed"] = "nope.exr";
    auto s = load(missing);
    ASSERT_FALSE(s);
    EXPECT_NE(s.error().message.find("nope.exr: no such file"), std::string::npos);
  }
  {  // A plain EXR named as packed: not a packed component.
    Json plain = m;
    plain["components"][0]["packed"] = "../native/ref0.exr";
    plain["components"][0]["packed_identity"] = *file_identity(kDir / "native" / "ref0.exr");
    auto s = load(plain);
    ASSERT_FALSE(s);
    EXPECT_NE(s.error().message.find("not a packed component"), std::string::npos)
        << s.error().message;
  }
}

}  // namespace
}  // namespace ibr
