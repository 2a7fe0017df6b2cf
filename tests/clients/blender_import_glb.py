# Run inside Blender (blender -b --factory-startup --python-exit-code 1 --python THIS -- FILE.glb):
# imports a tubule .glb with Blender's own glTF importer and prints what Blender made of it:
#   TUBULE objects=<mesh objects> keyframes=<sorted distinct keyframe counts per F-curve>
#   cameras=<camera objects> camera_keys=<keyframes of the first camera's location, 0 if still>
#   frame_range=<a>:<b> visible=<per keyframe: objects without a scale curve plus those whose scale key
#   there is not 0>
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
# Instances that come and go have a scale curve (0 while absent); keys line up across curves (one per
# exported frame), so key i of every curve is frame i.
always, visible = 0, None
for o in meshes:
    ad = o.animation_data
    scale = [fc for fc in ad.action.fcurves if fc.data_path == "scale" and fc.array_index == 0] if ad and ad.action else []
    if not scale:
        always += 1
        continue
    keys = [k.co[1] for k in scale[0].keyframe_points]
    if visible is None:
        visible = [0] * len(keys)
    for i, v in enumerate(keys):
        visible[i] += 1 if v > 0.0 else 0
visible = [always + v for v in visible] if visible is not None else [always]
cameras = [o for o in bpy.data.objects if o.type == "CAMERA"]
camera_keys = 0
if cameras and cameras[0].animation_data and cameras[0].animation_data.action:
    camera_keys = max((len(fc.keyframe_points) for fc in cameras[0].animation_data.action.fcurves
                       if fc.data_path == "location"), default=0)
print("TUBULE objects=%d keyframes=%s cameras=%d camera_keys=%d frame_range=%s:%s visible=%s"
      % (len(meshes), sorted(counts), len(cameras), camera_keys, lo, hi, ",".join(map(str, visible))))
