"""Renders a mesoscan capture folder with Blender's Cycles path tracer: an
independent physical reference for mesoscan's own renderer and decoders.

The scene is built from mesoscan's files in mesoscan's camera frame (OpenCV:
x right, y down, z forward, millimetres): each screen of setup.json an
emitting rectangle textured, pixel for pixel, with the pattern PNGs that
`mesoscan patterns` wrote, its values raised to the display's gamma; the
camera from K (no distortion); the sample a plane through the sample point,
or a mesh of a height map (the setup's sample frame, centred on the sample
point), with a Principled BSDF for a mirror, a rough metal or a plastic.

It writes pattern_NNNN.png (16-bit grey, linear in radiance), black.png and
white.png (screens off and fully on), manifest.json, the setup and model,
and truth/normals.npy (camera frame: the shading normal where a ray cast at
each pixel centre meets the sample; NaN where the pixel sees no sample).
`--truth-only` writes the truth alone, into an existing capture.

usage (Blender 3.4, Debian's `blender`):
  blender -b --factory-startup -P tools/blender_reference/render_capture.py -- \\
      --setup S.json --model M.xml --patterns DIR --out CAPTURE \\
      [--material mirror|metal|plastic] [--roughness R] [--albedo A] \\
      [--height-map H.npy --mm-per-pixel P] [--samples N] [--gamma G] \\
      [--exposure STOPS]
  blender -b --factory-startup -P tools/blender_reference/render_capture.py -- \\
      --truth-only --setup CAPTURE/setup.json --out CAPTURE \\
      [--height-map H.npy --mm-per-pixel P]
"""
import argparse
import json
import math
import os
import shutil
import sys

import bpy
import numpy as np
from mathutils import Vector


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--setup", required=True)
    p.add_argument("--model")
    p.add_argument("--patterns", help="folder of `mesoscan patterns` output")
    p.add_argument("--truth-only", action="store_true",
                   help="write truth/normals.npy into --out and render "
                        "nothing (the sample's arguments must be the "
                        "capture's)")
    p.add_argument("--out", required=True)
    p.add_argument("--material", default="mirror",
                   choices=["mirror", "metal", "plastic"])
    p.add_argument("--roughness", type=float, default=0.05,
                   help="GGX roughness (metal, plastic)")
    p.add_argument("--albedo", type=float, default=0.25,
                   help="plastic's diffuse albedo")
    p.add_argument("--height-map", help=".npy of heights in mm (H x W)")
    p.add_argument("--mm-per-pixel", type=float, default=0.05)
    p.add_argument("--samples", type=int, default=64,
                   help="Cycles samples per pixel")
    p.add_argument("--max-bounces", type=int, default=4,
                   help="Cycles bounces; 1 leaves out interreflection "
                        "(light reaching the camera off the sample twice)")
    p.add_argument("--gamma", type=float, default=2.2,
                   help="display gamma: emitted = (value / 255) ^ gamma")
    p.add_argument("--exposure", type=float, default=-0.5,
                   help="stops; 0 maps a white screen seen in a perfect "
                        "mirror to full scale")
    args = p.parse_args(argv)
    if not args.truth_only and not (args.model and args.patterns):
        p.error("--model and --patterns are needed to render")
    return args


def sample_frame(normal):
    """mesoscan's Setup::SampleFromCamera: rows x, y, z of the sample
    frame in the camera frame."""
    z = np.asarray(normal, float)
    x = np.array([1.0, 0, 0]) - z * z[0]
    if np.linalg.norm(x) < 1e-6:
        x = np.array([0, 1.0, 0]) - z * z[1]
    x /= np.linalg.norm(x)
    return np.stack([x, np.cross(z, x), z])


