# Runs inside Blender (blender -b --factory-startup --python-exit-code 3 --python THIS -- BVH OUT.json):
# imports BVH with the stock importer (bpy.ops.import_anim.bvh, default options, as a user's
# File > Import > Motion Capture would) and writes what Blender made of it as JSON, in
# Blender's own world frame (+Z up): the armature, its bones and parents, the action's
# keyframes, the scene range the importer set, and every bone's world head (and the tails of
# the bones that end in an End Site) at every animated frame. The C++ test judges it.
import json
import sys

import bpy
from io_anim_bvh import import_bvh

args = sys.argv[sys.argv.index("--") + 1:]
bvh_path, out_path = args[0], args[1]

# factory-startup's scene holds a cube, a camera and a light: remove them so that what is left
# is only what the import made.
for obj in list(bpy.data.objects):
    bpy.data.objects.remove(obj)


def import_file():
    return bpy.ops.import_anim.bvh(filepath=bvh_path, update_scene_duration=True)


# Debian 12's blender 3.4.1 runs its add-ons on the system Python 3.11, and its importer opens
# the file with mode 'rU', which Python 3.11 refuses ("ValueError: invalid mode: 'rU'") for
# every BVH file. 'U' has meant nothing since Python 3.0 (text mode is universal-newline), so
# dropping it changes nothing else: the importer then runs exactly as on a Python 3.10 build.
# Applied only after that exact failure, and reported, so a fixed Blender runs untouched.
rU_shim = False
try:
    result = import_file()
except RuntimeError as e:
    if "invalid mode: 'rU'" not in str(e):
        raise
    print("blender_import_bvh: the stock importer failed with \"ValueError: invalid mode: 'rU'\" "
          "(Python %s); retrying with 'U' dropped from open()'s mode" % sys.version.split()[0])
    import builtins
    _open = builtins.open

    def open_without_U(file, mode="r", *a, **k):
        return _open(file, mode.replace("U", "") if isinstance(mode, str) else mode, *a, **k)

    builtins.open = open_without_U
    rU_shim = True
    result = import_file()

# Blender's own parse of the file (the importer's reader): the header's "Frames:" and the
# motion rows it read (anim_data starts with one rest entry of its own, which the armature
# builder skips: Blender frame 1 is motion row 0).
nodes, frame_time_s, header_frames = import_bvh.read_bvh(bpy.context, bvh_path)
motion_rows = len(next(iter(nodes.values())).anim_data) - 1

scene = bpy.context.scene
armatures = [o for o in scene.objects if o.type == "ARMATURE"]
out = {
    "blender_version": bpy.app.version_string,
    "python_version": sys.version.split()[0],
    "rU_shim": rU_shim,
    "operator_result": sorted(result),
    "header_frames": header_frames,
    "motion_rows": motion_rows,
    "frame_time_s": frame_time_s,
    "scene_frame_end": scene.frame_end,
    "objects": [o.name for o in scene.objects],
    "armatures": [o.name for o in armatures],
}
if len(armatures) == 1:
    arm = armatures[0]
    bones = list(arm.data.bones)
    out["bones"] = [{"name": b.name, "parent": b.parent.name if b.parent else None,
                     "children": len(b.children)} for b in bones]
    action = arm.animation_data.action if arm.animation_data else None
    if action is not None:
        out["action_frame_range"] = list(action.frame_range)
        out["keyframes_per_curve"] = sorted({len(c.keyframe_points) for c in action.fcurves})
        out["curves"] = len(action.fcurves)
        first, last = int(action.frame_range[0]), int(action.frame_range[1])
        frames = []
        for f in range(first, last + 1):
            scene.frame_set(f)
            world = arm.matrix_world
            heads = {pb.name: list(world @ pb.head) for pb in arm.pose.bones}
            # A bone without children ends where its End Site is.
            tails = {pb.name: list(world @ pb.tail) for pb in arm.pose.bones if not pb.children}
            frames.append({"frame": f, "heads": heads, "tails": tails})
        out["frames"] = frames

with open(out_path, "w") as f:
    json.dump(out, f)
print("blender_import_bvh: Blender %s imported %s: %d motion rows, armatures %s"
      % (bpy.app.version_string, bvh_path, motion_rows, out["armatures"]))
