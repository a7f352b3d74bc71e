// The one place that includes OpenGL headers, and the OpenGL entry points ibr uses. No
// library is linked for them: they are function pointers (ibr_glFoo, with glFoo defined as
// ibr_glFoo, so call sites read as plain GL, as with glad), filled by the context backend
// (gl/context.hpp) from its library's get-proc-address when the first context is created;
// before that they are null. Only the headers are needed to build: GL/glcorearb.h, or
// GL/gl.h and GL/glext.h, without prototypes.
// To use another GL function, add it to IBR_GL_FUNCTIONS (its signature from glcorearb.h).
#pragma once

#if __has_include(<GL/glcorearb.h>)
#include <GL/glcorearb.h>
#else
#include <GL/gl.h>
#include <GL/glext.h>
#endif

#ifndef APIENTRY
#define APIENTRY
#endif

// X(return type, name without the gl prefix, parameters)
#define IBR_GL_FUNCTIONS(X)                                                                        \
  X(void, ActiveTexture, (GLenum texture))                                                         \
  X(void, AttachShader, (GLuint program, GLuint shader))                                           \
  X(void, BindBuffer, (GLenum target, GLuint buffer))                                              \
  X(void, BindFramebuffer, (GLenum target, GLuint framebuffer))                                    \
  X(void, BindTexture, (GLenum target, GLuint texture))                                            \
  X(void, BindVertexArray, (GLuint array))                                                         \
  X(void, BlendFunc, (GLenum sfactor, GLenum dfactor))                                             \
  X(void, BufferData, (GLenum target, GLsizeiptr size, const void* data, GLenum usage))            \
  X(void, BufferStorage, (GLenum target, GLsizeiptr size, const void* data, GLbitfield flags))     \
  X(GLenum, CheckFramebufferStatus, (GLenum target))                                               \
  X(void, ClearBufferfv, (GLenum buffer, GLint drawbuffer, const GLfloat* value))                  \
  X(void, ClearBufferuiv, (GLenum buffer, GLint drawbuffer, const GLuint* value))                  \
  X(void, ClipControl, (GLenum origin, GLenum depth))                                              \
  X(void, CompileShader, (GLuint shader))                                                          \
  X(GLuint, CreateProgram, (void))                                                                 \
  X(GLuint, CreateShader, (GLenum type))                                                           \
  X(void, DeleteBuffers, (GLsizei n, const GLuint* buffers))                                       \
  X(void, DeleteFramebuffers, (GLsizei n, const GLuint* framebuffers))                             \
  X(void, DeleteProgram, (GLuint program))                                                         \
  X(void, DeleteShader, (GLuint shader))                                                           \
  X(void, DeleteTextures, (GLsizei n, const GLuint* textures))                                     \
  X(void, DeleteVertexArrays, (GLsizei n, const GLuint* arrays))                                   \
  X(void, DepthFunc, (GLenum func))                                                                \
  X(void, DepthMask, (GLboolean flag))                                                             \
  X(void, Disablei, (GLenum target, GLuint index))                                                 \
  X(void, DrawBuffers, (GLsizei n, const GLenum* bufs))                                            \
  X(void, DrawElements, (GLenum mode, GLsizei count, GLenum type, const void* indices))            \
  X(void, DrawElementsBaseVertex,                                                                  \
    (GLenum mode, GLsizei count, GLenum type, const void* indices, GLint basevertex))              \
  X(void, Enable, (GLenum cap))                                                                    \
  X(void, EnableVertexAttribArray, (GLuint index))                                                 \
  X(void, Enablei, (GLenum target, GLuint index))                                                  \
  X(void, Finish, (void))                                                                          \
  X(void, FramebufferTexture2D,                                                                    \
    (GLenum target, GLenum attachment, GLenum textarget, GLuint texture, GLint level))             \
  X(void, GenBuffers, (GLsizei n, GLuint * buffers))                                               \
  X(void, GenFramebuffers, (GLsizei n, GLuint * framebuffers))                                     \
  X(void, GenTextures, (GLsizei n, GLuint * textures))                                             \
  X(void, GenVertexArrays, (GLsizei n, GLuint * arrays))                                           \
  X(GLenum, GetError, (void))                                                                      \
  X(void, GetIntegerv, (GLenum pname, GLint * data))                                               \
  X(void, GetProgramInfoLog,                                                                       \
    (GLuint program, GLsizei bufSize, GLsizei * length, GLchar * infoLog))                         \
  X(void, GetProgramiv, (GLuint program, GLenum pname, GLint * params))                            \
  X(void, GetShaderInfoLog, (GLuint shader, GLsizei bufSize, GLsizei * length, GLchar * infoLog))  \
  X(void, GetShaderiv, (GLuint shader, GLenum pname, GLint * params))                              \
  X(const GLubyte*, GetString, (GLenum name))                                                      \
  X(GLint, GetUniformLocation, (GLuint program, const GLchar* name))                               \
  X(void, LinkProgram, (GLuint program))                                                           \
  X(void*, MapBufferRange, (GLenum target, GLintptr offset, GLsizeiptr length, GLbitfield access)) \
  X(void, PixelStorei, (GLenum pname, GLint param))                                                \
  X(void, PolygonMode, (GLenum face, GLenum mode))                                                 \
  X(void, ProvokingVertex, (GLenum mode))                                                          \
  X(void, ReadBuffer, (GLenum src))                                                                \
  X(void, ReadPixels,                                                                              \
    (GLint x, GLint y, GLsizei width, GLsizei height, GLenum format, GLenum type, void* pixels))   \
  X(void, ShaderSource,                                                                            \
    (GLuint shader, GLsizei count, const GLchar* const* string, const GLint* length))              \
  X(void, TexBuffer, (GLenum target, GLenum internalformat, GLuint buffer))                        \
  X(void, TexParameteri, (GLenum target, GLenum pname, GLint param))                               \
  X(void, TexStorage2D,                                                                            \
    (GLenum target, GLsizei levels, GLenum internalformat, GLsizei width, GLsizei height))         \
  X(void, TexSubImage2D,                                                                           \
    (GLenum target, GLint level, GLint xoffset, GLint yoffset, GLsizei width, GLsizei height,      \
     GLenum format, GLenum type, const void* pixels))                                              \
  X(void, Uniform1f, (GLint location, GLfloat v0))                                                 \
  X(void, Uniform1i, (GLint location, GLint v0))                                                   \
  X(void, Uniform2f, (GLint location, GLfloat v0, GLfloat v1))                                     \
  X(void, Uniform2ui, (GLint location, GLuint v0, GLuint v1))                                      \
  X(void, Uniform3f, (GLint location, GLfloat v0, GLfloat v1, GLfloat v2))                         \
  X(void, Uniform4f, (GLint location, GLfloat v0, GLfloat v1, GLfloat v2, GLfloat v3))             \
  X(void, UniformMatrix3fv,                                                                        \
    (GLint location, GLsizei count, GLboolean transpose, const GLfloat* value))                    \
  X(GLboolean, UnmapBuffer, (GLenum target))                                                       \
  X(void, UseProgram, (GLuint program))                                                            \
  X(void, VertexAttribIPointer,                                                                    \
    (GLuint index, GLint size, GLenum type, GLsizei stride, const void* pointer))                  \
  X(void, VertexAttribPointer,                                                                     \
    (GLuint index, GLint size, GLenum type, GLboolean normalized, GLsizei stride,                  \
     const void* pointer))                                                                         \
  X(void, Viewport, (GLint x, GLint y, GLsizei width, GLsizei height))

