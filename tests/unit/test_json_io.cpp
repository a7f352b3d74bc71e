// JSON reading with positions, limits and duplicate keys; deterministic writing.
#include <gtest/gtest.h>

#include "core/json_io.hpp"

namespace ibr {
namespace {

TEST(JsonIo, SyntaxErrorNamesLineAndColumn) {
  auto r = parse_json("{\n  \"a\": 1,\n  \"b\": ]\n}\n", "s.json");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().message.rfind("s.json:3:8: ", 0), 0u) << r.error().message;
}

TEST(JsonIo, RefusesDuplicateKeysWithinOneObject) {
  auto r = parse_json("{\"a\": {\"x\": 1, \"y\": 2}, \"b\": {\"x\": 3},\n \"a\": 4}", "d.json");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("d.json:2:2: duplicate key \"a\""), std::string::npos)
      << r.error().message;
  EXPECT_TRUE(parse_json("{\"a\": {\"x\": 1}, \"b\": {\"x\": 1}, \"s\": \"a\\\"x\"}", "ok"));
}

TEST(JsonIo, BoundsNestingAndSize) {
  std::string deep(100, '['), close(100, ']');
  auto r = parse_json(deep + close, "deep.json");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("nesting deeper than 64"), std::string::npos);
  EXPECT_TRUE(parse_json(std::string(64, '[') + std::string(64, ']'), "ok.json"));
  JsonLimits small;
  small.max_bytes = 4;
  EXPECT_FALSE(parse_json("[1, 2]", "big.json", small));
}

TEST(JsonIo, DumpIsDeterministicAndSorted) {
  Json a = Json::parse(R"({"b": 0.1, "a": [1, 2.5e-17], "c": {"z": 1, "y": 2}})");
  Json b = Json::parse(R"({"c": {"y": 2, "z": 1}, "a": [1, 2.5e-17], "b": 0.1})");
  EXPECT_EQ(dump_json(a), dump_json(b));
  EXPECT_LT(dump_json(a).find("\"a\""), dump_json(a).find("\"b\""));
  // Doubles round-trip exactly through their text.
  double v = 0.1 + 0.2;
  EXPECT_EQ(Json::parse(dump_json(Json(v))).get<double>(), v);
}

TEST(JsonField, NamesTheFieldAtFault) {
  Json j = Json::parse(R"({"components": [{"name": "a", "scale": "x"}]})");
  JsonField root(j, "s.json", "");
  try {
    root.at("components").at(0).at("scale").number();
    FAIL();
  } catch (const ErrorException& e) {
    EXPECT_EQ(e.error.message, "s.json: components[0].scale: expected a number, got string");
  }
  try {
    root.at("components").at(0).at("depth");
    FAIL();
  } catch (const ErrorException& e) {
    EXPECT_EQ(e.error.message, "s.json: components[0]: missing \"depth\"");
  }
}

// What the importers check text from non-JSON files with (dump_json throws on bad UTF-8).
TEST(JsonIo, IsUtf8) {
  EXPECT_TRUE(is_utf8(""));
  EXPECT_TRUE(is_utf8("a\xc3\xa9\xe2\x82\xac\xf0\x9f\x98\x80"));  // a é € 😀
  for (const char* bad : {"\xff", "\xc0\x80", "\xe0\x80\x80", "\xed\xa0\x80", "\xf4\x90\x80\x80",
                          "\xc3", "\xe2\x82"}) {
    EXPECT_FALSE(is_utf8(bad)) << bad;
  }
}

}  // namespace
}  // namespace ibr
