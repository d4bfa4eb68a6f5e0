# Blender's own BVH importer on a file, headless: prints (as JSON, to the file named) the world
# position of every bone's head, at the given file frames, in the file's axes (Y up) and units.
#   blender -b --factory-startup --python joint_heads.py -- IN.bvh OUT.json FRAME [FRAME ...]
import json
import sys

import bpy
import io_anim_bvh.import_bvh as importer

# Debian 12's Blender 3.4 runs on Python 3.11, where the importer's open(path, 'rU') is an error
# (the 'U' mode was removed): its module gets an open() that drops the 'U', nothing else changed.
_open = open
importer.open = lambda file, mode="r", *a, **k: _open(file, mode.replace("U", ""), *a, **k)

args = sys.argv[sys.argv.index("--") + 1:]
path, out, frames = args[0], args[1], [int(f) for f in args[2:]]
bpy.ops.wm.read_factory_settings(use_empty=True)
# The importer's defaults, made explicit: the file's Euler orders, metres as written, file frame 0
# at scene frame 1, one key per file frame, Y up turned to Blender's Z up.
bpy.ops.import_anim.bvh(filepath=path, global_scale=1.0, rotate_mode='NATIVE', frame_start=1,
                        use_fps_scale=False, update_scene_fps=False, update_scene_duration=True,
                        axis_forward='-Z', axis_up='Y')
armature = next(o for o in bpy.context.scene.objects if o.type == 'ARMATURE')
heads = {}
for frame in frames:
    bpy.context.scene.frame_set(frame + 1)
    pose = {}
    for bone in armature.pose.bones:
        h = armature.matrix_world @ bone.head
        pose[bone.name] = [h.x, h.z, -h.y]  # Blender (x, y, z) is the file's (x, -z, y)
    heads[str(frame)] = pose
with open(out, "w") as f:
    json.dump({"version": bpy.app.version_string, "heads": heads}, f)
