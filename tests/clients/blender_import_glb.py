# Run inside Blender (blender -b --factory-startup --python-exit-code 1 --python THIS -- FILE.glb):
# imports a tubule .glb with Blender's own glTF importer and prints what Blender made of it:
#   TUBULE objects=<mesh objects> keyframes=<sorted distinct keyframe counts per F-curve> frame_range=<a>:<b>
import sys

import bpy
import numpy

# Debian 12's Blender 3.4 glTF importer still uses numpy.bool, which Debian's numpy 1.24 removed
# (AttributeError in set_poly_smoothing); restore the alias it meant.
if not hasattr(numpy, "bool"):
    numpy.bool = numpy.bool_

path = sys.argv[sys.argv.index("--") + 1]
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=path)
meshes = [o for o in bpy.data.objects if o.type == "MESH"]
counts = set()
lo, hi = None, None
for o in meshes:
    ad = o.animation_data
    if ad is None or ad.action is None:
        continue
    for fc in ad.action.fcurves:
        counts.add(len(fc.keyframe_points))
        a, b = fc.range()
        lo = a if lo is None else min(lo, a)
        hi = b if hi is None else max(hi, b)
print("TUBULE objects=%d keyframes=%s frame_range=%s:%s" % (len(meshes), sorted(counts), lo, hi))
