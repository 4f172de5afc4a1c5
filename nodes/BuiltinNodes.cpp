#include "BuiltinNodes.h"

#include "LoadImageNode.h"
#include "assembly/CurveSplineNode.h"
#include "assembly/RegionMaskNode.h"
#include "capture/FlattenNode.h"
#include "capture/PhotoSetNode.h"
#include "capture/PhotometricStereoNode.h"
#include "capture/PickPhotoNode.h"
#include "capture/VirtualMoldNode.h"
#include "export/TangentSpaceBakeNode.h"
#include "maps/HeightFromNormalsNode.h"
#include "maps/NormalBlendNode.h"
#include "maps/NormalStrengthNode.h"
#include "maps/MixByMaskNode.h"
#include "maps/LevelsNode.h"
#include "maps/ResizeNode.h"
#include "maps/ChannelPackNode.h"
#include "maps/ChannelExtractNode.h"
#include "mesh/DefaultHeadNode.h"
#include "mesh/LoadMeshNode.h"
#include "mesh/SaveMeshNode.h"
#include "mesh/TangentBakeNode.h"
#include "render/LafortuneViewNode.h"
#include "synthesis/SynthesizeNode.h"
#include "synthesis/TextureStatsNode.h"
#include "LoadNormalMapNode.h"
#include "SaveImageNode.h"

namespace skg {

void registerBuiltinNodes(NodeRegistry& registry) {
  registry.add(makeLoadImageNode());
  registry.add(makeLoadNormalMapNode());
  registry.add(makeSaveImageNode());
  registry.add(makePhotoSetNode());
  registry.add(makeVirtualMoldNode());
  registry.add(makePhotometricStereoNode());
  registry.add(makeFlattenNode());
  registry.add(makePickPhotoNode());
  registry.add(makeSynthesizeNode());
  registry.add(makeTextureStatsNode());
  registry.add(makeDefaultHeadNode());
  registry.add(makeLoadMeshNode());
  registry.add(makeTangentBakeNode());
  registry.add(makeSaveMeshNode());
  registry.add(makeTangentSpaceBakeNode());
  registry.add(makeHeightFromNormalsNode());
  registry.add(makeNormalBlendNode());
  registry.add(makeNormalStrengthNode());
  registry.add(makeMixByMaskNode());
  registry.add(makeLevelsNode());
  registry.add(makeResizeNode());
  registry.add(makeChannelPackNode());
  registry.add(makeChannelExtractNode());
  registry.add(makeLafortuneViewNode());
  registry.add(makeRegionMaskNode());
  registry.add(makeRegionSelectNode());
  registry.add(makeCurveSplineNode());
}

}  // namespace skg
