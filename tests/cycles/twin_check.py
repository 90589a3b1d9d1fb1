"""The standing cross-check against Blender Cycles: renders each twin-scene case with this
project's renderer and with Cycles, K independent seeds each, and compares the converged
images block by block (block_compare.py). Runs inside Blender:

    blender -b --factory-startup --python-exit-code 2 --python tests/cycles/twin_check.py -- \
        --ears build/ears --out out/cycles [--spp 1024 --seeds 8 ...] CASE.json ...

scripts/cycles-check.sh wraps this. Exit code 0 when every case agrees, 1 when one does not
(2 for an error). Writes, under --out, one folder per case (scene.xml, meshes/, both
renderers' EXRs, result.json, ratios.md) and summary.md / summary.json for all cases.
"""

import argparse
import json
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import block_compare  # noqa: E402
import cycles_scene  # noqa: E402
import twin_scene  # noqa: E402


def parse_args():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    ap = argparse.ArgumentParser(prog="twin_check.py")
    ap.add_argument("cases", nargs="+", help="case description files (JSON)")
    ap.add_argument("--ears", required=True, help="path of this project's ears binary")
    ap.add_argument("--out", required=True, help="output folder")
    ap.add_argument("--spp", type=int, default=None,
                    help="samples per pixel per seed (default: the case's, or 512)")
    ap.add_argument("--seeds", type=int, default=8, help="independent renders per renderer")
    ap.add_argument("--threads", type=int, default=os.cpu_count() or 2)
    ap.add_argument("--block", type=int, default=8, help="block size in pixels")
    ap.add_argument("--alpha", type=float, default=0.01,
                    help="false-alarm probability per case (Sidak-corrected over blocks)")
    ap.add_argument("--floor", type=float, default=0.01,
                    help="relative difference below which a block always agrees")
    ap.add_argument("--res", type=int, default=None, help="override the case's resolution (square)")
    return ap.parse_args(argv)


def render_ours(args, xml, folder, spp):
    images, seconds = [], 0.0
    for k in range(args.seeds):
        out = os.path.join(folder, "ours_%d.exr" % k)
        start = time.time()
        cmd = [args.ears, "render", xml, "--spp", str(spp), "--seed", str(1000 + k), "-q",
               "--threads", str(args.threads), "-o", out]
        if args.res:
            cmd += ["--res", "%dx%d" % (args.res, args.res)]
        done = subprocess.run(cmd, capture_output=True, text=True)
        seconds += time.time() - start
        if done.returncode != 0:
            raise RuntimeError("ears failed on %s:\n%s" % (xml, done.stderr))
        images.append(cycles_scene.load_exr(out))
    return images, seconds


def render_cycles(args, case, folder, spp):
    scene = cycles_scene.build(case, spp, args.threads)
    images, seconds = [], 0.0
    for k in range(args.seeds):
        out = os.path.join(folder, "cycles_%d.exr" % k)
        start = time.time()
        cycles_scene.render(scene, 2000 + k, out)
        seconds += time.time() - start
        images.append(cycles_scene.load_exr(out))
    return images, seconds


def run_case(args, path):
    case = twin_scene.load_case(path)
    if args.res:
        case["resolution"] = [args.res, args.res]
    spp = args.spp or int(case.get("spp", 512))
    folder = os.path.join(args.out, case["name"])
    os.makedirs(folder, exist_ok=True)
    xml = twin_scene.write_ears_scene(case, folder)
    ours, t_ours = render_ours(args, xml, folder, spp)
    theirs, t_cycles = render_cycles(args, case, folder, spp)
    result = block_compare.compare(ours, theirs, args.block, args.alpha, args.floor)
    result.update({"case": case["name"], "description": case.get("description", ""),
                   "spp_per_seed": spp, "seeds": args.seeds, "resolution": case["resolution"],
                   "seconds_ours": t_ours, "seconds_cycles": t_cycles})
    with open(os.path.join(folder, "result.json"), "w") as f:
        json.dump(result, f, indent=1)
    with open(os.path.join(folder, "ratios.md"), "w") as f:
        f.write("Block ratios ours / Cycles for case `%s` (%d x %d px blocks; bold: "
                "disagreeing blocks)\n\n" % (case["name"], args.block, args.block))
        f.write(block_compare.ratio_table(result) + "\n")
    verdict = "agrees" if result["passed"] else "DISAGREES (%d blocks)" % len(result["failures"])
    print("cycles-check: %-22s mean ratio %.4f, blocks %.3f..%.3f: %s  (ours %.0f s, "
          "Cycles %.0f s)" % (case["name"], result["mean_ratio"], result["min_ratio"],
                              result["max_ratio"], verdict, t_ours, t_cycles), flush=True)
    for fail in result["failures"][:5]:
        print("    block %s: ours %.5g Cycles %.5g ratio %.3f p %.2g" % (
            fail["block"], fail["ours"], fail["cycles"], fail["ratio"], fail["p"]), flush=True)
    return result


def main():
    args = parse_args()
    os.makedirs(args.out, exist_ok=True)
    results = [run_case(args, path) for path in args.cases]
    summary = [{k: r[k] for k in ("case", "description", "mean_ratio", "min_ratio", "max_ratio",
                                  "passed", "spp_per_seed", "seeds", "resolution")}
               | {"failing_blocks": len(r["failures"])} for r in results]
    with open(os.path.join(args.out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)
    with open(os.path.join(args.out, "summary.md"), "w") as f:
        f.write("| case | mean ratio | block ratios (min..max) | disagreeing blocks | verdict |\n")
        f.write("|---|---|---|---|---|\n")
        for r in results:
            f.write("| %s | %.4f | %.3f..%.3f | %d of %d | %s |\n" % (
                r["case"], r["mean_ratio"], r["min_ratio"], r["max_ratio"], len(r["failures"]),
                len(r["ratio"]) * len(r["ratio"][0]), "agrees" if r["passed"] else "disagrees"))
    sys.exit(0 if all(r["passed"] for r in results) else 1)


try:
    main()
except SystemExit:
    raise
except Exception as e:  # noqa: BLE001 - any failure must be an error exit, not a pass
    print("cycles-check: error: %s" % e, file=sys.stderr, flush=True)
    sys.exit(2)
