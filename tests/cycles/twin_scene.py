"""A twin scene: one small description (JSON) of geometry, materials, media, lights and
camera, turned into this project's Mitsuba XML (with the geometry as OBJ files) and read by
cycles_scene.py to build the same scene in Blender Cycles.

Only what both renderers can express identically is allowed, and the description is
validated against that (see `validate`). Conventions (checked on a scene without media by
the `surfaces` case):

* world units and axes are shared; the camera is a look-at with a horizontal field of view;
* an emitter is a one-sided area light of radiance `emission` (Cycles: Emission shader of
  strength 1 on the front face, black on the back face); the light's own surface is black;
* `diffuse` is Lambertian (Cycles: Diffuse BSDF, roughness 0); `dielectric` is a smooth
  glass interface with `ior` inside and 1.0 outside (Cycles: Glass BSDF, sharp);
  `null` is an index-matched boundary (Cycles: no surface shader, only a volume);
* a medium is homogeneous: sigma_s, sigma_a (per unit length, RGB) and a Henyey-Greenstein
  g (positive = forward in both). Cycles: Volume Scatter (colour sigma_s / density, density
  max sigma_s, anisotropy g) plus Volume Absorption (colour 1 - sigma_a / density, density
  max sigma_a);
* Cycles adds the volumes of nested meshes (a volume stack); Mitsuba replaces the medium at
  every boundary. A shape's Cycles volume is therefore interior - exterior, which must be
  non-negative with equal g, and a closed surface inside a medium must name it as both
  interior and exterior to stay foggy inside;
* the camera's near clip is 1e-4 in both (Mitsuba's default 0.01 would skip the first
  centimetre of a medium around the camera);
* `max_bounces` b: Cycles max/diffuse/glossy/transmission/volume bounces b, ours
  max_depth b + 2 (0 bounces = direct light only). Null crossings count in neither.
"""

import copy
import json
import math
import os


# Both cameras start their rays this far out (Cycles: clip_start). Mitsuba's default near
# clip, 0.01, also skips the medium in front of a camera inside one: 1 cm of fog made the
# camera-in-fog case 0.6 % brighter than Cycles with its 1e-4.
NEAR_CLIP = 1e-4


class CaseError(Exception):
    pass


def load_case(path):
    """Reads a case, merging it over its `base` case (if any): dictionaries merge key by
    key, `extra_shapes` is appended to the base's shapes, `remove_shapes` drops shapes by
    name."""
    with open(path) as f:
        case = json.load(f)
    name = case.get("name", os.path.splitext(os.path.basename(path))[0])
    base_name = case.pop("base", None)
    if base_name:
        base = load_case(os.path.join(os.path.dirname(path), base_name))
        case = merge(base, case)
    case["name"] = name
    validate(case, path)
    return case


def merge(base, over):
    out = merge_dicts(base, {k: v for k, v in over.items()
                             if k not in ("extra_shapes", "remove_shapes")})
    removed = set(over.get("remove_shapes", []))
    out["shapes"] = [s for s in out.get("shapes", []) if s.get("name") not in removed]
    out["shapes"] += copy.deepcopy(over.get("extra_shapes", []))
    return out


