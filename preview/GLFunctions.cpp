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

void uploadFloatTable(const Functions& gl, unsigned& texture, GLenum unit, int width, int height, const float* rgba) {
  if (!texture) gl.GenTextures(1, &texture);
  gl.ActiveTexture(unit);
  gl.BindTexture(GL_TEXTURE_2D, texture);
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 4);
  gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, width, height, 0, GL_RGBA, GL_FLOAT, rgba);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  gl.ActiveTexture(GL_TEXTURE0);
}

void uploadFloatTable3D(const Functions& gl, unsigned& texture, GLenum unit, int width, int height, int depth, const float* rgba) {
  if (!texture) gl.GenTextures(1, &texture);
  gl.ActiveTexture(unit);
  gl.BindTexture(GL_TEXTURE_3D, texture);
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 4);
  gl.TexImage3D(GL_TEXTURE_3D, 0, GL_RGBA32F, width, height, depth, 0, GL_RGBA, GL_FLOAT, rgba);
  gl.TexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  gl.TexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  for (const GLenum wrap : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R}) gl.TexParameteri(GL_TEXTURE_3D, wrap, GL_CLAMP_TO_EDGE);
  gl.ActiveTexture(GL_TEXTURE0);
}

unsigned buildProgram(const Functions& gl, const std::string& vertexSource, const std::string& fragmentSource) {
  auto compile = [&](GLenum type, const std::string& src) {
    const GLuint sh = gl.CreateShader(type);
    const char* text = src.c_str();
    gl.ShaderSource(sh, 1, &text, nullptr);
    gl.CompileShader(sh);
    GLint ok = 0;
    gl.GetShaderiv(sh, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      char log[4096];
      gl.GetShaderInfoLog(sh, sizeof log, nullptr, log);
      gl.DeleteShader(sh);
      throw std::runtime_error(std::string("preview shader does not compile: ") + log);
    }
    return sh;
  };
  const GLuint vs = compile(GL_VERTEX_SHADER, vertexSource);
  GLuint fs = 0;
  try {
    fs = compile(GL_FRAGMENT_SHADER, fragmentSource);
  } catch (...) {
    gl.DeleteShader(vs);
    throw;
  }
  const GLuint id = gl.CreateProgram();
  gl.AttachShader(id, vs);
  gl.AttachShader(id, fs);
  gl.LinkProgram(id);
  gl.DeleteShader(vs);
  gl.DeleteShader(fs);
  GLint ok = 0;
  gl.GetProgramiv(id, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096];
    gl.GetProgramInfoLog(id, sizeof log, nullptr, log);
    gl.DeleteProgram(id);
    throw std::runtime_error(std::string("preview program does not link: ") + log);
  }
  return id;
}

}  // namespace skg::gl
