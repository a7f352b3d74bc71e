// The edit state: mask, paint and surface coding (and the version a surface needs), deterministic
// bytes, size, refusals, and what a state draws (sublayers with equal transforms render as one
// mesh; what is off is not read).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "core/conventions.hpp"
#include "pipeline/scene_render.hpp"
#include "state/check.hpp"
#include "state/mask.hpp"
#include "state/paint.hpp"
#include "state/state.hpp"
#include "state/surface.hpp"
#include "support/analytic.hpp"
#include "support/scratch.hpp"
#include "support/test_context.hpp"

namespace ibr {
namespace {

namespace fs = std::filesystem;

TEST(Mask, RoundTripsAndIsCanonical) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const int w = 1 + int(rng() % 300), h = 1 + int(rng() % 200);
    Mask m(std::size_t(w) * h);
    int p = int(rng() % 100);  // runs of random lengths
    std::uint8_t v = rng() % 2;
    for (std::size_t k = 0; k < m.size(); ++k) {
      if (--p <= 0) v ^= 1, p = 1 + int(rng() % (trial < 10 ? 5 : 5000));
      m[k] = v;
    }
    const std::string text = encode_mask(m);
    auto back = decode_mask(text, w, h);
    ASSERT_TRUE(back) << back.error().message;
    EXPECT_EQ(*back, m);
    EXPECT_EQ(encode_mask(*back), text);
  }
  EXPECT_EQ(encode_mask(Mask(12, 1)), "all");
  EXPECT_EQ(encode_mask(Mask(12, 0)), "none");
  EXPECT_EQ(*decode_mask("all", 3, 4), Mask(12, 1));
}

TEST(Mask, IsSmallForABlob) {
  // A disc of radius 100 px in a 1024^2 image: two runs per row it crosses.
  Mask m(1024 * 1024, 0);
  for (int j = 0; j < 1024; ++j) {
    for (int i = 0; i < 1024; ++i)
      m[std::size_t(j) * 1024 + i] = (i - 500) * (i - 500) + (j - 400) * (j - 400) < 10000;
  }
  EXPECT_LT(encode_mask(m).size(), 1700u);
}

TEST(Mask, RefusesCorruptData) {
  EXPECT_NE(decode_mask("some", 2, 2).error().message.find("expected \"all\""), std::string::npos);
  EXPECT_NE(decode_mask("rle:*", 2, 2).error().message.find("bad base64"), std::string::npos);
  Mask m = {0, 1, 1, 0};
  std::string ok = encode_mask(m);
  EXPECT_TRUE(decode_mask(ok, 2, 2));
  EXPECT_NE(decode_mask(ok, 3, 2).error().message.find("runs cover 4 of the image's 6 pixels"),
            std::string::npos);
  EXPECT_NE(decode_mask(ok, 1, 2).error().message.find("exceed"), std::string::npos);
  EXPECT_FALSE(decode_mask("rle:gA", 2, 2));    // 0x80: a varint that never ends
  EXPECT_FALSE(decode_mask("rle:AQAB", 2, 2));  // runs 1, 0, 1: an empty run after the first
  // Only encode_mask's text (fuzz/regressions/mask): runs 0, 4 is "all", 4 is "none", and
  // 0x81 0x00 is a run of 1 written in two bytes.
  EXPECT_NE(decode_mask("rle:AAQ", 2, 2).error().message.find("write \"all\""), std::string::npos);
  EXPECT_NE(decode_mask("rle:BA", 2, 2).error().message.find("write \"none\""), std::string::npos);
  EXPECT_NE(decode_mask("rle:gQACAQ", 2, 2).error().message.find("shortest form"),
            std::string::npos);
  EXPECT_TRUE(decode_mask("rle:AQIB", 2, 2));  // runs 1, 2, 1
}

