// GLSL programs: compile and link with the driver's log in the error.
#pragma once

#include <string>

#include "core/result.hpp"
#include "gl/gl.hpp"

namespace ibr::gl {

// Owns a linked program; deletes it on destruction.
class Program {
 public:
  Program() = default;
  explicit Program(GLuint id) : id_(id) {}
  Program(Program&& o) noexcept : id_(o.id_) { o.id_ = 0; }
  Program& operator=(Program&& o) noexcept;
  ~Program();
  GLuint id() const { return id_; }
  GLint uniform(const char* name) const { return glGetUniformLocation(id_, name); }

 private:
  GLuint id_ = 0;
};

// `defines` is inserted after the #version line of both stages (e.g. "#define AOV_IDS 1\n").
Result<Program> build_program(const std::string& vertex, const std::string& fragment,
                              const std::string& defines = "");

}  // namespace ibr::gl
