"""Builds a twin scene (twin_scene.py) in Blender Cycles and renders it. Runs inside
Blender's Python (`blender -b --factory-startup --python ...`); see twin_scene.py for the
conventions that make the two renderers' scenes the same."""

import math

import bpy
from mathutils import Matrix, Vector

import twin_scene


def _clear():
    bpy.ops.wm.read_factory_settings(use_empty=True)


def _settings(scene, case, spp, threads):
    scene.render.engine = "CYCLES"
    c = scene.cycles
    c.device = "CPU"
    c.samples = spp
    c.use_adaptive_sampling = False
    c.use_denoising = False
    b = int(case.get("max_bounces", 16))
    c.max_bounces = b
    c.diffuse_bounces = b
    c.glossy_bounces = b
    c.transmission_bounces = b
    c.volume_bounces = b
    c.transparent_max_bounces = 256  # null boundaries are transparent bounces in Cycles
    c.sample_clamp_direct = 0.0
    c.sample_clamp_indirect = 0.0
    c.blur_glossy = 0.0
    c.caustics_reflective = True
    c.caustics_refractive = True
    c.light_sampling_threshold = 0.0  # no light is skipped for being dim
    c.pixel_filter_type = "BOX"
    c.filter_width = 1.0
    c.use_auto_tile = False
    w, h = case["resolution"]
    r = scene.render
    r.resolution_x, r.resolution_y, r.resolution_percentage = w, h, 100
    r.film_transparent = False
    r.threads_mode = "FIXED"
    r.threads = threads
    r.image_settings.file_format = "OPEN_EXR"
    r.image_settings.color_depth = "32"
    r.image_settings.color_mode = "RGB"
    r.image_settings.exr_codec = "ZIP"
    scene.view_settings.view_transform = "Standard"
    scene.view_settings.look = "None"
    scene.view_settings.exposure = 0.0
    scene.view_settings.gamma = 1.0
    world = bpy.data.worlds.new("black")
    world.use_nodes = True
    world.node_tree.nodes["Background"].inputs["Strength"].default_value = 0.0
    scene.world = world


def _camera(scene, cam):
    data = bpy.data.cameras.new("camera")
    data.sensor_fit = "HORIZONTAL"
    data.angle = math.radians(float(cam["fov_x"]))
    data.clip_start = twin_scene.NEAR_CLIP
    data.clip_end = 1e5
    obj = bpy.data.objects.new("camera", data)
    scene.collection.objects.link(obj)
    origin = Vector(cam["origin"])
    forward = (Vector(cam["target"]) - origin).normalized()
    right = forward.cross(Vector(cam["up"])).normalized()
    up = right.cross(forward)
    # Blender cameras look down their local -Z with +Y up and +X to the right.
    m = Matrix.Identity(4)
    for row in range(3):
        m[row][0], m[row][1], m[row][2], m[row][3] = right[row], up[row], -forward[row], origin[row]
    obj.matrix_world = m
    scene.camera = obj


def _volume_nodes(nt, vol):
    """Volume Scatter + Volume Absorption with sigma_s, sigma_a, g. Returns the output."""
    out = None
    ss, sa = vol["sigma_s"], vol["sigma_a"]
    if max(ss) > 0:
        scatter = nt.nodes.new("ShaderNodeVolumeScatter")
        d = max(ss)
        scatter.inputs["Color"].default_value = (ss[0] / d, ss[1] / d, ss[2] / d, 1.0)
        scatter.inputs["Density"].default_value = d
        scatter.inputs["Anisotropy"].default_value = vol["g"]
        out = scatter.outputs["Volume"]
    if max(sa) > 0:
        absorb = nt.nodes.new("ShaderNodeVolumeAbsorption")
        d = max(sa)
        absorb.inputs["Color"].default_value = (1 - sa[0] / d, 1 - sa[1] / d, 1 - sa[2] / d, 1.0)
        absorb.inputs["Density"].default_value = d
        if out is None:
            out = absorb.outputs["Volume"]
        else:
            add = nt.nodes.new("ShaderNodeAddShader")
            nt.links.new(out, add.inputs[0])
            nt.links.new(absorb.outputs["Volume"], add.inputs[1])
            out = add.outputs["Shader"]
    return out