#define IBR_GL_DECLARE(ret, name, params)         \
  using PFN_ibr_gl##name = ret(APIENTRY*) params; \
  extern PFN_ibr_gl##name ibr_gl##name;
IBR_GL_FUNCTIONS(IBR_GL_DECLARE)
#undef IBR_GL_DECLARE

#define glActiveTexture ibr_glActiveTexture
#define glAttachShader ibr_glAttachShader
#define glBindBuffer ibr_glBindBuffer
#define glBindFramebuffer ibr_glBindFramebuffer
#define glBindTexture ibr_glBindTexture
#define glBindVertexArray ibr_glBindVertexArray
#define glBlendFunc ibr_glBlendFunc
#define glBufferData ibr_glBufferData
#define glBufferStorage ibr_glBufferStorage
#define glCheckFramebufferStatus ibr_glCheckFramebufferStatus
#define glClearBufferfv ibr_glClearBufferfv
#define glClearBufferuiv ibr_glClearBufferuiv
#define glClipControl ibr_glClipControl
#define glCompileShader ibr_glCompileShader
#define glCreateProgram ibr_glCreateProgram
#define glCreateShader ibr_glCreateShader
#define glDeleteBuffers ibr_glDeleteBuffers
#define glDeleteFramebuffers ibr_glDeleteFramebuffers
#define glDeleteProgram ibr_glDeleteProgram
#define glDeleteShader ibr_glDeleteShader
#define glDeleteTextures ibr_glDeleteTextures
#define glDeleteVertexArrays ibr_glDeleteVertexArrays
#define glDepthFunc ibr_glDepthFunc
#define glDepthMask ibr_glDepthMask
#define glDisablei ibr_glDisablei
#define glDrawBuffers ibr_glDrawBuffers
#define glDrawElements ibr_glDrawElements
#define glDrawElementsBaseVertex ibr_glDrawElementsBaseVertex
#define glEnable ibr_glEnable
#define glEnableVertexAttribArray ibr_glEnableVertexAttribArray
#define glEnablei ibr_glEnablei
#define glFinish ibr_glFinish
#define glFramebufferTexture2D ibr_glFramebufferTexture2D
#define glGenBuffers ibr_glGenBuffers
#define glGenFramebuffers ibr_glGenFramebuffers
#define glGenTextures ibr_glGenTextures
#define glGenVertexArrays ibr_glGenVertexArrays
#define glGetError ibr_glGetError
#define glGetIntegerv ibr_glGetIntegerv
#define glGetProgramInfoLog ibr_glGetProgramInfoLog
#define glGetProgramiv ibr_glGetProgramiv
#define glGetShaderInfoLog ibr_glGetShaderInfoLog
#define glGetShaderiv ibr_glGetShaderiv
#define glGetString ibr_glGetString
#define glGetUniformLocation ibr_glGetUniformLocation
#define glLinkProgram ibr_glLinkProgram
#define glMapBufferRange ibr_glMapBufferRange
#define glPixelStorei ibr_glPixelStorei
#define glPolygonMode ibr_glPolygonMode
#define glProvokingVertex ibr_glProvokingVertex
#define glReadBuffer ibr_glReadBuffer
#define glReadPixels ibr_glReadPixels
#define glShaderSource ibr_glShaderSource
#define glTexBuffer ibr_glTexBuffer
#define glTexParameteri ibr_glTexParameteri
#define glTexStorage2D ibr_glTexStorage2D
#define glTexSubImage2D ibr_glTexSubImage2D
#define glUniform1f ibr_glUniform1f
#define glUniform1i ibr_glUniform1i
#define glUniform2f ibr_glUniform2f
#define glUniform2ui ibr_glUniform2ui
#define glUniform3f ibr_glUniform3f
#define glUniform4f ibr_glUniform4f
#define glUniformMatrix3fv ibr_glUniformMatrix3fv
#define glUnmapBuffer ibr_glUnmapBuffer
#define glUseProgram ibr_glUseProgram
#define glVertexAttribIPointer ibr_glVertexAttribIPointer
#define glVertexAttribPointer ibr_glVertexAttribPointer
#define glViewport ibr_glViewport