def new_scene(args, setup):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = args.samples
    scene.cycles.use_denoising = False
    scene.cycles.use_adaptive_sampling = False
    scene.cycles.seed = 0
    scene.cycles.pixel_filter_type = "BOX"
    scene.cycles.filter_width = 1.0
    scene.cycles.max_bounces = args.max_bounces
    scene.cycles.diffuse_bounces = min(1, args.max_bounces)
    scene.cycles.glossy_bounces = min(3, args.max_bounces)
    scene.cycles.transmission_bounces = 0
    scene.cycles.transparent_max_bounces = 0
    scene.cycles.blur_glossy = 0.0
    scene.cycles.caustics_reflective = True
    scene.cycles.sample_clamp_direct = 0.0
    scene.cycles.sample_clamp_indirect = 0.0
    cam = setup["camera"]
    scene.render.resolution_x = cam["width"]
    scene.render.resolution_y = cam["height"]
    scene.render.resolution_percentage = 100
    scene.render.image_settings.file_format = "PNG"
    scene.render.image_settings.color_mode = "BW"
    scene.render.image_settings.color_depth = "16"
    scene.render.dither_intensity = 0.0
    # Linear output: no view transform, no display encoding.
    scene.display_settings.display_device = "None"
    scene.view_settings.view_transform = "Standard"
    scene.view_settings.look = "None"
    scene.view_settings.exposure = args.exposure
    scene.view_settings.gamma = 1.0
    scene.sequencer_colorspace_settings.name = "Non-Color"
    world = bpy.data.worlds.new("black")
    world.use_nodes = True
    world.node_tree.nodes["Background"].inputs[1].default_value = 0.0
    scene.world = world
    return scene


def add_camera(scene, setup):
    cam = setup["camera"]
    k = np.array(cam["K"])
    if any(abs(d) > 0 for d in cam.get("distortion", [])):
        sys.exit("render_capture: the camera must have no distortion")
    w, h = cam["width"], cam["height"]
    data = bpy.data.cameras.new("camera")
    data.sensor_fit = "HORIZONTAL"
    data.sensor_width = 36.0
    data.lens = k[0, 0] * 36.0 / w
    # OpenCV's pixel centres sit at integers; Blender's principal point is
    # measured from the image's edge, in units of the larger side.
    size = max(w, h)
    data.shift_x = (w / 2 - (k[0, 2] + 0.5)) / size
    data.shift_y = ((k[1, 2] + 0.5) - h / 2) / size
    data.clip_start = 1.0
    data.clip_end = 1e5
    obj = bpy.data.objects.new("camera", data)
    # Blender's camera looks along -z with +y up; OpenCV's along +z, y down.
    obj.rotation_euler = (math.pi, 0.0, 0.0)
    scene.collection.objects.link(obj)
    scene.camera = obj


def screen_material(name, gamma):
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    nodes.clear()
    tex = nodes.new("ShaderNodeTexImage")
    tex.interpolation = "Closest"
    tex.extension = "CLIP"
    power = nodes.new("ShaderNodeGamma")
    power.inputs["Gamma"].default_value = gamma
    emit = nodes.new("ShaderNodeEmission")
    emit.inputs["Strength"].default_value = 1.0
    # Light leaves the screen's front only (its -z).
    back = nodes.new("ShaderNodeNewGeometry")
    black = nodes.new("ShaderNodeEmission")
    black.inputs["Strength"].default_value = 0.0
    mix = nodes.new("ShaderNodeMixShader")
    out = nodes.new("ShaderNodeOutputMaterial")
    links.new(tex.outputs["Color"], power.inputs["Color"])
    links.new(power.outputs["Color"], emit.inputs["Color"])
    links.new(back.outputs["Backfacing"], mix.inputs["Fac"])
    links.new(emit.outputs["Emission"], mix.inputs[1])
    links.new(black.outputs["Emission"], mix.inputs[2])
    links.new(mix.outputs["Shader"], out.inputs["Surface"])
    return mat, tex


def add_screens(scene, setup, gamma):
    screens = []
    for s in setup["screens"]:
        if s.get("shape"):
            sys.exit("render_capture: shaped screens are not supported")
        t = np.array(s["camera_from_screen"])
        wmm = s["width_px"] * s["pixel_pitch_mm"][0]
        hmm = s["height_px"] * s["pixel_pitch_mm"][1]
        corners = [t[:3, :3] @ np.array(c) + t[:3, 3]
                   for c in ([0, 0, 0], [wmm, 0, 0], [wmm, hmm, 0],
                             [0, hmm, 0])]
        mesh = bpy.data.meshes.new(s["name"])
        # Wound so that the face normal is the screen's -z (its front).
        mesh.from_pydata([tuple(c) for c in corners], [], [(0, 3, 2, 1)])
        uv = mesh.uv_layers.new()
        # Image row 0 is the screen's top (y = 0); UV v = 1 is the top.
        for loop, (u, v) in zip(mesh.loops,
                                [(0, 1), (0, 0), (1, 0), (1, 1)]):
            uv.data[loop.index].uv = (u, v)
        obj = bpy.data.objects.new(s["name"], mesh)
        mat, tex = screen_material(s["name"], gamma)
        obj.data.materials.append(mat)
        scene.collection.objects.link(obj)
        screens.append((s, tex))
    return screens