// Paint's text form round-trips; the packed decoding holds the painted pixels' colors alone,
// in row-major order; both refuse a wrong color count and a color that is not finite.
TEST(Paint, RoundTripsAndPacksThePaintedColorsInRowOrder) {
  const int w = 7, h = 5;
  Paint p = no_paint(w, h);
  std::vector<glm::vec3> in_order;
  for (int k = 0; k < w * h; ++k) {
    if (k % 3 != 1) continue;
    p.painted[k] = 1;
    p.color[k] = glm::vec3(0.1f * k, -2.5f, 1e-7f * k);
    in_order.push_back(p.color[k]);
  }
  const std::string text = encode_paint(p);
  auto full = decode_paint(text, w, h);
  ASSERT_TRUE(full) << full.error().message;
  EXPECT_EQ(full->painted, p.painted);
  EXPECT_EQ(full->color, p.color);
  auto packed = decode_packed_paint(text, w, h);
  ASSERT_TRUE(packed) << packed.error().message;
  EXPECT_EQ(packed->painted, p.painted);
  EXPECT_EQ(packed->colors, in_order);
  const std::string mask = text.substr(0, text.find(';'));
  Paint one = no_paint(w, h);
  one.painted[0] = 1;
  const std::string one_color = encode_paint(one);
  const std::string wrong_count = mask + one_color.substr(one_color.find(';'));
  EXPECT_NE(decode_packed_paint(wrong_count, w, h).error().message.find("colors for 12 painted"),
            std::string::npos);
  one.color[0].g = std::nanf("");
  EXPECT_NE(decode_paint(encode_paint(one), w, h).error().message.find("not finite"),
            std::string::npos);
}

class StateTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ASSERT_TRUE(testdata::write_native_scene(kDir, 3, 96, 72));
    auto s = load_scene(kDir / "scene.json");
    ASSERT_TRUE(s) << s.error().message;
    scene_ = new Scene(std::move(*s));
  }
  static void TearDownTestSuite() { delete scene_; }
  static inline const fs::path kDir = testdata::scratch("state") / "native";
  static inline Scene* scene_ = nullptr;
};

TEST_F(StateTest, InitialStateRoundTripsByteForByte) {
  State s = initial_state(*scene_);
  const std::string a = dump_json(state_to_json(s));
  auto back = state_from_json(Json::parse(a), "a.json", *scene_);
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(dump_json(state_to_json(*back)), a);
  ASSERT_TRUE(write_state(kDir / "s.json", s));
  auto read = read_state(kDir / "s.json", *scene_);
  ASSERT_TRUE(read);
  EXPECT_EQ(dump_json(state_to_json(*read)), a);
}

// One validator (state/check.hpp) for reading and writing: each broken invariant is refused by
// write_state, naming the field's JSON path, with no file written; read back, the same
// invariant broken in the JSON is refused by parse_state with the same path.
TEST_F(StateTest, WritingAnInvalidStateIsAnError) {
  const State good = initial_state(*scene_);
  ASSERT_TRUE(check_state(good));
  struct Case {
    const char* what;
    void (*breaks)(State&);
    const char* message;
  };
  const Case cases[] = {
      {"singular transform",
       [](State& s) { s.layers[0].sublayers[0].world_from_object = glm::dmat4(0.0); },
       "layers[0].sublayers[0].world_from_object: the transform is not affine"},
      {"NaN transform",
       [](State& s) { s.layers[0].sublayers[0].world_from_object[3][0] = std::nan(""); },
       "layers[0].sublayers[0].world_from_object: the transform is not finite"},
      {"bad mask", [](State& s) { s.layers[0].sublayers[0].masks[0] = "rle:1"; },
       "layers[0].sublayers[0].masks."},
      {"no layer", [](State& s) { s.layers.clear(); }, "layers: a state needs at least one layer"},
      {"active layer", [](State& s) { s.active_layer = 7; }, "active_layer: layer 7 out of range"},
      {"duplicate view", [](State& s) { s.views.push_back(s.views[0]); },
       "views[1].name: duplicate view name"},
      {"camera", [](State& s) { s.views[0].camera.eyep.x = HUGE_VAL; },
       "views[0].camera: the camera is not finite"},
      {"active view", [](State& s) { s.active_view = "nope"; }, "active_view: no view \"nope\""},
      {"threshold", [](State& s) { s.render.skin_threshold = 0; },
       "render.skin_threshold: must be in (0, 1]"},
      {"disabled", [](State& s) { s.render.disabled.push_back("nope"); },
       "render.disabled[0]: no component \"nope\""},
  };
  const fs::path out = kDir / "invalid.json";
  for (const Case& c : cases) {
    State s = good;
    c.breaks(s);
    std::filesystem::remove(out);
    auto w = write_state(out, s);
    ASSERT_FALSE(w) << c.what;
    EXPECT_EQ(w.error().message.rfind("not writing an invalid state: ", 0), 0u) << c.what;
    EXPECT_NE(w.error().message.find(c.message), std::string::npos)
        << c.what << ": " << w.error().message;
    EXPECT_FALSE(fs::exists(out)) << c.what;
    // The same state as JSON (the schema writes it as it is) is refused on reading.
    if (std::string(c.what) == "NaN transform" || std::string(c.what) == "camera") continue;
    auto r = parse_state(state_to_json(s), "s.json", {});
    ASSERT_FALSE(r) << c.what;
    EXPECT_NE(r.error().message.find(std::string("s.json: ") + c.message), std::string::npos)
        << c.what << ": " << r.error().message;
  }
}

