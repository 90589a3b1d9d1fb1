#!/usr/bin/env python3
"""What an RRS goal asks of the continuation, from rrs_headroom's prefix and renders.

Every method's variance and rays per camera sample split into the prefix's (V1, C1: the
path before the first decision, measured by tests/bench/rrs_headroom) and the
continuation's (R_V, R_C). By Cauchy-Schwarz V C >= (sqrt(V1 C1) + sqrt(R_V R_C))^2, so a
method reaches `goal` times a baseline's efficiency 1 / (V C) only if its continuation's
product R_V R_C is at most (sqrt(V_b C_b / goal) - sqrt(V1 C1))^2. This prints, per method,
V (relMSE x spp of its renders against the reference: the effective variance per camera
sample, learning included) and C (rays per camera sample), the prefix's shares, the
baseline's V C over its own floor, the continuation gain each goal needs over the
baseline's continuation, and the gain each method's continuation has. docs/performance.md,
"What no RRS can touch". Usage:

    python3 tests/bench/headroom_table.py --headroom h.json --reference ref.exr \\
        --method adrrs=a_s7.exr,a_s8.exr --method ears-rrs=e_s7.exr,e_s8.exr \\
        [--method classic=c_s7.exr] [--baseline adrrs] [--goal adrrs=2 --goal classic=6]

Each render's JSON (the renderer's, beside the EXR) gives its spp and rays per camera
sample; relMSE is image_error's (the 0.01 % worst pixels discarded).
"""
import argparse
import json
import math
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def continuation_product(v, c, v1, c1):
    """R_V R_C: what the continuation adds to the variance, times what it adds to the rays."""
    if v <= v1 or c <= c1:
        raise ValueError("a method's V = %g and C = %g must exceed the prefix's V1 = %g and "
                         "C1 = %g (another reference or scene?)" % (v, c, v1, c1))
    return (v - v1) * (c - c1)


def floor_product(v, c, v1, c1):
    """The least V C that a continuation with this method's product allows."""
    return (math.sqrt(v1 * c1) + math.sqrt(continuation_product(v, c, v1, c1))) ** 2


def needed_product(target_vc, v1, c1):
    """The largest continuation product with which V C can reach `target_vc` (0: none can)."""
    r = math.sqrt(target_vc) - math.sqrt(v1 * c1)
    return r * r if r > 0 else 0.0


def relmse(image_error, image, reference):
    out = subprocess.run([image_error, image, reference], capture_output=True, text=True,
                         check=True).stdout
    return json.loads(out)["relmse"]


def method_figures(paths, reference, image_error):
    """Mean V and C over a method's renders, and the standard error of that V."""
    vs, cs = [], []
    for path in paths:
        stem = os.path.splitext(path)[0]
        with open(stem + ".json") as f:
            stats = json.load(f)
        vs.append(relmse(image_error, path, reference) * stats["spp"]["mean"])
        # Rays, as rrs_headroom counts C1 (the cost model of a --cost work render differs).
        cs.append(stats["rays"]["total"] / stats["camera_samples"])
    n = len(vs)
    mean_v = sum(vs) / n
    se_v = math.sqrt(sum((v - mean_v) ** 2 for v in vs) / (n - 1) / n) if n > 1 else 0.0
    return mean_v, sum(cs) / n, se_v


def needed_gain(goal_vc, v1, c1, baseline_product):
    need = needed_product(goal_vc, v1, c1)
    return baseline_product / need if need > 0 else math.inf


def table(v1, c1, figures, baseline, goals, v1_error=0.0, v_errors=None):
    """figures: method -> (V, C). goals: method -> factor over that method's V C.
    v1_error, v_errors (method -> error of V): standard errors; each needed gain also gets
    the range it spans with V1 and the goal method's V each moved by two of them (the
    baseline's product held), since near a goal's limit the gain is very sensitive."""
    v_errors = v_errors or {}
    vb, cb = figures[baseline]
    pb = continuation_product(vb, cb, v1, c1)
    out = {"v1": v1, "c1": c1, "baseline": baseline,
           "baseline_over_floor": vb * cb / floor_product(vb, cb, v1, c1), "methods": {},
           "needed_gain": {}}
    for m, (v, c) in figures.items():
        p = continuation_product(v, c, v1, c1)
        out["methods"][m] = {"V": v, "C": c, "prefix_share_of_V": v1 / v, "prefix_share_of_C": c1 / c,
                             "continuation_gain_over_baseline": pb / p if p > 0 else math.inf,
                             "ceiling_over_this_method": v * c / (v1 * c1)}
    out["needed_gain_range"] = {}
    for m, goal in goals.items():
        v, c = figures[m]
        name = "%gx %s" % (goal, m)
        out["needed_gain"][name] = needed_gain(v * c / goal, v1, c1, pb)
        dv, dv1 = 2 * v_errors.get(m, 0.0), 2 * v1_error
        spread = [needed_gain((v + a) * c / goal, v1 + b, c1, pb)
                  for a in (-dv, dv) for b in (-dv1, dv1)]
        out["needed_gain_range"][name] = [min(spread), max(spread)]
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--headroom", required=True, help="rrs_headroom's JSON")
    parser.add_argument("--reference", required=True, help="the reference EXR")
    parser.add_argument("--method", action="append", required=True, metavar="NAME=A.exr,B.exr")
    parser.add_argument("--baseline", default="adrrs")
    parser.add_argument("--goal", action="append", default=[], metavar="METHOD=FACTOR")
    parser.add_argument("--image-error", default=os.path.join(ROOT, "build", "tests", "bench",
                                                              "image_error"))
    args = parser.parse_args()
    with open(args.headroom) as f:
        headroom = json.load(f)
    figures, v_errors = {}, {}
    for spec in args.method:
        name, _, files = spec.partition("=")
        if not files:
            sys.exit("--method %s: expected NAME=render.exr[,render.exr...]" % spec)
        v, c, se = method_figures(files.split(","), args.reference, args.image_error)
        figures[name] = (v, c)
        v_errors[name] = se
    if args.baseline not in figures:
        sys.exit("--baseline %s: not among the --method names" % args.baseline)
    goals = {}
    for spec in args.goal:
        name, _, factor = spec.partition("=")
        if name not in figures or not factor:
            sys.exit("--goal %s: expected METHOD=FACTOR with a --method name" % spec)
        goals[name] = float(factor)
    try:
        result = table(headroom["v1"], headroom["c1_rays"], figures, args.baseline, goals,
                       headroom.get("v1_standard_error", 0.0), v_errors)
    except ValueError as e:
        sys.exit("headroom_table: %s" % e)
    print(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()