def sample_material(args):
    mat = bpy.data.materials.new("sample")
    mat.use_nodes = True
    bsdf = mat.node_tree.nodes["Principled BSDF"]
    bsdf.distribution = "GGX"
    if args.material == "mirror":
        bsdf.inputs["Base Color"].default_value = (1, 1, 1, 1)
        bsdf.inputs["Metallic"].default_value = 1.0
        bsdf.inputs["Roughness"].default_value = 0.0
    elif args.material == "metal":
        bsdf.inputs["Base Color"].default_value = (0.9, 0.9, 0.9, 1)
        bsdf.inputs["Metallic"].default_value = 1.0
        bsdf.inputs["Roughness"].default_value = args.roughness
    else:  # a dielectric: 4 % Fresnel reflectance at normal incidence
        a = args.albedo
        bsdf.inputs["Base Color"].default_value = (a, a, a, 1)
        bsdf.inputs["Metallic"].default_value = 0.0
        bsdf.inputs["Specular"].default_value = 0.5
        bsdf.inputs["Roughness"].default_value = args.roughness
    return mat


def add_sample(scene, setup, args):
    point = np.array(setup["sample"]["point"], float)
    frame = sample_frame(setup["sample"]["normal"])  # rows: x, y, z
    if args.height_map:
        heights = np.load(args.height_map).astype(float)
        rows, cols = heights.shape
    else:  # a flat square, wider than any view of it
        heights = np.zeros((2, 2))
        rows = cols = 2
    size = args.mm_per_pixel if args.height_map else 2 * np.linalg.norm(point)
    u = (np.arange(cols) - (cols - 1) / 2) * size
    v = (np.arange(rows) - (rows - 1) / 2) * size
    verts = []
    for r in range(rows):
        for c in range(cols):
            # The sample frame's y is "up" in a normal-map PNG: row 0 on top.
            local = np.array([u[c], -v[r], heights[r, c]])
            verts.append(tuple(point + frame.T @ local))
    faces = []
    for r in range(rows - 1):
        for c in range(cols - 1):
            i = r * cols + c
            faces.append((i, i + cols, i + cols + 1, i + 1))
    mesh = bpy.data.meshes.new("sample")
    # Wound down a row, then along it: (-v) x (+u) = +z, the sample normal,
    # so the faces look at the camera.
    mesh.from_pydata(verts, [], faces)
    mesh.polygons.foreach_set("use_smooth", [True] * len(faces))
    obj = bpy.data.objects.new("sample", mesh)
    obj.data.materials.append(sample_material(args))
    scene.collection.objects.link(obj)
    return obj


def truth_normals(scene, setup):
    """The normal Cycles shades with at each pixel centre's hit: the mesh's
    vertex normals interpolated over the hit render triangle (a smooth-shaded
    mesh), not the ray cast's own normal, which is the flat polygon's."""
    cam = setup["camera"]
    k = np.array(cam["K"])
    w, h = cam["width"], cam["height"]
    out = np.full((h, w, 3), np.nan, np.float32)
    depsgraph = bpy.context.evaluated_depsgraph_get()
    sample = bpy.data.objects["sample"]
    mesh = sample.data
    mesh.calc_loop_triangles()
    vertex_normals = np.array([v.normal for v in mesh.vertices])
    coords = np.array([v.co for v in mesh.vertices])
    triangles_of = {}  # polygon index -> its render triangles' vertices
    for tri in mesh.loop_triangles:
        triangles_of.setdefault(tri.polygon_index, []).append(
            tuple(tri.vertices))
    for y in range(h):
        for x in range(w):
            ray = Vector(((x - k[0, 2]) / k[0, 0], (y - k[1, 2]) / k[1, 1],
                          1.0)).normalized()
            hit, loc, nrm, index, obj, _ = scene.ray_cast(
                depsgraph, Vector((0, 0, 0)), ray)
            if not (hit and obj.name == sample.name):
                continue
            n = np.array(nrm)
            if mesh.polygons[index].use_smooth:
                n = smooth_normal(np.array(loc), triangles_of[index], coords,
                                  vertex_normals)
            out[y, x] = n if n.dot(np.array(ray)) < 0 else -n
    return out