TEST(State, UneditedFourMegapixelSceneIsSmall) {
  Scene scene;
  scene.manifest_path = "big/scene.json";
  for (int k = 0; k < 4; ++k) {
    ComponentInfo c;
    c.name = "ref" + std::to_string(k);
    c.camera = *camera_from_look_at(testdata::view(k), 1024, 1024);
    scene.components.push_back(c);
    // A full fingerprint: every manifest field and both files.
    ComponentFingerprint f{c.name, {}, "4194304:0123456789abcdef", "4194304:0123456789abcdef"};
    for (const char* key : {"name", "color", "depth", "depth_kind", "depth_scale", "camera"})
      f.fields[key] = "0123456789abcdef";
    scene.fingerprint.components.push_back(f);
  }
  scene.fingerprint.fields = {{"ibr_scene", "0123456789abcdef"}, {"name", "0123456789abcdef"}};
  EXPECT_LE(dump_json(state_to_json(initial_state(scene))).size(), 8192u);
}

TEST_F(StateTest, RefusesOtherScenesAndBadFields) {
  Json good = state_to_json(initial_state(*scene_));
  Json j = good;
  j["scenes"][0]["fingerprint"]["components"][0]["name"] = "elsewhere";
  auto other = state_from_json(j, "s.json", *scene_);
  ASSERT_FALSE(other);
  EXPECT_NE(other.error().message.find("s.json: scenes[0]: scene " +
                                       scene_->manifest_path.generic_string() +
                                       " has changed since the state was made"),
            std::string::npos)
      << other.error().message;
  EXPECT_NE(other.error().message.find("its components are ref0, "), std::string::npos)
      << other.error().message;
  // A state written before content fingerprints: its fingerprint is of the manifest's bytes.
  // Matching, it loads (and is written with the content fingerprint); otherwise the refusal
  // says so and how to re-bind.
  j = good;
  j["scenes"][0]["fingerprint"] = scene_->fingerprint.legacy;
  auto legacy = state_from_json(j, "s.json", *scene_);
  ASSERT_TRUE(legacy) << legacy.error().message;
  EXPECT_EQ(state_to_json(*legacy)["scenes"][0]["fingerprint"], good["scenes"][0]["fingerprint"]);
  j["scenes"][0]["fingerprint"] = "fnv1a64:0000000000000000";
  auto stale = state_from_json(j, "s.json", *scene_);
  ASSERT_FALSE(stale);
  EXPECT_NE(stale.error().message.find(
                "the state predates content fingerprints; its fingerprint fnv1a64:0000000000000000 "
                "is of the manifest's bytes, now " +
                scene_->fingerprint.legacy),
            std::string::npos)
      << stale.error().message;
  j = good;
  j["active_layer"] = 3;
  EXPECT_NE(state_from_json(j, "s.json", *scene_)
                .error()
                .message.find("active_layer: layer 3 out of range (0..0)"),
            std::string::npos);
  j = good;
  j["layers"][0]["sublayers"][0]["masks"]["ref1"] = "rle:AQ";
  auto bad = state_from_json(j, "s.json", *scene_);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("layers[0].sublayers[0].masks.ref1: mask: runs cover 1 of"),
            std::string::npos)
      << bad.error().message;
  j = good;
  j["ibr_state"] = 9;
  EXPECT_FALSE(state_from_json(j, "s.json", *scene_));
  j = good;
  j["active_view"] = "side";
  EXPECT_NE(state_from_json(j, "s.json", *scene_).error().message.find("no view \"side\""),
            std::string::npos);
}

