# Run by tests/nodes/test_export.cpp inside Debian's Blender (headless):
#   blender -b --factory-startup --python blender_loop_tangents.py -- IN.glb OUT.json
# Imports the glTF with Blender's own importer, asks Blender for its MikkTSpace
# tangents (mesh.calc_tangents) and writes, per face corner in face order, the
# position, UV, tangent and bitangent sign, converted back to glTF's frame
# (the importer turns glTF's +Y up into Blender's +Z up).
import json
import sys

import numpy

if not hasattr(numpy, "bool"):  # Blender 3.4's importer still uses np.bool (removed in numpy 1.24)
    numpy.bool = bool

import bpy  # noqa: E402

src, dst = sys.argv[sys.argv.index("--") + 1:][:2]
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=src)
meshes = [o for o in bpy.context.scene.objects if o.type == "MESH"]
if len(meshes) != 1:
    sys.exit("expected one mesh, found %d" % len(meshes))
obj = meshes[0]
mesh = obj.data
# The file's normals are custom split normals; computing them first makes
# calc_tangents use them, as Blender's renderers do (without it, it falls back
# to normals from the geometry).
mesh.calc_normals_split()
mesh.calc_tangents()
uv = mesh.uv_layers.active.data
world = obj.matrix_world


def gltf(v):  # Blender (x, y, z) -> glTF (x, z, -y)
    return [v.x, v.z, -v.y]


faces = []
for poly in mesh.polygons:
    corners = []
    for li in poly.loop_indices:
        loop = mesh.loops[li]
        p = world @ mesh.vertices[loop.vertex_index].co
        t = (world.to_3x3() @ loop.tangent).normalized()
        corners.append({"p": gltf(p), "uv": [uv[li].uv.x, uv[li].uv.y], "t": gltf(t), "sign": loop.bitangent_sign})
    faces.append(corners)
with open(dst, "w") as f:
    json.dump({"blender": bpy.app.version_string, "faces": faces}, f)
