#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz targets (tests/fuzz/corpus/<target>/): small valid
files of every format, made here or rendered by the renderer itself, and the project's own
scenes. Third-party scenes (../shared) are not copied: scripts/fuzz.sh adds them as
read-only seeds when they exist. Deterministic; run again after changing it.

Usage: tests/fuzz/make_corpus.py [path to the ears binary, default build/ears]
"""
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
EARS = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build", "ears")


def target_dir(name):
    d = os.path.join(HERE, "corpus", name)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    return d


def write(folder, name, data):
    with open(os.path.join(folder, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


QUAD = [(0, 0, 0, 0, 0, 1, 0, 0), (1, 0, 0, 0, 0, 1, 1, 0), (1, 1, 0, 0, 0, 1, 1, 1),
        (0, 1, 0, 0, 0, 1, 0, 1)]


def obj_corpus():
    d = target_dir("obj_reader")
    write(d, "triangle.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    write(d, "quad_normals_uvs.obj", "".join("v %g %g %g\n" % q[:3] for q in QUAD) +
          "vn 0 0 1\n" + "".join("vt %g %g\n" % q[6:] for q in QUAD) +
          "f 1/1/1 2/2/1 3/3/1 4/4/1\n")
    write(d, "negative_indices.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf -3/-1 -2/-1 -1/-1\n")
    write(d, "groups.obj", "o a\ng b\nusemtl m\ns 1\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
          "f 1 2 3\nf 2 4 3\n# comment\n")


def ply_header(fmt, count=4, faces=1):
    return ("ply\nformat %s 1.0\ncomment seed\nelement vertex %d\nproperty float x\n"
            "property float y\nproperty double z\nproperty float nx\nproperty float ny\n"
            "property float nz\nproperty float u\nproperty float v\nelement face %d\n"
            "property list uchar int vertex_indices\nend_header\n" % (fmt, count, faces))


def ply_corpus():
    d = target_dir("ply_reader")
    write(d, "ascii.ply", ply_header("ascii") + "".join(" ".join("%g" % v for v in q) + "\n"
                                                       for q in QUAD) + "4 0 1 2 3\n")
    for endian, tag in (("<", "binary_little_endian"), (">", "binary_big_endian")):
        body = b""
        for q in QUAD:
            body += struct.pack(endian + "ffd", *q[:3]) + struct.pack(endian + "fffff", *q[3:])
        body += struct.pack(endian + "B4i", 4, 0, 1, 2, 3)
        write(d, tag + ".ply", ply_header(tag).encode() + body)


def serialized_mesh(version, double):
    flags = 0x0001 | 0x0002 | (0x2000 if double else 0x1000)
    real = "d" if double else "f"
    body = struct.pack("<I", flags) + (b"mesh\0" if version == 4 else b"")
    body += struct.pack("<QQ", 4, 2)
    for q in QUAD:
        body += struct.pack("<3" + real, *q[:3])
    for q in QUAD:
        body += struct.pack("<3" + real, *q[3:6])
    for q in QUAD:
        body += struct.pack("<2" + real, *q[6:])
    body += struct.pack("<6I", 0, 1, 2, 0, 2, 3)
    return struct.pack("<HH", 0x041C, version) + zlib.compress(body)


def serialized_corpus():
    d = target_dir("serialized_reader")
    write(d, "v4_single.serialized", serialized_mesh(4, False))
    write(d, "v3_double.serialized", serialized_mesh(3, True))
    meshes = [serialized_mesh(4, False), serialized_mesh(4, True)]
    data, offsets = b"", []
    for m in meshes:
        offsets.append(len(data))
        data += m
    data += b"".join(struct.pack("<Q", o) for o in offsets) + struct.pack("<I", len(meshes))
    write(d, "two_meshes.serialized", data)


def vol_file(res, channels, values):
    head = b"VOL\x03" + struct.pack("<5i", 1, res[0], res[1], res[2], channels)
    return head + struct.pack("<6f", 0, 0, 0, 1, 1, 1) + struct.pack("<%df" % len(values), *values)


def vol_corpus():
    d = target_dir("vol_reader")
    write(d, "scalar_2x2x2.vol", vol_file((2, 2, 2), 1, [float(i) for i in range(8)]))
    write(d, "rgb_2x1x1.vol", vol_file((2, 1, 1), 3, [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]))


def renderer_outputs():
    """An EXR, a PNG and a VDB written by the renderer itself."""
    if not os.access(EARS, os.X_OK):
        sys.exit("make_corpus.py: no renderer at %s (build first, or pass its path)" % EARS)
    img, vdb = target_dir("image_reader"), target_dir("vdb_reader")
    with tempfile.TemporaryDirectory() as tmp:
        scene = os.path.join(tmp, "s.xml")
        write(tmp, "s.xml", '<scene version="3.0.0"><shape type="sphere"><emitter type="area">'
              '<rgb name="radiance" value="1, 0.5, 0.2"/></emitter></shape>'
              '<sensor type="perspective"><transform name="to_world"><lookat origin="0,0,4" '
              'target="0,0,0" up="0,1,0"/></transform></sensor></scene>')
        subprocess.run([EARS, scene, "--res", "6x4", "--spp", "1", "-q", "-o",
                        os.path.join(tmp, "r.exr")], check=True)
        # The image target's first byte picks the format: odd = EXR, even = PNG.
        with open(os.path.join(tmp, "r.exr"), "rb") as f:
            write(img, "render.exr.bin", b"\x01" + f.read())
        with open(os.path.join(tmp, "r.png"), "rb") as f:
            write(img, "render.png.bin", b"\x00" + f.read())
        subprocess.run([EARS, "generate-cloud", "--resolution", "8", os.path.join(vdb, "cloud8.vdb")],
                       check=True, stdout=subprocess.DEVNULL)


def xml_corpus():
    d = target_dir("xml_loader")
    for name in sorted(os.listdir(os.path.join(ROOT, "scenes"))):
        if name.endswith(".xml"):
            shutil.copy(os.path.join(ROOT, "scenes", name), os.path.join(d, name))
    # Small scenes over the loader's features; file references resolve in the target's
    # scratch folder (include.xml, mesh.obj, grid.vol).
    write(d, "features3.xml", """<scene version="3.0.0">
  <default name="r" value="0.5"/>
  <integrator type="volpath"><integer name="max_depth" value="8"/></integrator>
  <include filename="include.xml"/>
  <bsdf type="twosided" id="two"><bsdf type="roughconductor"><float name="alpha" value="$r"/></bsdf></bsdf>
  <bsdf type="blendbsdf" id="blend"><float name="weight" value="0.3"/>
    <bsdf type="plastic"/><bsdf type="dielectric"/></bsdf>
  <bsdf type="mask" id="mask"><float name="opacity" value="0.5"/><ref id="included"/></bsdf>
  <medium type="homogeneous" id="fog"><rgb name="sigma_t" value="1, 2, 3"/>
    <rgb name="albedo" value="0.9"/><phase type="hg"><float name="g" value="0.4"/></phase></medium>
  <medium type="heterogeneous" id="smoke"><volume name="density" type="gridvolume">
    <string name="filename" value="grid.vol"/></volume><float name="scale" value="2"/>
    <phase type="blendphase"><float name="weight" value="0.5"/><phase type="rayleigh"/>
    <phase type="isotropic"/></phase></medium>
  <shape type="obj"><string name="filename" value="mesh.obj"/><ref id="two"/></shape>
  <shape type="cube"><bsdf type="null"/><ref name="interior" id="smoke"/>
    <transform name="to_world"><scale value="0.5"/><rotate y="1" angle="30"/></transform></shape>
  <shape type="sphere"><point name="center" x="0" y="1" z="0"/><float name="radius" value="0.3"/>
    <ref id="blend"/><ref name="exterior" id="fog"/></shape>
  <shape type="rectangle"><ref id="mask"/><emitter type="area"><rgb name="radiance" value="4"/></emitter></shape>
  <shape type="disk"><bsdf type="thindielectric"/></shape>
  <emitter type="point"><point name="position" x="0" y="3" z="0"/><rgb name="intensity" value="10"/></emitter>
  <emitter type="directional"><vector name="direction" x="0" y="-1" z="0"/></emitter>
  <emitter type="spot"><transform name="to_world"><lookat origin="0,4,0" target="0,0,0"/></transform></emitter>
  <emitter type="constant"><rgb name="radiance" value="0.1"/></emitter>
  <sensor type="perspective"><float name="fov" value="45"/><ref name="medium" id="fog"/>
    <transform name="to_world"><lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/>
      <rfilter type="gaussian"/></film>
    <sampler type="independent"><integer name="sample_count" value="4"/></sampler></sensor>
