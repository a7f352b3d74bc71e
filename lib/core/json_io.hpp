// Reading JSON from users (manifests, cameras, states) with bounds and precise messages, and
// typed field access that names the field at fault. Writing is deterministic: keys sorted
// (nlohmann::json's std::map), numbers in shortest round-trip form, two-space indent.
#pragma once

#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/result.hpp"

namespace ibr {

using Json = nlohmann::json;

struct JsonLimits {
  std::size_t max_bytes = 256u << 20;  // 256 MiB of text
  int max_depth = 64;                  // nesting of arrays and objects
};

// Parses `text`; `source` names it in messages ("scene.json"). Errors carry line and column
// ("scene.json:3:14: syntax error ..."), and refuse nesting beyond limits.max_depth and keys
// that repeat within one object (nlohmann would keep only the last silently).
Result<Json> parse_json(std::string_view text, const std::string& source, JsonLimits limits = {});

// Reads and parses a file ("-" reads standard input).
Result<Json> read_json_file(const std::filesystem::path& path, JsonLimits limits = {});

// Deterministic text form of a document, with a final newline. Every string in `j` must be
// valid UTF-8 (nlohmann throws otherwise): what parse_json gives always is; text from other
// files (importers) is checked with is_utf8 first.
std::string dump_json(const Json& j);

// True when `s` is valid UTF-8 (no overlong forms, surrogates or code points past U+10FFFF), so
// it can be a JSON string.
bool is_utf8(std::string_view s);

// Typed, checked access into a parsed document. Every failure throws ErrorException with
// "<source>: <path>: <what>": a building block for parsers, which catch it and return a
// Result at their boundary (core/result.hpp); tools never use it. `path` is the JSON path, e.g.
// components[2].camera.
class JsonField {
 public:
  JsonField(const Json& node, std::string source, std::string path)
      : node_(&node), source_(std::move(source)), path_(std::move(path)) {}

  const Json& json() const { return *node_; }
  const std::string& path() const { return path_; }
  std::string where() const;  // "<source>: <path>"
  [[noreturn]] void error(const std::string& what) const;

  bool is_object() const { return node_->is_object(); }
  bool has(const std::string& key) const;
  JsonField at(const std::string& key) const;                   // required member
  std::optional<JsonField> find(const std::string& key) const;  // optional member
  JsonField at(std::size_t index) const;                        // array element
  std::size_t size() const;                                     // array length
  void require_object() const;
  void require_array() const;
  // Refuses members not in `allowed` (catches typos such as "depht").
  void allow_only(const std::vector<std::string>& allowed) const;

  double number() const;  // finite number
  double positive_number() const;
  long long integer() const;
  std::string string() const;
  std::string nonempty_string() const;
  // A file name: non-empty and without NUL bytes ("\u0000" would cut the name the system opens).
  std::string path_string() const;
  std::vector<double> numbers(std::size_t n) const;  // array of exactly n finite numbers
  std::vector<std::vector<double>> matrix(std::size_t rows, std::size_t cols) const;

 private:
  const Json* node_;
  std::string source_;
  std::string path_;
};

}  // namespace ibr