def merge_dicts(base, over):
    out = copy.deepcopy(base)
    for key, value in over.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = merge_dicts(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def rgb(value):
    if isinstance(value, (int, float)):
        return [float(value)] * 3
    if len(value) != 3:
        raise CaseError("expected a number or an RGB triple, got %r" % (value,))
    return [float(v) for v in value]


def validate(case, path):
    def fail(msg):
        raise CaseError("%s: %s" % (path, msg))

    for key in ("camera", "shapes", "resolution"):
        if key not in case:
            fail("missing '%s'" % key)
    media = case.get("media", {})
    for name, m in media.items():
        for k in ("sigma_s", "sigma_a"):
            if k not in m:
                fail("medium '%s' lacks %s" % (name, k))
            if min(rgb(m[k])) < 0:
                fail("medium '%s': %s must be non-negative" % (name, k))
        if not -1 < float(m.get("g", 0.0)) < 1:
            fail("medium '%s': g must lie in (-1, 1)" % name)
    names = set()
    for s in case["shapes"]:
        name = s.get("name")
        if not name or name in names:
            fail("every shape needs a unique name (got %r)" % name)
        names.add(name)
        if s.get("geometry", {}).get("type") not in ("quad", "box", "sphere"):
            fail("shape '%s': geometry type must be quad, box or sphere" % name)
        kind = s.get("material", {}).get("type")
        if kind not in ("diffuse", "dielectric", "null", "emitter"):
            fail("shape '%s': material type must be diffuse, dielectric, null or emitter" % name)
        for side in ("interior", "exterior"):
            if s.get(side) is not None and s[side] not in media:
                fail("shape '%s': unknown %s medium '%s'" % (name, side, s[side]))
        if kind == "null" and s.get("interior") is None and s.get("exterior") is None:
            fail("shape '%s': a null boundary must bound a medium" % name)
        if s.get("exterior") is not None and s.get("interior") is None:
            fail("shape '%s': Cycles cannot clear a medium inside a closed surface; declare "
                 "the exterior medium as the interior too" % name)
        cycles_volume(case, s, path)  # raises when Cycles cannot express it
    cam_medium = case["camera"].get("medium")
    if cam_medium is not None and cam_medium not in media:
        fail("camera: unknown medium '%s'" % cam_medium)


def cycles_volume(case, shape, path="<case>"):
    """The volume Cycles must give this shape's mesh so that its volume stack reproduces
    Mitsuba's interior medium: interior minus exterior. None when there is none."""
    media = case.get("media", {})
    inner = shape.get("interior")
    outer = shape.get("exterior")
    if inner is None:
        return None
    m_in = media[inner]
    if outer is None:
        return {"sigma_s": rgb(m_in["sigma_s"]), "sigma_a": rgb(m_in["sigma_a"]),
                "g": float(m_in.get("g", 0.0))}
    if outer == inner:
        return None
    m_out = media[outer]
    if abs(float(m_in.get("g", 0.0)) - float(m_out.get("g", 0.0))) > 1e-9:
        raise CaseError("%s: shape '%s': nested media need equal g for Cycles' additive volumes"
                        % (path, shape["name"]))
    ds = [a - b for a, b in zip(rgb(m_in["sigma_s"]), rgb(m_out["sigma_s"]))]
    da = [a - b for a, b in zip(rgb(m_in["sigma_a"]), rgb(m_out["sigma_a"]))]
    if min(ds) < 0 or min(da) < 0:
        raise CaseError("%s: shape '%s': the interior medium must be at least as dense as the "
                        "exterior one in every channel (Cycles adds nested volumes)"
                        % (path, shape["name"]))
    return {"sigma_s": ds, "sigma_a": da, "g": float(m_in.get("g", 0.0))}


# --- geometry ------------------------------------------------------------------------

def mesh_of(geometry):
    """Vertices and triangles (counter-clockwise seen from the outside / the front)."""
    kind = geometry["type"]
    if kind == "quad":
        c = [tuple(map(float, p)) for p in geometry["corners"]]
        if len(c) != 4:
            raise CaseError("a quad needs 4 corners")
        return c, [(0, 1, 2), (0, 2, 3)]
    if kind == "box":
        lo, hi = geometry["min"], geometry["max"]
        v = [(x, y, z) for z in (lo[2], hi[2]) for y in (lo[1], hi[1]) for x in (lo[0], hi[0])]
        # index = 4 * zi + 2 * yi + xi; faces wound so that normals point outwards
        quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2),
                 (1, 3, 7, 5)]
        tris = []
        for a, b, cc, d in quads:
            tris += [(a, b, cc), (a, cc, d)]
        return v, tris
    if kind == "sphere":
        cx, cy, cz = map(float, geometry["center"])
        r = float(geometry["radius"])
        nu, nv = geometry.get("segments", [96, 48])
        verts = [(cx, cy, cz + r)]
        for j in range(1, nv):
            theta = math.pi * j / nv
            for i in range(nu):
                phi = 2 * math.pi * i / nu
                verts.append((cx + r * math.sin(theta) * math.cos(phi),
                              cy + r * math.sin(theta) * math.sin(phi), cz + r * math.cos(theta)))
        verts.append((cx, cy, cz - r))
        south = len(verts) - 1
        ring = lambda j, i: 1 + (j - 1) * nu + (i % nu)
        tris = [(0, ring(1, i), ring(1, i + 1)) for i in range(nu)]
        for j in range(1, nv - 1):
            for i in range(nu):
                a, b = ring(j, i), ring(j, i + 1)
                c, d = ring(j + 1, i), ring(j + 1, i + 1)
                tris += [(a, c, d), (a, d, b)]
        tris += [(south, ring(nv - 1, i + 1), ring(nv - 1, i)) for i in range(nu)]
        return verts, tris
    raise CaseError("unknown geometry type %r" % kind)


