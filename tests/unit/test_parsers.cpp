// The public parsers of the library (camera, state, manifest, ops file) answer malformed JSON
// with an error Result and let no exception escape (core/result.hpp): wrong types, missing
// members, arrays for objects, nulls, out-of-range numbers.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "camera/camera.hpp"
#include "core/json_io.hpp"
#include "raster/paint_ops.hpp"
#include "scene/scene.hpp"
#include "state/state.hpp"

namespace ibr {
namespace {

Json doc(const std::string& text) {
  auto j = parse_json(text, "test.json");
  EXPECT_TRUE(j) << text;
  return j ? *j : Json();
}

// Each call must return an error, not throw.
template <class F>
void expect_refused(const std::vector<std::string>& docs, F parse) {
  for (const std::string& text : docs) {
    const Json j = doc(text);
    bool ok = true;
    std::string message;
    EXPECT_NO_THROW({
      auto r = parse(j);
      ok = bool(r);
      if (!r) message = r.error().message;
    }) << text;
    EXPECT_FALSE(ok) << text;
    EXPECT_NE(message.find("test.json"), std::string::npos) << text << ": " << message;
  }
}

TEST(Parsers, CameraRefusesMalformedJson) {
  expect_refused({R"(null)", R"([])", R"(3)", R"({})", R"({"eyep": "x", "P": []})",
                  R"({"eyep": [1, 2], "P": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]})",
                  R"({"eyep": [0, 0, 0], "P": [[1, 0], [0, 1]]})",
                  R"({"eyep": [0, 0, 0], "P": [["a", 0, 0], [0, 1, 0], [0, 0, 1]]})",
                  R"({"eyep": [0, 0, 0], "P": 7})",
                  R"({"eyep": [0, 0, 0], "P": [[0, 0, 0], [0, 0, 0], [0, 0, 0]]})",
                  R"({"look_at": {"eye": "up"}})"},
                 [](const Json& j) { return camera_from_json(j, 64, 48, "test.json"); });
}

TEST(Parsers, StateRefusesMalformedJson) {
  expect_refused({R"(null)", R"([])", R"("state")", R"({})", R"({"version": "1"})",
                  R"({"version": 1, "scenes": {}})", R"({"version": 1, "scenes": [3]})",
                  R"({"version": 1, "scenes": [], "components": "a"})",
                  R"({"version": 1, "scenes": [], "components": [], "layers": [null]})",
                  R"({"version": 1e300})"},
                 [](const Json& j) { return parse_state(j, "test.json", ""); });
}

TEST(Parsers, ManifestRefusesMalformedJson) {
  expect_refused({R"(null)", R"([])", R"(1.5)", R"({})", R"({"components": {}})",
                  R"({"components": [1]})", R"({"components": [{"name": 7}]})",
                  R"({"components": [{"name": "a", "color": [], "camera": null}]})",
                  R"({"version": "x", "components": []})"},
                 [](const Json& j) { return scene_from_json(j, "test.json"); });
}

TEST(Parsers, OpsFileRefusesMalformedJson) {
  expect_refused({R"(null)", R"({})", R"("box")", R"([1])", R"([{}])", R"([{"op": 3}])",
                  R"([{"op": "box", "box": "x"}])", R"([{"op": "box", "box": [1, 2]}])",
                  R"([{"op": "stroke", "points": [[1, "y"]]}])",
                  R"([{"op": "ellipse", "ellipse": {"c": 1}}])", R"([{"op": "spray"}])"},
                 [](const Json& j) { return parse_paint_ops(j, "test.json"); });
}

}  // namespace
}  // namespace ibr
