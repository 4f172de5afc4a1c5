#include "ProcessResources.h"

#include "io/ImageCodec.h"
#include "render/RenderSession.h"

namespace skg {

void releaseProcessResources() {
  RenderSession::instance().release();
  // OpenEXR's pool exists only once the image codec is loaded.
  if (imageCodecLoaded()) imageCodec().releaseThreads();
}

}  // namespace skg
