#!/usr/bin/env python3
"""Run-to-run spread of the image mean on the white fog boxes of issue 12 (heavy tails).

Renders each box of tests/render/heavy_tail_test.cpp (16x16, albedo-1 fog, sigma_t 1, a
large and a small light) RUNS times at 64 spp per method and prints, per method, the mean
and standard deviation of the image means, the standard deviation as a multiple of classic
RR's, and the mean rays per render. Usage:

    python3 tests/bench/heavy_tail_spread.py [--ears build/ears] [--runs 30]
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
LIGHTS = {"large": ("0.5", "10"), "small": ("0.05", "100")}
METHODS = [("classic", ["--rrs", "classic"]),
           ("ears-rrs", ["--rrs", "ears-rrs"]),
           ("ears-rrs, --ears-min-samples 0", ["--rrs", "ears-rrs", "--ears-min-samples", "0"]),
           ("adrrs", ["--rrs", "adrrs"])]


def fog_box_xml():
    text = open(os.path.join(ROOT, "tests", "render", "heavy_tail_test.cpp")).read()
    return re.search(r'kFogBox = R"\((.*?)\)";', text, re.S).group(1)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ears", default=os.path.join(ROOT, "build", "ears"))
    ap.add_argument("--runs", type=int, default=30)
    args = ap.parse_args()
    xml = fog_box_xml()
    with tempfile.TemporaryDirectory() as tmp:
        for light, (size, radiance) in LIGHTS.items():
            scene = os.path.join(tmp, light + ".xml")
            with open(scene, "w") as f:
                f.write(xml.replace("$size", size).replace("$radiance", radiance))
            classic_sd = None
            for label, options in METHODS:
                means, rays = [], []
                for seed in range(1, args.runs + 1):
                    out = os.path.join(tmp, "run.exr")
                    subprocess.run([args.ears, scene, "--spp", "64", "--seed", str(seed), "-q",
                                    "-o", out] + options, check=True, stdout=subprocess.DEVNULL)
                    stats = json.load(open(os.path.join(tmp, "run.json")))
                    means.append(stats["image_mean"])
                    rays.append(stats["rays"]["total"])
                sd = statistics.stdev(means)
                classic_sd = classic_sd or sd
                print("%-6s %-32s mean %.4f  sd %.4f (%.2fx classic)  rays %.0f" %
                      (light, label, statistics.mean(means), sd, sd / classic_sd,
                       statistics.mean(rays)))


if __name__ == "__main__":
    main()
