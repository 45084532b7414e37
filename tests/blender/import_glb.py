"""Blender imports actorkit's animated glb files with their skins (issue #11): run by `make test`
with Blender as a Python module (`bpy`, installed by the Makefile into target/bpy).

For each model: `actorkit animate MODEL --motion walk` writes a glb; Blender's own glTF importer
reads it; the test checks the armature has the skin's joints, every skinned vertex's weights sum
to 1, the smooth-skinned whole-limb chunks import with blended weights (vertices under two
joints and more), the walk imports as an action of the right length, and the skin moves the
mesh when the action plays.
"""

import json
import os
import struct
import subprocess
import sys
import tempfile
import unittest

import bpy

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
BIN = os.path.join(ROOT, "target", "release", "actorkit")
ASSETS = os.path.abspath(os.path.join(ROOT, "..", "shared", "assets"))
SECONDS, FPS = 3, 30

# Each model, and whether its glb has smooth-skinned chunks (whole-limb legs and arms with
# inferred knees and elbows).
MODELS = [
    (os.path.join(ROOT, "examples", "mannequin.3ds"), False),
    (os.path.join(ASSETS, "gltf", "RobotExpressive.glb"), False),
    (os.path.join(ASSETS, "corpus", "kenney_platformer_character.glb"), True),
    (os.path.join(ASSETS, "corpus", "kenney_minidungeon_orc.obj"), True),
]


def glb_json(path):
    """The JSON chunk of a glb."""
    with open(path, "rb") as f:
        data = f.read()
    length, kind = struct.unpack_from("<II", data, 12)
    assert kind == 0x4E4F534A, "first chunk is JSON"
    return json.loads(data[20 : 20 + length])


def evaluated_positions(obj):
    """The mesh's vertex positions as the armature deforms it at the current frame."""
    depsgraph = bpy.context.evaluated_depsgraph_get()
    mesh = obj.evaluated_get(depsgraph).to_mesh()
    out = [tuple(obj.matrix_world @ v.co) for v in mesh.vertices]
    obj.evaluated_get(depsgraph).to_mesh_clear()
    return out


class BlenderImportsTheSkin(unittest.TestCase):
    def check(self, model, smooth):
        if not os.path.exists(model):
            if os.environ.get("CI") == "true":
                self.fail(f"asset {model} is missing under CI")
            self.skipTest(f"asset {model} is missing; see shared/assets/README.md")
        out = os.path.join(tempfile.mkdtemp(prefix="actorkit-blender-"), "walk.glb")
        subprocess.run(
            [BIN, "animate", model, "--motion", "walk", "--seconds", str(SECONDS), "--out", out],
            check=True,
            capture_output=True,
        )
        gltf = glb_json(out)
        joints = len(gltf["skins"][0]["joints"])

        bpy.ops.wm.read_factory_settings(use_empty=True)
        # The importer turns seconds into frames at the scene's rate.
        bpy.context.scene.render.fps = FPS
        bpy.ops.import_scene.gltf(filepath=out)
        armatures = [o for o in bpy.data.objects if o.type == "ARMATURE"]
        self.assertEqual(len(armatures), 1, "one armature")
        armature = armatures[0]
        self.assertEqual(len(armature.data.bones), joints, "a bone for each joint of the skin")

        skinned = [
            o for o in bpy.data.objects if o.type == "MESH" and any(m.type == "ARMATURE" for m in o.modifiers)
        ]
        self.assertGreater(len(skinned), 0, "skinned meshes")
        bone_names = {b.name for b in armature.data.bones}
        blended = 0
        for o in skinned:
            groups = {g.index: g.name for g in o.vertex_groups}
            self.assertTrue(set(groups.values()) <= bone_names, f"{o.name}: groups are bones")
            for v in o.data.vertices:
                weights = [g.weight for g in v.groups if g.weight > 0]
                self.assertAlmostEqual(sum(weights), 1.0, places=3, msg=f"{o.name} vertex {v.index}")
                blended += len(weights) > 1
        if smooth:
            self.assertGreater(blended, 50, "whole-limb chunks blend over their inferred joints")
        else:
            self.assertEqual(blended, 0, "rigid chunks: one joint a vertex")

        action = armature.animation_data.action
        self.assertIsNotNone(action, "the walk imports as an action")
        first, last = action.frame_range
        self.assertAlmostEqual(last - first, SECONDS * FPS - 1, delta=1.5)

        # The skin follows the walk: half a second in, the legs have moved the mesh.
        scene = bpy.context.scene
        scene.frame_set(int(first))
        before = [p for o in skinned for p in evaluated_positions(o)]
        scene.frame_set(int(first) + FPS // 2)
        after = [p for o in skinned for p in evaluated_positions(o)]
        moved = max(sum((a - b) ** 2 for a, b in zip(p, q)) ** 0.5 for p, q in zip(before, after))
        height = max(p[2] for p in before) - min(p[2] for p in before)
        self.assertGreater(moved, 0.05 * height, "the walk moves the skinned mesh")
        print(f"\n{os.path.basename(model)}: {joints} bones, {blended} blended vertices, moved {moved / height:.2f} of the height")
        self.assertTrue(all(abs(c) < 100 * height for p in after for c in p), "the skin stays in place")


for _model, _smooth in MODELS:
    _name = os.path.basename(_model).replace(".", "_")
    setattr(
        BlenderImportsTheSkin,
        f"test_{_name}",
        lambda self, m=_model, s=_smooth: self.check(m, s),
    )

if __name__ == "__main__":
    result = unittest.main(argv=[sys.argv[0], "-v"], exit=False).result
    sys.stdout.flush()
    sys.stderr.flush()
    # Straight out: bpy 4.2 can crash while the interpreter tears its module down.
    os._exit(0 if result.wasSuccessful() else 1)
