#include "HeadlessContext.h"

#include <dlfcn.h>

#include <cstdlib>
#include <stdexcept>
#include <vector>

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/osmesa.h>

namespace skg {
namespace {

// GL libraries are opened once and never closed: Mesa registers thread-local
// destructors on every thread that made a context current, and those run at
// thread exit, after a dlclose would have unmapped their code.
struct Library {
  void* handle = nullptr;
  explicit Library(const char* name) : handle(::dlopen(name, RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE)) {}
  template <class F>
  F sym(const char* name) const {
    return reinterpret_cast<F>(::dlsym(handle, name));
  }
};

std::string contextDescription(const char* backend, const gl::ProcLoader& load) {
  auto getString = reinterpret_cast<PFNGLGETSTRINGPROC>(load("glGetString"));
  if (!getString) return backend;
  auto str = [&](GLenum e) {
    const GLubyte* s = getString(e);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  return std::string(backend) + ": OpenGL " + str(GL_VERSION) + ", " + str(GL_RENDERER);
}

class EglContext final : public HeadlessContext {
public:
  EglContext() : lib_("libEGL.so.1") {
    if (!lib_.handle) throw std::runtime_error("libEGL.so.1 not found");
    getProc_ = lib_.sym<PFNEGLGETPROCADDRESSPROC>("eglGetProcAddress");
    auto getPlatformDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(getProc_("eglGetPlatformDisplayEXT"));
    initialize_ = lib_.sym<PFNEGLINITIALIZEPROC>("eglInitialize");
    auto bindApi = lib_.sym<PFNEGLBINDAPIPROC>("eglBindAPI");
    auto chooseConfig = lib_.sym<PFNEGLCHOOSECONFIGPROC>("eglChooseConfig");
    auto createContext = lib_.sym<PFNEGLCREATECONTEXTPROC>("eglCreateContext");
    makeCurrent_ = lib_.sym<PFNEGLMAKECURRENTPROC>("eglMakeCurrent");
    destroyContext_ = lib_.sym<PFNEGLDESTROYCONTEXTPROC>("eglDestroyContext");
    if (!getPlatformDisplay || !initialize_ || !bindApi || !chooseConfig || !createContext || !makeCurrent_)
      throw std::runtime_error("EGL lacks eglGetPlatformDisplayEXT or core entry points");
    display_ = getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major = 0, minor = 0;
    if (display_ == EGL_NO_DISPLAY || !initialize_(display_, &major, &minor))
      throw std::runtime_error("EGL surfaceless platform unavailable");
    if (!bindApi(EGL_OPENGL_API)) throw std::runtime_error("EGL cannot bind desktop OpenGL");
    // Surfaceless drawing needs no config (EGL_KHR_no_config_context); take
    // one when the driver offers it, else go without.
    const EGLint configAttribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config = EGL_NO_CONFIG_KHR;
    EGLint count = 0;
    if (!chooseConfig(display_, configAttribs, &config, 1, &count) || count < 1) config = EGL_NO_CONFIG_KHR;
    const EGLint ctxAttribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3, EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                 EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    context_ = createContext(display_, config, EGL_NO_CONTEXT, ctxAttribs);
    if (context_ == EGL_NO_CONTEXT) throw std::runtime_error("EGL: cannot create a 3.3 core context");
    makeCurrent();
  }
  ~EglContext() override {
    if (makeCurrent_) makeCurrent_(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (destroyContext_ && context_ != EGL_NO_CONTEXT) destroyContext_(display_, context_);
    // No eglTerminate: the platform display is one per process, shared by
    // every context on it; terminating it would pull the others' down.
  }
  void makeCurrent() override {
    if (!makeCurrent_(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) throw std::runtime_error("EGL: cannot make the context current");
  }
  void doneCurrent() override { makeCurrent_(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT); }
  gl::ProcLoader procLoader() const override {
    auto get = getProc_;
    return [get](const char* n) { return reinterpret_cast<void*>(get(n)); };
  }
  std::string description() const override { return contextDescription("EGL surfaceless", procLoader()); }

private:
  Library lib_;
  PFNEGLGETPROCADDRESSPROC getProc_ = nullptr;
  PFNEGLINITIALIZEPROC initialize_ = nullptr;
  PFNEGLMAKECURRENTPROC makeCurrent_ = nullptr;
  PFNEGLDESTROYCONTEXTPROC destroyContext_ = nullptr;
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
};

class OSMesaHeadless final : public HeadlessContext {
  using CreateAttribs = OSMesaContext (*)(const int*, OSMesaContext);
  using MakeCurrentFn = GLboolean (*)(OSMesaContext, void*, GLenum, GLsizei, GLsizei);
  using DestroyFn = void (*)(OSMesaContext);
  using GetProcFn = OSMESAproc (*)(const char*);

public:
  OSMesaHeadless() : lib_("libOSMesa.so.8") {
    if (!lib_.handle) throw std::runtime_error("libOSMesa.so.8 not found");
    auto create = lib_.sym<CreateAttribs>("OSMesaCreateContextAttribs");
    makeCurrent_ = lib_.sym<MakeCurrentFn>("OSMesaMakeCurrent");
    destroy_ = lib_.sym<DestroyFn>("OSMesaDestroyContext");
    getProc_ = lib_.sym<GetProcFn>("OSMesaGetProcAddress");
    if (!create || !makeCurrent_ || !getProc_) throw std::runtime_error("libOSMesa lacks OSMesaCreateContextAttribs");
    const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
    context_ = create(attribs, nullptr);
    if (!context_) throw std::runtime_error("OSMesa: cannot create a 3.3 core context");
    makeCurrent();
  }
  ~OSMesaHeadless() override {
    if (destroy_ && context_) destroy_(context_);
  }
  // The renderer draws into its own framebuffer objects; OSMesa's buffer is a 1x1 placeholder.
  void makeCurrent() override {
    if (!makeCurrent_(context_, buffer_.data(), GL_UNSIGNED_BYTE, 1, 1)) throw std::runtime_error("OSMesa: cannot make the context current");
  }
  void doneCurrent() override {}
  gl::ProcLoader procLoader() const override {
    auto get = getProc_;
    return [get](const char* n) { return reinterpret_cast<void*>(get(n)); };
  }
  std::string description() const override { return contextDescription("OSMesa", procLoader()); }

private:
  Library lib_;
  MakeCurrentFn makeCurrent_ = nullptr;
  DestroyFn destroy_ = nullptr;
  GetProcFn getProc_ = nullptr;
  OSMesaContext context_ = nullptr;
  std::vector<unsigned char> buffer_ = std::vector<unsigned char>(16, 0);
};

}  // namespace

GLBackend glBackendFromName(const std::string& name) {
  if (name == "auto" || name.empty()) return GLBackend::Auto;
  if (name == "egl") return GLBackend::Egl;
  if (name == "osmesa") return GLBackend::OSMesa;
  throw std::invalid_argument("unknown GL backend '" + name + "' (auto, egl, osmesa)");
}

std::unique_ptr<HeadlessContext> createHeadlessContext(GLBackend backend) {
  if (backend == GLBackend::Auto)
    if (const char* env = std::getenv("SKINGRAPH_GL_BACKEND"); env && *env) backend = glBackendFromName(env);
  std::string errors;
  if (backend == GLBackend::Auto || backend == GLBackend::Egl) {
    try {
      return std::make_unique<EglContext>();
    } catch (const std::exception& e) {
      errors += std::string("EGL: ") + e.what();
      if (backend == GLBackend::Egl) throw std::runtime_error("no headless OpenGL context: " + errors);
    }
  }
  try {
    return std::make_unique<OSMesaHeadless>();
  } catch (const std::exception& e) {
    errors += (errors.empty() ? "" : "; ") + std::string("OSMesa: ") + e.what();
  }
  throw std::runtime_error("no headless OpenGL context (" + errors + "): install libegl-mesa0 or libosmesa6");
}

}  // namespace skg
