// The one place that includes OpenGL headers. Core profile entry points are linked directly
// from Mesa's libOSMesa (GL_GLEXT_PROTOTYPES), except those it does not export, which the
// context backend looks up when it creates a context (below).
#pragma once

#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES 1
#endif
#include <GL/gl.h>
#include <GL/glext.h>

namespace ibr::gl {

// Looked up by create_context() (gl/context.hpp); valid once a context exists.
extern PFNGLCLIPCONTROLPROC clip_control;

}  // namespace ibr::gl
