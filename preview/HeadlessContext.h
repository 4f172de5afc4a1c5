#pragma once
// An OpenGL 3.3 core context without a display, for skingraph-cook, tests
// and render farms: EGL surfaceless (EGL_PLATFORM_SURFACELESS_MESA; what GPU
// machines and Mesa >= 25.1 offer) or OSMesa (Mesa's software context,
// removed from Mesa 25.1 on). Both are opened at run time (dlopen), so no
// program links a GL library it may not use, and one process loads one.

#include <memory>
#include <string>

#include "GLFunctions.h"

namespace skg {

enum class GLBackend { Auto, Egl, OSMesa };
GLBackend glBackendFromName(const std::string& name);  // auto | egl | osmesa; throws std::invalid_argument

class HeadlessContext {
public:
  virtual ~HeadlessContext() = default;
  virtual void makeCurrent() = 0;
  virtual void doneCurrent() = 0;
  virtual gl::ProcLoader procLoader() const = 0;
  virtual std::string description() const = 0;  // backend, GL version and renderer
};

// Auto tries EGL, then OSMesa; the environment variable SKINGRAPH_GL_BACKEND
// (egl | osmesa) forces one, as does `backend`. Throws std::runtime_error
// saying what each backend answered when none works.
std::unique_ptr<HeadlessContext> createHeadlessContext(GLBackend backend = GLBackend::Auto);

}  // namespace skg
