#pragma once
// The OpenGL 3.3 core entry points the renderer uses, loaded through
// whatever the host provides (OSMesa, EGL, Qt's context). Loading at run time
// is what lets the preview library link no GL provider of its own: the
// editor and the headless programs each bring theirs, and one process never
// loads two.

#include <functional>
#include <string>

#include <GL/glcorearb.h>

namespace skg::gl {

using ProcLoader = std::function<void*(const char* name)>;

struct Functions {
#define SKG_GL_FUNCTIONS(X)                                                                                          \
  X(PFNGLGETSTRINGPROC, GetString) X(PFNGLGETERRORPROC, GetError) X(PFNGLGETINTEGERVPROC, GetIntegerv)              \
  X(PFNGLVIEWPORTPROC, Viewport) X(PFNGLCLEARCOLORPROC, ClearColor) X(PFNGLCLEARPROC, Clear) X(PFNGLENABLEPROC, Enable) \
  X(PFNGLDISABLEPROC, Disable) X(PFNGLFINISHPROC, Finish) X(PFNGLREADPIXELSPROC, ReadPixels)                          \
  X(PFNGLPIXELSTOREIPROC, PixelStorei) X(PFNGLCREATESHADERPROC, CreateShader) X(PFNGLSHADERSOURCEPROC, ShaderSource)  \
  X(PFNGLCOMPILESHADERPROC, CompileShader) X(PFNGLGETSHADERIVPROC, GetShaderiv)                                      \
  X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog) X(PFNGLDELETESHADERPROC, DeleteShader)                              \
  X(PFNGLCREATEPROGRAMPROC, CreateProgram) X(PFNGLATTACHSHADERPROC, AttachShader) X(PFNGLLINKPROGRAMPROC, LinkProgram) \
  X(PFNGLGETPROGRAMIVPROC, GetProgramiv) X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)                            \
  X(PFNGLDELETEPROGRAMPROC, DeleteProgram) X(PFNGLUSEPROGRAMPROC, UseProgram)                                        \
  X(PFNGLBINDATTRIBLOCATIONPROC, BindAttribLocation) X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)             \
  X(PFNGLUNIFORM1IPROC, Uniform1i) X(PFNGLUNIFORM1FPROC, Uniform1f) X(PFNGLUNIFORM2FPROC, Uniform2f) X(PFNGLUNIFORM1FVPROC, Uniform1fv) X(PFNGLUNIFORM3FVPROC, Uniform3fv)               \
  X(PFNGLUNIFORM4FVPROC, Uniform4fv) X(PFNGLUNIFORMMATRIX4FVPROC, UniformMatrix4fv)                                  \
  X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays) X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)                          \
  X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays) X(PFNGLGENBUFFERSPROC, GenBuffers) X(PFNGLBINDBUFFERPROC, BindBuffer) \
  X(PFNGLBUFFERDATAPROC, BufferData) X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                                        \
  X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer) X(PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray)  \
  X(PFNGLDRAWELEMENTSPROC, DrawElements) X(PFNGLDRAWARRAYSPROC, DrawArrays) X(PFNGLUNIFORMMATRIX3FVPROC, UniformMatrix3fv) X(PFNGLDEPTHMASKPROC, DepthMask) X(PFNGLMULTIDRAWELEMENTSPROC, MultiDrawElements) X(PFNGLGENTEXTURESPROC, GenTextures) X(PFNGLBINDTEXTUREPROC, BindTexture)   \
  X(PFNGLDELETETEXTURESPROC, DeleteTextures) X(PFNGLTEXIMAGE2DPROC, TexImage2D) X(PFNGLTEXIMAGE3DPROC, TexImage3D) X(PFNGLTEXPARAMETERIPROC, TexParameteri) \
  X(PFNGLTEXPARAMETERFPROC, TexParameterf) X(PFNGLGENERATEMIPMAPPROC, GenerateMipmap) X(PFNGLACTIVETEXTUREPROC, ActiveTexture) \
  X(PFNGLGENFRAMEBUFFERSPROC, GenFramebuffers) X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer)                         \
  X(PFNGLDELETEFRAMEBUFFERSPROC, DeleteFramebuffers) X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, FramebufferRenderbuffer)    \
  X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, CheckFramebufferStatus) X(PFNGLGENRENDERBUFFERSPROC, GenRenderbuffers)          \
  X(PFNGLBINDRENDERBUFFERPROC, BindRenderbuffer) X(PFNGLDELETERENDERBUFFERSPROC, DeleteRenderbuffers)                \
  X(PFNGLRENDERBUFFERSTORAGEMULTISAMPLEPROC, RenderbufferStorageMultisample) X(PFNGLBLITFRAMEBUFFERPROC, BlitFramebuffer)
#define SKG_GL_DECLARE(type, name) type name = nullptr;
  SKG_GL_FUNCTIONS(SKG_GL_DECLARE)
#undef SKG_GL_DECLARE

  // Resolves every entry point; throws std::runtime_error naming the first missing one.
  void load(const ProcLoader& getProc);
};

// Uploads a width x height RGBA32F table into `texture` (made when 0) on
// texture unit `unit`: bilinear, no mipmaps, clamped at the edges (lookup
// tables whose domain ends at the edge texels' centres). Unit 0 is active after.
void uploadFloatTable(const Functions& gl, unsigned& texture, GLenum unit, int width, int height, const float* rgba);
// The same for a width x height x depth table (GL_TEXTURE_3D, trilinear).
void uploadFloatTable3D(const Functions& gl, unsigned& texture, GLenum unit, int width, int height, int depth, const float* rgba);

// Compiles and links a program from vertex and fragment sources; throws
// std::runtime_error with the driver's log when either fails.
unsigned buildProgram(const Functions& gl, const std::string& vertexSource, const std::string& fragmentSource);

}  // namespace skg::gl
