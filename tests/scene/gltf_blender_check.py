# Imports a pianohands .glb into Blender and checks that the two armatures' keyed actions put
# every fingertip pad where `pianohands export --json` of the same motion says it is (within
# 1 mm) at three sampled frames, and that the keys go down where the table says they do.
# Usage: blender -b --python-exit-code 1 --python gltf_blender_check.py -- FILE.glb FILE.json
import json
import sys

import bpy

TOLERANCE_M = 1e-3
FINGERS = ["thumb", "index", "middle", "ring", "little"]


def main(glb, table):
    with open(table) as f:
        frames_table = json.load(f)
    fps = frames_table["config"]["fps"]
    frames = frames_table["frames"]
    joint_names = frames_table["joint_names"]

    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    # The importer turns seconds into frames at the scene's rate: sample k lands on frame k.
    scene.render.fps = int(round(fps))
    scene.render.fps_base = scene.render.fps / fps
    # The default shading crashes with Debian's numpy.
    bpy.ops.import_scene.gltf(filepath=glb, import_shading='SMOOTH')

    failures = []
    for prefix in ["L_", "R_"]:
        arma = bpy.data.objects.get(prefix + "arm")
        if arma is None or arma.type != 'ARMATURE':
            failures.append(f"no armature {prefix}arm")
            continue
        if not arma.animation_data or not arma.animation_data.action:
            failures.append(f"{prefix}arm has no action")
        bones = {b.name for b in arma.data.bones}
        expected = {prefix + n for n in joint_names} | {prefix + "base"}
        if bones != expected:
            failures.append(f"{prefix}arm bones differ: missing {sorted(expected - bones)}, "
                            f"extra {sorted(bones - expected)}")
    if failures:
        return failures

    worst = 0.0
    n = len(frames)
    for k in sorted({n // 4, n // 2, (3 * n) // 4}):
        scene.frame_set(k)
        bpy.context.view_layer.update()
        frame = frames[k]
        for side, prefix in [("left", "L_"), ("right", "R_")]:
            for i, finger in enumerate(FINGERS):
                pad = bpy.data.objects[prefix + finger + "_pad"]
                got = pad.matrix_world.translation
                x, y, z = frame[side]["fingertips_m"][str(i + 1)]
                # glTF is y-up, Blender z-up: (x, y, z) -> (x, -z, y).
                want = (x, -z, y)
                error = max(abs(got[a] - want[a]) for a in range(3))
                worst = max(worst, error)
                if error > TOLERANCE_M:
                    failures.append(f"frame {k} {prefix}{finger}_pad off by {error * 1e3:.3f} mm")
        for index, depression in enumerate(frame["keys"]):
            pitch = frames_table["key_pitches"][index]
            angle = bpy.data.objects[f"key_{pitch}"].matrix_world.to_euler().x
            if (depression > 0.05 and not angle > 0) or (depression == 0 and abs(angle) > 1e-5):
                failures.append(f"frame {k} key {pitch}: depression {depression}, angle {angle}")
    print(f"gltf_blender_check: worst pad error {worst * 1e3:.4f} mm over 3 frames")
    return failures


if __name__ == "__main__":
    args = sys.argv[sys.argv.index("--") + 1:]
    failures = main(args[0], args[1])
    for f in failures:
        print("FAIL: " + f)
    print("FAIL" if failures else "PASS")
    sys.exit(1 if failures else 0)