// Splitting a component's pixels over two sublayers with the same transform renders the same
// bytes as one sublayer (they are drawn as one mesh); a component off in every sublayer is
// not loaded.
TEST_F(StateTest, EqualTransformSublayersRenderAsOneMesh) {
  State base = initial_state(*scene_);
  State split = base;
  const ComponentRef& c0 = split.components[0];
  Mask top(std::size_t(c0.width) * c0.height, 0), bottom = top;
  for (std::size_t p = 0; p < top.size(); ++p) (p < top.size() / 2 ? top : bottom)[p] = 1;
  Sublayer a = split.layers[0].sublayers[0], b = a;
  a.masks[0] = encode_mask(top);
  b.masks[0] = encode_mask(bottom);
  for (std::size_t k = 1; k < b.masks.size(); ++k) b.masks[k] = "none";
  split.layers[0].sublayers = {a};
  split.layers.push_back({"layer1", {b}});
  Camera view = *camera_from_look_at(testdata::view(1), 120, 90);
  RenderSettings s;
  auto one = render_scene(testdata::context(), *scene_, base, view, s, {});
  auto two = render_scene(testdata::context(), *scene_, split, view, s, {});
  ASSERT_TRUE(one && two);
  EXPECT_EQ(one->result.color.pixels, two->result.color.pixels);
  EXPECT_EQ(two->stats.components_loaded, 3u);

  State off = base;
  off.layers[0].sublayers[0].masks[2] = "none";
  auto fewer = render_scene(testdata::context(), *scene_, off, view, s, {});
  ASSERT_TRUE(fewer);
  EXPECT_EQ(fewer->stats.components_loaded, 2u);  // economy: ref2 is never read
}

// Dimming inactive layers scales their colors by kDimFactor (the active layer keeps its own).
TEST_F(StateTest, DimInactiveLayersScalesTheirColors) {
  State s = initial_state(*scene_);
  Sublayer none = s.layers[0].sublayers[0];
  for (std::string& m : none.masks) m = "none";
  s.layers.push_back({"empty", {none}});
  s.active_layer = 1;  // layer0 is inactive
  Camera view = *camera_from_look_at(testdata::view(1), 120, 90);
  RenderSettings rs;
  rs.mode = RenderMode::kPoint;
  auto plain = render_scene(testdata::context(), *scene_, s, view, rs, {});
  s.render.dim_inactive = true;
  auto dimmed = render_scene(testdata::context(), *scene_, s, view, rs, {});
  ASSERT_TRUE(plain && dimmed);
  std::size_t lit = 0;
  for (std::size_t k = 0; k < plain->result.color.pixels.size(); k += 4) {
    for (int c = 0; c < 3; ++c) {
      ASSERT_EQ(dimmed->result.color.pixels[k + c], kDimFactor * plain->result.color.pixels[k + c]);
    }
    lit += plain->result.color.pixels[k + 3] > 0;
  }
  EXPECT_GT(lit, 5000u);
}

// A surface of a 7 x 5 component: every third pixel, disparities in (0, 1], the sky's included,
// and colors of their own.
Surface no_surface() {
  return Surface{Mask(35, 0), std::vector<float>(35, 0.f),
                 std::vector<glm::vec3>(35, glm::vec3(0.f))};
}

Surface some_surface() {
  Surface s = no_surface();
  for (int k = 1; k < 35; k += 3) {
    s.on[k] = 1, s.disparity[k] = 0.05f * float(k % 20 + 1);
    s.color[k] = glm::vec3(0.01f * float(k), 0.5f, 2.f - 0.02f * float(k));
  }
  s.disparity[4] = kSkyDisparity;
  return s;
}

bool refused_naming_surface(const Result<PackedSurface>& r) {
  return !r && r.error().message.find("surface") != std::string::npos;
}

