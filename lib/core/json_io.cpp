#include "core/json_io.hpp"

#include <cmath>
#include <set>

#include "core/file_io.hpp"

namespace ibr {
namespace {

struct TextPos {
  std::size_t line = 1, column = 1;
};

TextPos position_of(std::string_view text, std::size_t offset) {
  TextPos p;
  for (std::size_t k = 0; k < offset && k < text.size(); ++k) {
    if (text[k] == '\n') {
      ++p.line;
      p.column = 1;
    } else {
      ++p.column;
    }
  }
  return p;
}

std::string at_pos(const std::string& source, std::string_view text, std::size_t offset) {
  TextPos p = position_of(text, offset);
  return source + ":" + std::to_string(p.line) + ":" + std::to_string(p.column);
}

// A tolerant scan ahead of the real parse: bounds nesting (nlohmann's copy and dump recurse)
// and finds keys repeated within one object. It reports nothing about syntax; the parser
// that follows does.
Status scan_structure(std::string_view text, const std::string& source, int max_depth) {
  struct Frame {
    bool object;
    bool expect_key;
    std::set<std::string_view> keys;
  };
  std::vector<Frame> stack;
  for (std::size_t k = 0; k < text.size(); ++k) {
    char ch = text[k];
    if (ch == '"') {
      std::size_t start = k + 1, end = start;
      while (end < text.size() && text[end] != '"') end += (text[end] == '\\') ? 2 : 1;
      std::string_view s = text.substr(start, std::min(end, text.size()) - start);
      if (!stack.empty() && stack.back().object && stack.back().expect_key) {
        if (!stack.back().keys.insert(s).second) {
          return fail(at_pos(source, text, k) + ": duplicate key \"" + std::string(s) + "\"");
        }
        stack.back().expect_key = false;
      }
      k = end;
    } else if (ch == '{' || ch == '[') {
      if (static_cast<int>(stack.size()) >= max_depth) {
        return fail(at_pos(source, text, k) + ": nesting deeper than " + std::to_string(max_depth) +
                    " levels");
      }
      stack.push_back(Frame{ch == '{', ch == '{', {}});
    } else if (ch == '}' || ch == ']') {
      if (!stack.empty()) stack.pop_back();
    } else if (ch == ',') {
      if (!stack.empty() && stack.back().object) stack.back().expect_key = true;
    }
  }
  return {};
}

std::string json_type_name(const Json& j) {
  return j.type_name();
}

}  // namespace

Result<Json> parse_json(std::string_view text, const std::string& source, JsonLimits limits) {
  if (text.size() > limits.max_bytes) {
    return fail(source + ": larger than " + std::to_string(limits.max_bytes) + " bytes");
  }
  IBR_CHECK(scan_structure(text, source, limits.max_depth));
  try {
    return Json::parse(text.begin(), text.end());
  } catch (const Json::parse_error& e) {
    std::string what = e.what();
    // nlohmann: "[json.exception.parse_error.101] parse error at line L, column C: <msg>"
    std::size_t colon = what.find(": ", what.find("column"));
    std::string msg = colon == std::string::npos ? what : what.substr(colon + 2);
    std::size_t offset = e.byte > 0 ? e.byte - 1 : 0;
    return fail(at_pos(source, text, offset) + ": " + msg);
  } catch (const std::exception& e) {
    return fail(source + ": " + e.what());
  }
}

Result<Json> read_json_file(const std::filesystem::path& path, JsonLimits limits) {
  IBR_TRY(text, read_text_file(path, limits.max_bytes));
  return parse_json(text, path == "-" ? "standard input" : path.string(), limits);
}

std::string dump_json(const Json& j) {
  return j.dump(2) + "\n";
}

bool is_utf8(std::string_view s) {
  for (std::size_t k = 0; k < s.size();) {
    const unsigned char c = s[k];
    // Length and the range of the second byte (RFC 3629, table 3-7 of Unicode).
    std::size_t n;
    unsigned char lo = 0x80, hi = 0xbf;
    if (c < 0x80) {
      ++k;
      continue;
    } else if (c >= 0xc2 && c <= 0xdf) {
      n = 2;
    } else if (c >= 0xe0 && c <= 0xef) {
      n = 3;
      if (c == 0xe0) lo = 0xa0;  // overlong
      if (c == 0xed) hi = 0x9f;  // surrogates
    } else if (c >= 0xf0 && c <= 0xf4) {
      n = 4;
      if (c == 0xf0) lo = 0x90;  // overlong
      if (c == 0xf4) hi = 0x8f;  // past U+10FFFF
    } else {
      return false;
    }
    if (s.size() - k < n) return false;
    for (std::size_t q = 1; q < n; ++q) {
      const unsigned char b = s[k + q];
      if (b < (q == 1 ? lo : 0x80) || b > (q == 1 ? hi : 0xbf)) return false;
    }
    k += n;
  }
  return true;
}

std::string JsonField::where() const {
  return path_.empty() ? source_ : source_ + ": " + path_;
}

void JsonField::error(const std::string& what) const {
  throw_error(where() + ": " + what);
}

void JsonField::require_object() const {
  if (!node_->is_object()) error("expected an object, got " + json_type_name(*node_));
}

void JsonField::require_array() const {
  if (!node_->is_array()) error("expected an array, got " + json_type_name(*node_));
}

bool JsonField::has(const std::string& key) const {
  return node_->is_object() && node_->contains(key);
}

JsonField JsonField::at(const std::string& key) const {
  require_object();
  auto it = node_->find(key);
  if (it == node_->end()) error("missing \"" + key + "\"");
  return JsonField(*it, source_, path_.empty() ? key : path_ + "." + key);
}

std::optional<JsonField> JsonField::find(const std::string& key) const {
  require_object();
  auto it = node_->find(key);
  if (it == node_->end()) return std::nullopt;
  return JsonField(*it, source_, path_.empty() ? key : path_ + "." + key);
}

JsonField JsonField::at(std::size_t index) const {
  require_array();
  if (index >= node_->size()) error("index " + std::to_string(index) + " out of range");
  return JsonField((*node_)[index], source_, path_ + "[" + std::to_string(index) + "]");
}

std::size_t JsonField::size() const {
  require_array();
  return node_->size();
}

void JsonField::allow_only(const std::vector<std::string>& allowed) const {
  require_object();
  for (auto it = node_->begin(); it != node_->end(); ++it) {
    bool ok = false;
    for (const auto& a : allowed) ok = ok || a == it.key();
    if (!ok) error("unknown field \"" + it.key() + "\"");
  }
}

double JsonField::number() const {
  if (!node_->is_number()) error("expected a number, got " + json_type_name(*node_));
  double v = node_->get<double>();
  if (!std::isfinite(v)) error("number is not finite");
  return v;
}

double JsonField::positive_number() const {
  double v = number();
  if (!(v > 0)) error("must be positive, got " + node_->dump());
  return v;
}

long long JsonField::integer() const {
  if (!node_->is_number_integer()) error("expected an integer, got " + node_->dump());
  return node_->get<long long>();
}

std::string JsonField::string() const {
  if (!node_->is_string()) error("expected a string, got " + json_type_name(*node_));
  return node_->get<std::string>();
}

std::string JsonField::nonempty_string() const {
  std::string s = string();
  if (s.empty()) error("must not be empty");
  return s;
}

std::string JsonField::path_string() const {
  std::string s = nonempty_string();
  if (s.find('\0') != std::string::npos) error("a file name may not contain a NUL byte");
  return s;
}

std::vector<double> JsonField::numbers(std::size_t n) const {
  require_array();
  if (node_->size() != n) {
    error("expected " + std::to_string(n) + " numbers, got " + std::to_string(node_->size()));
  }
  std::vector<double> v(n);
  for (std::size_t k = 0; k < n; ++k) v[k] = at(k).number();
  return v;
}

std::vector<std::vector<double>> JsonField::matrix(std::size_t rows, std::size_t cols) const {
  require_array();
  if (node_->size() != rows) {
    error("expected " + std::to_string(rows) + " rows, got " + std::to_string(node_->size()));
  }
  std::vector<std::vector<double>> m(rows);
  for (std::size_t r = 0; r < rows; ++r) m[r] = at(r).numbers(cols);
  return m;
}

}  // namespace ibr
