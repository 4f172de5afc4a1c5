#include "GLFunctions.h"

#include <stdexcept>

namespace skg::gl {

void Functions::load(const ProcLoader& getProc) {
#define SKG_GL_LOAD(type, name)                                                                  \
  name = reinterpret_cast<type>(getProc("gl" #name));                                            \
  if (!name) throw std::runtime_error("OpenGL entry point gl" #name " is missing: a 3.3 core context is needed");
  SKG_GL_FUNCTIONS(SKG_GL_LOAD)
#undef SKG_GL_LOAD
}

}  // namespace skg::gl