// The text form round-trips byte for byte; the packed decoding holds the on pixels' values in
// row-major order; wrong value counts, a non-positive or non-finite disparity, a non-finite
// color and a missing ";" are refused naming the surface.
TEST(Surface, RoundTripsAndRefusesBadValues) {
  const Surface s = some_surface();
  const std::string text = encode_surface(s);
  auto full = decode_surface(text, 7, 5);
  ASSERT_TRUE(full) << full.error().message;
  EXPECT_EQ(full->on, s.on);
  EXPECT_EQ(full->disparity, s.disparity);  // 0 where off
  EXPECT_EQ(full->color, s.color);          // black where off
  EXPECT_EQ(encode_surface(*full), text);
  auto packed = decode_packed_surface(text, 7, 5);
  ASSERT_TRUE(packed) << packed.error().message;
  EXPECT_EQ(packed->on, s.on);
  ASSERT_EQ(packed->disparity.size(), 12u);
  ASSERT_EQ(packed->colors.size(), 12u);
  EXPECT_EQ(packed->disparity[0], s.disparity[1]);
  EXPECT_EQ(packed->disparity[1], kSkyDisparity);
  EXPECT_EQ(packed->disparity[11], s.disparity[34]);
  EXPECT_EQ(packed->colors[0], s.color[1]);
  EXPECT_EQ(packed->colors[11], s.color[34]);
  EXPECT_EQ(encode_packed_surface(*packed), text);
  // The values of one pixel under the mask of twelve, in either field.
  Surface one = no_surface();
  one.on[0] = 1, one.disparity[0] = 0.5f, one.color[0] = glm::vec3(1.f);
  const std::string one_text = encode_surface(one);
  const std::size_t semi = text.find(';'), one_semi = one_text.find(';');
  const std::size_t semi2 = text.find(';', semi + 1), one_semi2 = one_text.find(';', one_semi + 1);
  const std::string wrong = text.substr(0, semi) + one_text.substr(one_semi);
  const std::string wrong_colors = text.substr(0, semi2) + one_text.substr(one_semi2);
  for (const std::string& t : {wrong, wrong_colors}) {
    auto w = decode_packed_surface(t, 7, 5);
    EXPECT_TRUE(refused_naming_surface(w));
    EXPECT_NE(w.error().message.find("for 12 pixels"), std::string::npos) << w.error().message;
  }
  for (const float bad : {0.f, -0.5f, std::nanf(""), HUGE_VALF, -HUGE_VALF}) {
    one.disparity[0] = bad;
    EXPECT_TRUE(refused_naming_surface(decode_packed_surface(encode_surface(one), 7, 5))) << bad;
    EXPECT_FALSE(decode_surface(encode_surface(one), 7, 5)) << bad;
  }
  one.disparity[0] = 0.5f;
  for (const float bad : {std::nanf(""), HUGE_VALF}) {
    one.color[0] = glm::vec3(0.5f, bad, 0.5f);
    auto r = decode_packed_surface(encode_surface(one), 7, 5);
    EXPECT_TRUE(refused_naming_surface(r)) << bad;
    EXPECT_NE(r.error().message.find("color"), std::string::npos) << r.error().message;
  }
  EXPECT_TRUE(refused_naming_surface(decode_packed_surface("all", 7, 5)));
  EXPECT_TRUE(refused_naming_surface(decode_packed_surface(text.substr(0, semi2), 7, 5)));
  EXPECT_FALSE(decode_packed_surface(text, 8, 5));  // the mask is of another size
}

// surface_where keeps the pixels where `keep` is (or is not) on, empty when none remains;
// merged_surface lays `add` over `into`, `add`'s values where both have one.
TEST(Surface, WhereAndMerged) {
  const Surface s = some_surface();
  const std::string text = encode_surface(s);
  Mask left(35, 0);
  for (int k = 0; k < 35; ++k) left[k] = k % 7 < 3;
  for (const bool on : {true, false}) {
    Surface expect = s;
    for (int k = 0; k < 35; ++k) expect.on[k] = s.on[k] && bool(left[k]) == on;
    EXPECT_EQ(surface_where(text, left, on, 7, 5), encode_surface(expect)) << on;
  }
  EXPECT_EQ(surface_where(text, Mask(35, 0), true, 7, 5), "");
  EXPECT_EQ(surface_where(text, Mask(35, 7), false, 7, 5), "");
  EXPECT_EQ(surface_where(text, Mask(35, 7), true, 7, 5), text);  // nonzero is on
  // `add`: pixels 0 and 1 (1 is on in `into` too), 2.0 and white each.
  Surface add = no_surface();
  add.on[0] = add.on[1] = 1, add.disparity[0] = add.disparity[1] = 2.f;
  add.color[0] = add.color[1] = glm::vec3(1.f);
  const std::string add_text = encode_surface(add);
  Surface both = s;
  both.on[0] = both.on[1] = 1, both.disparity[0] = both.disparity[1] = 2.f;
  both.color[0] = both.color[1] = glm::vec3(1.f);
  EXPECT_EQ(merged_surface(text, add_text, 7, 5), encode_surface(both));
  Surface under = s;  // `text` over `add`: pixel 1 keeps its own
  under.on[0] = 1, under.disparity[0] = 2.f, under.color[0] = glm::vec3(1.f);
  EXPECT_EQ(merged_surface(add_text, text, 7, 5), encode_surface(under));
  EXPECT_EQ(merged_surface("", add_text, 7, 5), add_text);
  EXPECT_EQ(merged_surface(text, "", 7, 5), text);
}

