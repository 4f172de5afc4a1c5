#include "ProcessResources.h"

#include <OpenEXR/IlmThreadPool.h>

#include "render/RenderSession.h"

namespace skg {

void releaseProcessResources() {
  RenderSession::instance().release();
  // Zero threads joins the pool's workers; a later EXR read or write starts
  // them again (OpenImageIO sets the count on each file it opens).
  IlmThread::ThreadPool::globalThreadPool().setNumThreads(0);
}

}  // namespace skg