</scene>
""")
    write(d, "features06.xml", """<scene version="0.6.0">
  <integrator type="path"><integer name="maxDepth" value="5"/><integer name="rrDepth" value="2"/></integrator>
  <bsdf type="diffuse" id="d"><spectrum name="reflectance" value="400:0.2, 700:0.8"/></bsdf>
  <shape type="sphere"><float name="radius" value="1"/><ref id="d"/>
    <transform name="toWorld"><matrix value="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"/></transform></shape>
  <emitter type="constant"><spectrum name="radiance" value="1"/></emitter>
  <sensor type="perspective"><float name="fov" value="40"/>
    <transform name="toWorld"><lookat origin="0,0,5" target="0,0,0" up="0,1,0"/></transform>
    <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/>
      <rfilter type="mitchell"/></film></sensor>
</scene>
""")
    write(d, "defines.xml", """<scene version="3.0.0"><default name="fuzzdefine" value="0"/>
  <shape type="sphere"><float name="radius" value="$fuzzdefine"/>
    <emitter type="area"><rgb name="radiance" value="1"/></emitter></shape></scene>
""")


if __name__ == "__main__":
    obj_corpus()
    ply_corpus()
    serialized_corpus()
    vol_corpus()
    xml_corpus()
    renderer_outputs()
    for name in sorted(os.listdir(os.path.join(HERE, "corpus"))):
        files = os.listdir(os.path.join(HERE, "corpus", name))
        print("%-18s %d seeds" % (name, len(files)))