def smooth_normal(point, triangles, coords, vertex_normals):
    """Vertex normals interpolated at `point` over whichever of `triangles`
    (vertex index triples) holds it, by barycentric weights."""
    best, best_w = None, -np.inf
    for tri in triangles:
        a, b, c = coords[list(tri)]
        e1, e2, q = b - a, c - a, point - a
        d11, d12, d22 = e1 @ e1, e1 @ e2, e2 @ e2
        det = d11 * d22 - d12 * d12
        u = (d22 * (q @ e1) - d12 * (q @ e2)) / det
        v = (d11 * (q @ e2) - d12 * (q @ e1)) / det
        weights = np.array([1 - u - v, u, v])
        if weights.min() > best_w:  # inside: every weight >= 0
            best, best_w = (tri, weights), weights.min()
    tri, weights = best
    n = weights @ vertex_normals[list(tri)]
    return n / np.linalg.norm(n)


def render_frame(scene, screens, images, path):
    for (s, tex), image in zip(screens, images):
        tex.image = image
    scene.render.filepath = path
    bpy.ops.render.render(write_still=True)


def uniform_image(name, s, value):
    img = bpy.data.images.new(name, s["width_px"], s["height_px"],
                              float_buffer=True)
    img.colorspace_settings.name = "Non-Color"
    img.generated_color = (value, value, value, 1)
    return img


def main():
    args = parse_args()
    setup = json.load(open(args.setup))
    scene = new_scene(args, setup)
    add_camera(scene, setup)
    screens = add_screens(scene, setup, args.gamma)
    add_sample(scene, setup, args)
    os.makedirs(os.path.join(args.out, "truth"), exist_ok=True)
    if args.truth_only:
        np.save(os.path.join(args.out, "truth", "normals.npy"),
                truth_normals(scene, setup))
        return
    count = 0
    while os.path.exists(os.path.join(
            args.patterns, f"pattern_{count:03d}_{screens[0][0]['name']}.png")):
        count += 1
    if count == 0:
        sys.exit(f"{args.patterns}: no pattern_000_<screen>.png")
    names = []
    for j in range(count):
        images = []
        for s, _ in screens:
            img = bpy.data.images.load(os.path.join(
                args.patterns, f"pattern_{j:03d}_{s['name']}.png"))
            img.colorspace_settings.name = "Non-Color"
            images.append(img)
        names.append(f"pattern_{j:04d}.png")
        render_frame(scene, screens, images, os.path.join(args.out, names[-1]))
        for img in images:
            bpy.data.images.remove(img)
    for name, value in (("black.png", 0.0), ("white.png", 1.0)):
        images = [uniform_image(name, s, value) for s, _ in screens]
        render_frame(scene, screens, images, os.path.join(args.out, name))
    np.save(os.path.join(args.out, "truth", "normals.npy"),
            truth_normals(scene, setup))
    shutil.copy(args.setup, os.path.join(args.out, "setup.json"))
    # The model with the files it names (a light-grid model's multiplex and
    # demultiplex matrices, <stem>.*.txt beside it).
    model_dir, model_name = os.path.split(os.path.abspath(args.model))
    stem = os.path.splitext(model_name)[0]
    for f in os.listdir(model_dir):
        if f == model_name or (f.startswith(stem + ".") and f.endswith(".txt")):
            shutil.copy(os.path.join(model_dir, f), os.path.join(args.out, f))
    manifest = {"kind": "patterns", "model": model_name,
                "setup": "setup.json", "images": names,
                "black": "black.png", "white": "white.png"}
    with open(os.path.join(args.out, "manifest.json"), "w") as f:
        json.dump(manifest, f, indent=1)
    # How it was made, beside the capture.
    with open(os.path.join(args.out, "renderer.json"), "w") as f:
        json.dump({"renderer": f"Blender {bpy.app.version_string} Cycles",
                   "arguments": sys.argv[sys.argv.index("--") + 1:]}, f,
                  indent=1)


if __name__ == "__main__":
    main()
