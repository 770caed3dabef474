"""Builds levels/blender-gallery.glb in Blender from the shipped models, the
way docs/authoring-gltf.md describes: objects with custom properties for
the portals and the mirror, scene custom properties for the level keys, a
point light, a camera, and the glTF exporter with Include > Custom
Properties, +Y Up and Lighting Mode: Raw.

    blender -b --factory-startup --python scripts/blender/portal_level.py -- levels/blender-gallery.glb

Positions below are in glTF's frame (x right, y up, z toward the viewer),
the frame raygate speaks for a glTF level; g() turns them into Blender's
Z-up frame, which the exporter's +Y Up turns back.
"""

import math
import os
import sys

import bpy
from mathutils import Vector

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MODELS = os.path.join(ROOT, "levels", "models")


def g(x, y, z):
    """A glTF point or offset in Blender's frame."""
    return (x, -z, y)


def g_scale(sx, sy, sz):
    """A glTF object-space scale in Blender's frame (axes permuted)."""
    return (sx, sz, sy)


def material(name, rgb):
    m = bpy.data.materials.new(name)
    m.use_nodes = True
    m.node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value = (*rgb, 1.0)
    return m


def model(file, name):
    """Imports levels/models/<file>.obj as one object holding the mesh in
    Blender's frame (the importer's Y-up to Z-up turn applied to the data)."""
    bpy.ops.object.select_all(action="DESELECT")
    bpy.ops.wm.obj_import(filepath=os.path.join(MODELS, file + ".obj"),
                          forward_axis="NEGATIVE_Z", up_axis="Y")
    obj = bpy.context.selected_objects[0]
    bpy.context.view_layer.objects.active = obj
    bpy.ops.object.transform_apply(location=True, rotation=True, scale=True)
    obj.name = name
    obj.data.name = file
    obj.data.materials.clear()
    return obj


def place(obj, at, yaw_deg=0.0, scale=(1, 1, 1), colour=None, smooth=False):
    if smooth:
        bpy.ops.object.select_all(action="DESELECT")
        obj.select_set(True)
        bpy.context.view_layer.objects.active = obj
        bpy.ops.object.shade_smooth()
    obj.location = g(*at)
    # A turn about glTF's +Y is one about Blender's +Z.
    obj.rotation_euler = (0.0, 0.0, math.radians(yaw_deg))
    obj.scale = g_scale(*scale)
    if colour is not None:
        obj.data.materials.append(colour)
    return obj


def twin(obj, name):
    """Another object sharing obj's mesh: one mesh, two instances."""
    copy = obj.copy()
    copy.name = name
    bpy.context.collection.objects.link(copy)
    return copy


def build():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    white = material("white", (0.8, 0.8, 0.8))
    # The room of levels/gun-room.txt, in glTF's frame.
    place(model("planeup", "Floor"), (0, 0, 0), scale=(6, 1, 4), colour=material("floor", (0.6, 0.6, 0.55)))
    place(model("plannedown", "Ceiling"), (0, 4, 0), scale=(6, 1, 4), colour=white)
    place(model("planeright", "WallLeft"), (-6, 2, 0), scale=(1, 2, 4), colour=material("red", (0.8, 0.3, 0.3)))
    place(model("planeleft", "WallRight"), (6, 2, 0), scale=(1, 2, 4), colour=material("green", (0.3, 0.8, 0.3)))
    place(model("planeback", "WallFront"), (0, 2, -4), scale=(6, 2, 1), colour=material("blue", (0.3, 0.3, 0.8)))
    place(model("planeforward", "WallBack"), (0, 2, 4), scale=(6, 2, 1), colour=material("yellow", (0.8, 0.8, 0.3)))
    place(model("cube", "Pedestal"), (-2, 0.5, -1.5), scale=(0.5, 0.5, 0.5), colour=white)
    place(model("spot", "Cow"), (-2, 1.6, -1.5), yaw_deg=30, scale=(0.8, 0.8, 0.8), colour=material("cow", (0.9, 0.9, 0.9)), smooth=True)
    place(model("teapot", "Teapot"), (2, 0, -1.5), yaw_deg=-20, scale=(0.3, 0.3, 0.3), colour=material("orange", (0.9, 0.5, 0.2)), smooth=True)
    place(model("sphere", "Ball"), (0.5, 0.6, 0.8), scale=(0.6, 0.6, 0.6), colour=material("clay", (0.75, 0.6, 0.5)), smooth=True)
    mirror = place(model("planeforward", "Mirror"), (0, 1.8, -3.95), scale=(1.5, 1.2, 1), colour=white)
    mirror["mirror"] = 0.85
    # Two portals sharing one mesh: A on the left wall facing +X, B on the
    # right wall facing -X (the quad faces its object -Z).
    a = place(model("portalquad", "PortalA"), (-5.95, 1.5, 0), yaw_deg=-90, scale=(1.6, 2.4, 1),
              colour=material("portal", (0.9, 0.9, 1.0)))
    b = place(twin(a, "PortalB"), (5.95, 1.5, 0), yaw_deg=90, scale=(1.6, 2.4, 1))
    a["portal"] = 1
    a["link"] = "PortalB"
    a["mapping"] = "doorway"
    a["tint"] = 0.3
    b["portal"] = 1
    b["tint"] = 0.3
    for name, at, energy in [("Lamp", (0, 3.5, 0), 1.0), ("Fill", (0, 3.5, 3), 0.5)]:
        data = bpy.data.lights.new(name, type="POINT")
        # Lighting Mode: Raw exports the energy unchanged: 1 W is white.
        data.energy = energy
        lamp = bpy.data.objects.new(name, data)
        bpy.context.collection.objects.link(lamp)
        lamp.location = g(*at)
    cam_data = bpy.data.cameras.new("Camera")
    cam_data.sensor_fit = "VERTICAL"
    cam_data.angle_y = math.radians(60)
    cam = bpy.data.objects.new("Camera", cam_data)
    bpy.context.collection.objects.link(cam)
    eye, target = Vector(g(4.0, 1.7, 2.8)), Vector(g(-5.9, 1.5, -0.3))
    cam.location = eye
    cam.rotation_euler = (target - eye).to_track_quat("-Z", "Y").to_euler()
    scene = bpy.context.scene
    scene.camera = cam
    scene.render.resolution_x, scene.render.resolution_y = 1280, 720
    scene["ambient"] = 0.12
    scene["fog"] = "0.05,0.05,0.08"
    scene["light_hops"] = 1
    scene.name = "blender-gallery"


def export(path):
    bpy.ops.export_scene.gltf(
        filepath=path,
        export_format="GLB",
        export_extras=True,          # Include > Custom Properties
        export_yup=True,             # Transform > +Y Up
        export_lights=True,          # Include > Punctual Lights
        export_cameras=True,         # Include > Cameras
        convert_lighting_mode="RAW",  # Lighting > Lighting Mode: Raw
        export_texcoords=False,
        export_normals=True,
    )


if __name__ == "__main__":
    args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    out = os.path.abspath(args[0]) if args else os.path.join(ROOT, "levels", "blender-gallery.glb")
    build()
    export(out)
    print("wrote", out)