def write_obj(path, verts, tris):
    with open(path, "w") as f:
        for v in verts:
            f.write("v %.9g %.9g %.9g\n" % v)
        for t in tris:
            f.write("f %d %d %d\n" % (t[0] + 1, t[1] + 1, t[2] + 1))


# --- this project's scene --------------------------------------------------------------

def fmt(values):
    return ", ".join("%.9g" % v for v in values)


def write_ears_scene(case, folder):
    """Writes folder/scene.xml and folder/meshes/<shape>.obj; returns the XML path."""
    os.makedirs(os.path.join(folder, "meshes"), exist_ok=True)
    cam = case["camera"]
    w, h = case["resolution"]
    lines = ['<?xml version="1.0" encoding="utf-8"?>',
             '<!-- generated by tests/cycles/twin_scene.py from case "%s" -->' % case["name"],
             '<scene version="3.0.0">',
             '  <integrator type="volpath"><integer name="max_depth" value="%d"/></integrator>'
             % (int(case.get("max_bounces", 16)) + 2)]
    for name, m in case.get("media", {}).items():
        lines += ['  <medium type="homogeneous" id="%s">' % name,
                  '    <rgb name="sigma_s" value="%s"/>' % fmt(rgb(m["sigma_s"])),
                  '    <rgb name="sigma_a" value="%s"/>' % fmt(rgb(m["sigma_a"])),
                  '    <phase type="hg"><float name="g" value="%.9g"/></phase>'
                  % float(m.get("g", 0.0)),
                  '  </medium>']
    lines += ['  <sensor type="perspective">',
              '    <float name="fov" value="%.9g"/>' % float(cam["fov_x"]),
              '    <float name="near_clip" value="%.9g"/>' % NEAR_CLIP,
              '    <string name="fov_axis" value="x"/>',
              '    <transform name="to_world"><lookat origin="%s" target="%s" up="%s"/></transform>'
              % (fmt(cam["origin"]), fmt(cam["target"]), fmt(cam["up"]))]
    if cam.get("medium"):
        lines.append('    <ref name="medium" id="%s"/>' % cam["medium"])
    lines += ['    <film type="hdrfilm"><integer name="width" value="%d"/>' % w,
              '      <integer name="height" value="%d"/><rfilter type="box"/></film>' % h,
              '  </sensor>']
    for s in case["shapes"]:
        verts, tris = mesh_of(s["geometry"])
        write_obj(os.path.join(folder, "meshes", s["name"] + ".obj"), verts, tris)
        mat = s["material"]
        lines += ['  <shape type="obj">',
                  '    <string name="filename" value="meshes/%s.obj"/>' % s["name"],
                  '    <boolean name="face_normals" value="true"/>']
        if mat["type"] == "diffuse":
            lines.append('    <bsdf type="diffuse"><rgb name="reflectance" value="%s"/></bsdf>'
                         % fmt(rgb(mat["reflectance"])))
        elif mat["type"] == "dielectric":
            lines.append('    <bsdf type="dielectric"><float name="int_ior" value="%.9g"/>'
                         '<float name="ext_ior" value="1"/></bsdf>' % float(mat.get("ior", 1.5)))
        elif mat["type"] == "null":
            lines.append('    <bsdf type="null"/>')
        else:  # emitter: one-sided, black surface
            lines += ['    <bsdf type="diffuse"><rgb name="reflectance" value="0"/></bsdf>',
                      '    <emitter type="area"><rgb name="radiance" value="%s"/></emitter>'
                      % fmt(rgb(mat["emission"]))]
        for side in ("interior", "exterior"):
            if s.get(side):
                lines.append('    <ref name="%s" id="%s"/>' % (side, s[side]))
        lines.append('  </shape>')
    lines.append('</scene>')
    path = os.path.join(folder, "scene.xml")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    return path