// A state is written as version 1 unless a sublayer (of a layer or the clipboard) holds a
// surface, then as 2 with "surface" keyed by component name; both read back to the same bytes.
// Versions 0 and 3, a "surface" of an unknown component and a bad one are refused.
TEST_F(StateTest, SurfacesMakeAVersion2State) {
  State plain = initial_state(*scene_);
  EXPECT_EQ(state_to_json(plain)["ibr_state"], 1);
  const ComponentRef& c1 = plain.components[1];
  Surface surface{Mask(std::size_t(c1.width) * c1.height, 0), {}, {}};
  surface.disparity.assign(surface.on.size(), 0.f);
  surface.color.assign(surface.on.size(), glm::vec3(0.f));
  for (std::size_t p = 100; p < 400; p += 7)
    surface.on[p] = 1, surface.disparity[p] = 0.25f, surface.color[p] = glm::vec3(0.3f);
  const std::string text = encode_surface(surface);
  State with = plain;
  with.layers[0].sublayers[0].surface[1] = text;
  const Json j = state_to_json(with);
  EXPECT_EQ(j["ibr_state"], 2);
  EXPECT_EQ(j["layers"][0]["sublayers"][0]["surface"], Json({{c1.name, text}}));
  EXPECT_FALSE(state_to_json(plain)["layers"][0]["sublayers"][0].contains("surface"));
  const std::string a = dump_json(j);
  auto back = state_from_json(Json::parse(a), "s.json", *scene_);
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->layers[0].sublayers[0].surface,
            (std::map<std::uint32_t, std::string>{{1, text}}));
  EXPECT_EQ(dump_json(state_to_json(*back)), a);
  State clip = plain;  // in the clipboard alone
  clip.clipboard = Clipboard{0, {with.layers[0].sublayers[0]}};
  EXPECT_EQ(state_to_json(clip)["ibr_state"], 2);
  // A version 1 state as written reads with either version number; 0 and 3 are refused.
  Json v = state_to_json(plain);
  v["ibr_state"] = 2;
  EXPECT_TRUE(state_from_json(v, "s.json", *scene_));
  for (const int version : {0, 3}) {
    v["ibr_state"] = version;
    auto r = state_from_json(v, "s.json", *scene_);
    ASSERT_FALSE(r) << version;
    EXPECT_NE(r.error().message.find("unsupported state version " + std::to_string(version)),
              std::string::npos)
        << r.error().message;
  }
  Json unknown = j;
  unknown["layers"][0]["sublayers"][0]["surface"]["nope"] = text;
  auto u = state_from_json(unknown, "s.json", *scene_);
  ASSERT_FALSE(u);
  EXPECT_NE(u.error().message.find("no component \"nope\""), std::string::npos)
      << u.error().message;
  Json bad = j;  // a 7 x 5 surface on a component of another size
  bad["layers"][0]["sublayers"][0]["surface"][c1.name] = encode_surface(some_surface());
  auto b = state_from_json(bad, "s.json", *scene_);
  ASSERT_FALSE(b);
  EXPECT_NE(b.error().message.find("layers[0].sublayers[0].surface." + c1.name + ": mask: "),
            std::string::npos)
      << b.error().message;
  Json zero = j;  // a non-positive value
  surface.disparity[100] = 0.f;
  zero["layers"][0]["sublayers"][0]["surface"][c1.name] = encode_surface(surface);
  auto z = state_from_json(zero, "s.json", *scene_);
  ASSERT_FALSE(z);
  EXPECT_NE(z.error().message.find("layers[0].sublayers[0].surface." + c1.name +
                                   ": surface: a disparity"),
            std::string::npos)
      << z.error().message;
}

}  // namespace
}  // namespace ibr
