// ibr's one error model (after OpenImageIO's): every public library function that can fail
// returns Result<T>, which holds either the value or an Error with a one-line, user-facing
// message naming the file, field or position at fault. The library never prints and never
// exits. No exception escapes a Result-returning function: the three parser building blocks
// that throw ErrorException (below) by design, JsonField (core/json_io.hpp), parse_camera
// (camera/camera.hpp, and parse_sized_camera) and fingerprint_from_json (scene/fingerprint.hpp),
// are called only inside the public parsers (camera_from_json, read_camera_file, parse_state,
// read_state, scene_from_json, load_scene, parse_paint_ops, read_paint_ops, ...), which catch it at
// their boundary. Tools call the Result-returning forms. They print the message as
// "<tool>: error: <message>" and exit 1.
#pragma once

#include <expected>
#include <string>
#include <utility>

namespace ibr {

struct Error {
  std::string message;  // one line, no trailing period, no tool name
};

template <class T>
using Result = std::expected<T, Error>;
using Status = std::expected<void, Error>;

// Builds the unexpected value: `return fail("scene.json: components[0]: missing 'color'");`
inline std::unexpected<Error> fail(std::string message) {
  return std::unexpected<Error>(Error{std::move(message)});
}

// Prefixes an error with context: `return fail_with("scene.json", r.error());`
inline std::unexpected<Error> fail_with(const std::string& context, const Error& e) {
  return fail(context + ": " + e.message);
}

// Internal unwinding aid for deep parsers: they throw ErrorException and the public parser
// that calls them catches it at its boundary, turning it into a Result. It never leaves lib/.
struct ErrorException {
  Error error;
};
[[noreturn]] inline void throw_error(std::string message) {
  throw ErrorException{Error{std::move(message)}};
}

}  // namespace ibr

// Propagates an error from an expression returning Result/Status, else yields its value.
#define IBR_TRY(var, expr)                                           \
  auto var##_result_ = (expr);                                       \
  if (!var##_result_) return std::unexpected(var##_result_.error()); \
  auto var = std::move(*var##_result_)

#define IBR_CHECK(expr)                                            \
  do {                                                             \
    auto ibr_status_ = (expr);                                     \
    if (!ibr_status_) return std::unexpected(ibr_status_.error()); \
  } while (0)
