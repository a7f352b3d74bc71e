#include "gl/program.hpp"

#include <vector>

namespace ibr::gl {
namespace {

std::string with_defines(const std::string& src, const std::string& defines) {
  std::size_t nl = src.find('\n');
  return nl == std::string::npos ? src : src.substr(0, nl + 1) + defines + src.substr(nl + 1);
}

Result<GLuint> compile(GLenum kind, const std::string& src) {
  GLuint s = glCreateShader(kind);
  const char* text = src.c_str();
  glShaderSource(s, 1, &text, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    GLint n = 0;
    glGetShaderiv(s, GL_INFO_LOG_LENGTH, &n);
    std::vector<char> log(std::max(n, 1));
    glGetShaderInfoLog(s, n, nullptr, log.data());
    glDeleteShader(s);
    return fail(std::string(kind == GL_VERTEX_SHADER ? "vertex" : "fragment") +
                " shader does not compile: " + log.data());
  }
  return s;
}

}  // namespace

Program& Program::operator=(Program&& o) noexcept {
  if (this != &o) {
    if (id_) glDeleteProgram(id_);
    id_ = o.id_;
    o.id_ = 0;
  }
  return *this;
}

Program::~Program() {
  if (id_) glDeleteProgram(id_);
}

Result<Program> build_program(const std::string& vertex, const std::string& fragment,
                              const std::string& defines) {
  IBR_TRY(vs, compile(GL_VERTEX_SHADER, with_defines(vertex, defines)));
  auto fs = compile(GL_FRAGMENT_SHADER, with_defines(fragment, defines));
  if (!fs) {
    glDeleteShader(vs);
    return std::unexpected(fs.error());
  }
  GLuint p = glCreateProgram();
  glAttachShader(p, vs);
  glAttachShader(p, *fs);
  glLinkProgram(p);
  glDeleteShader(vs);
  glDeleteShader(*fs);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint n = 0;
    glGetProgramiv(p, GL_INFO_LOG_LENGTH, &n);
    std::vector<char> log(std::max(n, 1));
    glGetProgramInfoLog(p, n, nullptr, log.data());
    glDeleteProgram(p);
    return fail(std::string("program does not link: ") + log.data());
  }
  return Program(p);
}

}  // namespace ibr::gl