def _material(case, shape):
    mat = bpy.data.materials.new(shape["name"])
    mat.use_nodes = True
    nt = mat.node_tree
    nt.nodes.clear()
    output = nt.nodes.new("ShaderNodeOutputMaterial")
    spec = shape["material"]
    kind = spec["type"]
    if kind == "diffuse":
        node = nt.nodes.new("ShaderNodeBsdfDiffuse")
        r = twin_scene.rgb(spec["reflectance"])
        node.inputs["Color"].default_value = (r[0], r[1], r[2], 1.0)
        node.inputs["Roughness"].default_value = 0.0
        nt.links.new(node.outputs["BSDF"], output.inputs["Surface"])
    elif kind == "dielectric":
        node = nt.nodes.new("ShaderNodeBsdfGlass")
        node.distribution = "SHARP"
        node.inputs["Color"].default_value = (1, 1, 1, 1)
        node.inputs["IOR"].default_value = float(spec.get("ior", 1.5))
        nt.links.new(node.outputs["BSDF"], output.inputs["Surface"])
    elif kind == "emitter":
        # One-sided: emission on the front face, a black surface on the back.
        e = twin_scene.rgb(spec["emission"])
        emission = nt.nodes.new("ShaderNodeEmission")
        emission.inputs["Color"].default_value = (e[0], e[1], e[2], 1.0)
        emission.inputs["Strength"].default_value = 1.0
        black = nt.nodes.new("ShaderNodeBsdfDiffuse")
        black.inputs["Color"].default_value = (0, 0, 0, 1)
        geometry = nt.nodes.new("ShaderNodeNewGeometry")
        mix = nt.nodes.new("ShaderNodeMixShader")
        nt.links.new(geometry.outputs["Backfacing"], mix.inputs["Fac"])
        nt.links.new(emission.outputs["Emission"], mix.inputs[1])
        nt.links.new(black.outputs["BSDF"], mix.inputs[2])
        nt.links.new(mix.outputs["Shader"], output.inputs["Surface"])
    # kind == "null": no surface shader, so the mesh is a transparent volume boundary.
    vol = twin_scene.cycles_volume(case, shape)
    if vol is not None:
        v = _volume_nodes(nt, vol)
        if v is not None:
            nt.links.new(v, output.inputs["Volume"])
            mat.cycles.homogeneous_volume = True
            mat.cycles.volume_sampling = "MULTIPLE_IMPORTANCE"
    return mat


def _shape(scene, case, shape):
    verts, tris = twin_scene.mesh_of(shape["geometry"])
    mesh = bpy.data.meshes.new(shape["name"])
    mesh.from_pydata(verts, [], tris)
    mesh.update()
    for poly in mesh.polygons:
        poly.use_smooth = False
    obj = bpy.data.objects.new(shape["name"], mesh)
    obj.data.materials.append(_material(case, shape))
    scene.collection.objects.link(obj)


def build(case, spp, threads):
    _clear()
    scene = bpy.context.scene
    _settings(scene, case, spp, threads)
    _camera(scene, case["camera"])
    for shape in case["shapes"]:
        _shape(scene, case, shape)
    return scene


def render(scene, seed, path):
    scene.cycles.seed = seed
    scene.render.filepath = path
    bpy.ops.render.render(write_still=True)


def load_exr(path):
    """An EXR as rows of RGB floats, top row first (Blender stores images bottom-up)."""
    img = bpy.data.images.load(path, check_existing=False)
    img.colorspace_settings.name = "Non-Color"
    w, h = img.size
    px = list(img.pixels[:])
    ch = img.channels
    rows = []
    for y in range(h - 1, -1, -1):
        base = y * w * ch
        rows.append([(px[base + x * ch], px[base + x * ch + 1], px[base + x * ch + 2])
                     for x in range(w)])
    bpy.data.images.remove(img)
    return rows
