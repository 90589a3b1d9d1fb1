"""Unit tests of twin_scene.py (plain Python, no Blender): geometry winding, case merging
and the validation of what Cycles can express."""

import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import twin_scene  # noqa: E402

CASES = os.path.join(os.path.dirname(os.path.abspath(__file__)), "cases")


def sub(a, b):
    return [x - y for x, y in zip(a, b)]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


class Geometry(unittest.TestCase):
    def assert_outward(self, geometry, centre):
        verts, tris = twin_scene.mesh_of(geometry)
        for t in tris:
            p0, p1, p2 = (verts[i] for i in t)
            n = cross(sub(p1, p0), sub(p2, p0))
            mid = [(a + b + c) / 3 for a, b, c in zip(p0, p1, p2)]
            self.assertGreater(dot(n, sub(mid, centre)), 0, "triangle %s faces inwards" % (t,))

    def test_box_faces_outwards(self):
        self.assert_outward({"type": "box", "min": [-1, -2, 0], "max": [1, 0.5, 3]}, [0, -0.75, 1.5])

    def test_sphere_faces_outwards_and_lies_on_the_sphere(self):
        g = {"type": "sphere", "center": [0.3, 0.2, 0.4], "radius": 0.35, "segments": [24, 12]}
        self.assert_outward(g, [0.3, 0.2, 0.4])
        verts, tris = twin_scene.mesh_of(g)
        for v in verts:
            self.assertAlmostEqual(dot(sub(v, g["center"]), sub(v, g["center"])), 0.35 ** 2)
        self.assertEqual(len(tris), 2 * 24 * (12 - 1))

    def test_quad_follows_the_corner_order(self):
        verts, tris = twin_scene.mesh_of(
            {"type": "quad", "corners": [[-1, -1, 2], [-1, 1, 2], [1, 1, 2], [1, -1, 2]]})
        for t in tris:
            p0, p1, p2 = (verts[i] for i in t)
            self.assertLess(cross(sub(p1, p0), sub(p2, p0))[2], 0)  # faces down


class Cases(unittest.TestCase):
    def test_every_case_loads_and_writes_a_scene(self):
        names = [n for n in sorted(os.listdir(CASES)) if n.endswith(".json")]
        self.assertGreater(len(names), 10)
        with tempfile.TemporaryDirectory() as tmp:
            for n in names:
                case = twin_scene.load_case(os.path.join(CASES, n))
                xml = twin_scene.write_ears_scene(case, os.path.join(tmp, case["name"]))
                with open(xml) as f:
                    text = f.read()
                self.assertIn("max_depth", text)
                for s in case["shapes"]:
                    self.assertTrue(os.path.exists(os.path.join(tmp, case["name"], "meshes",
                                                                s["name"] + ".obj")))

    def test_derived_cases_merge_over_their_base(self):
        case = twin_scene.load_case(os.path.join(CASES, "inset-fog-hg04.json"))
        self.assertEqual(case["name"], "inset-fog-hg04")
        self.assertEqual(case["media"]["fog"]["g"], 0.4)
        self.assertEqual(case["media"]["fog"]["sigma_s"], 0.35)  # from inset-fog.json
        names = [s["name"] for s in case["shapes"]]
        self.assertEqual(names.count("sphere"), 1)  # replaced, not duplicated
        self.assertIn("fog", names)

    def test_cycles_volume_of_nested_media_is_the_difference(self):
        case = twin_scene.load_case(os.path.join(CASES, "nested.json"))
        inner = [s for s in case["shapes"] if s["name"] == "dense"][0]
        vol = twin_scene.cycles_volume(case, inner)
        self.assertAlmostEqual(vol["sigma_s"][0], 1.5 - 0.2)
        self.assertAlmostEqual(vol["sigma_a"][2], 0.1 - 0.02)
        sphere = [s for s in case["shapes"] if s["name"] == "sphere"][0]
        self.assertIsNone(twin_scene.cycles_volume(case, sphere))  # fog on both sides

    def invalid(self, **changes):
        case = twin_scene.load_case(os.path.join(CASES, "nested.json"))
        for s in case["shapes"]:
            if s["name"] == "dense":
                s.update(changes.get("shape", {}))
        case["media"].update(changes.get("media", {}))
        with self.assertRaises(twin_scene.CaseError):
            twin_scene.validate(case, "<test>")

    def test_what_cycles_cannot_express_is_rejected(self):
        self.invalid(media={"dense": {"sigma_s": 0.1, "sigma_a": 0.1, "g": 0.3}})  # thinner
        self.invalid(media={"dense": {"sigma_s": 1.5, "sigma_a": 0.1, "g": 0.5}})  # other g
        self.invalid(shape={"interior": None})  # exterior only: clear inside a closed mesh
        self.invalid(shape={"interior": "smoke"})  # unknown medium


if __name__ == "__main__":
    unittest.main()
