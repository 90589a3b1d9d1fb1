#!/usr/bin/env python3
"""Equal-time benchmark suites: every scene x method x seed of a suite file, against one
cached reference per scene, resumably.

    python3 tests/bench/suite.py tests/bench/suites/media.json [--out DIR] [--scenes a,b]
                                  [--methods m1,m2] [--seeds 1,2] [--seconds S] [--dry-run]

A suite file (JSON) names its scenes (file relative to the project root, -D defines,
optional: skipped with a message when the file is absent, extra_methods of its own), the
resolution, the time
budget per render, the methods (per-kind pairs "surface/medium" included), the seeds,
the threads, the baseline of the speed-ups, the reference (its time or spp, method and
seed), and optionally checkpoints (seconds: relMSE over time from each render) and rrs_maps
(true: each render writes its RRS factor maps). A method is a name, or {"label": ..., "method": ..., "options": [...]} for a method
with extra renderer options (e.g. {"label": "ears-rrs+work", "method": "ears-rrs",
"options": ["--cost", "work"]}). Each reference is rendered once and cached under a key of the scene file's bytes,
its defines, the resolution, the reference settings and the renderer's version (the last
commit that changed src/ or media/, where the image is computed; RRS changes cannot bias
a classic-RR reference). Each run is one `ears compare` of one method with one seed; a run
whose result file exists is not rendered again, so an interrupted suite continues where
it stopped. Writes DIR/results.csv and DIR/results.json (every run) and prints the table
of mean relMSE over seeds with its spread and the equal-time speed-up over the baseline.
Pure Python 3 standard library: it runs wherever the renderer builds.
"""

import argparse
import csv
import datetime
import hashlib
import json
import math
import os
import platform
import subprocess
import sys
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


class SuiteError(Exception):
    pass


def load_suite(path):
    try:
        with open(path) as f:
            suite = json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        raise SuiteError("%s: %s" % (path, e))
    for key in ("name", "scenes", "methods", "seeds", "seconds", "resolution", "reference"):
        if key not in suite:
            raise SuiteError("%s: missing '%s'" % (path, key))
    for scene in suite["scenes"]:
        for key in ("name", "file"):
            if key not in scene:
                raise SuiteError("%s: a scene lacks '%s': %s" % (path, key, scene))
    ref = suite["reference"]
    if not ("seconds" in ref or "spp" in ref or "factor" in ref):
        raise SuiteError("%s: the reference needs 'seconds', 'spp' or 'factor' (x seconds)" % path)
    return suite


def git(*args):
    try:
        return subprocess.run(["git", "-C", ROOT] + list(args), capture_output=True, text=True,
                              check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def renderer_version():
    return git("log", "-1", "--format=%H", "--", "src", "media")


def machine():
    cores = os.cpu_count() or 0
    model = ""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return "%s, %d cores, %s" % (platform.node(), cores, model or platform.machine())


def resolution_text(suite, scene):
    w, h = scene.get("resolution", suite["resolution"])
    return "%dx%d" % (w, h)


def defines_of(suite, scene):
    d = dict(suite.get("defines", {}))
    d.update(scene.get("defines", {}))
    return d


def file_name(method):
    return method.replace("/", "+")


def method_spec(entry):
    """(label, method name for --methods, extra options) of a suite's method entry."""
    if isinstance(entry, str):
        return entry, entry, []
    if not isinstance(entry, dict) or "method" not in entry:
        raise SuiteError("a method is a name or {label, method, options}: %r" % (entry,))
    return entry.get("label", entry["method"]), entry["method"], list(entry.get("options", []))


def methods_of(suite, scene):
    return [method_spec(m) for m in suite["methods"] + scene.get("extra_methods", [])]


def reference_key(suite, scene, scene_path, version):
    h = hashlib.sha256()
    with open(scene_path, "rb") as f:
        h.update(f.read())
    h.update(json.dumps({"defines": defines_of(suite, scene),
                         "resolution": resolution_text(suite, scene),
                         "reference": suite["reference"], "seconds": suite["seconds"],
                         "renderer": version}, sort_keys=True).encode())
    return h.hexdigest()[:16]


def common_args(suite, scene):
    args = ["--res", resolution_text(suite, scene), "-q"]
    for k, v in sorted(defines_of(suite, scene).items()):
        args += ["-D", "%s=%s" % (k, v)]
    if suite.get("threads"):
        args += ["--threads", str(suite["threads"])]
    args += suite.get("options", []) + scene.get("options", [])
    return args


def run(cmd, what):
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        raise SuiteError("%s failed (exit %d): %s\n%s" % (what, done.returncode, " ".join(cmd),
                                                        done.stderr.strip()))
    return done


class Progress:
    def __init__(self, total_seconds):
        self.total = total_seconds
        self.done = 0.0
        self.start = time.time()

    def line(self, text, planned):
        elapsed = time.time() - self.start
        left = max(self.total - self.done, 0.0)
        # The budgets say how long renders take; loading and writing add what was seen.
        overhead = elapsed / self.done if self.done > 0 else 1.0
        eta = left * max(overhead, 1.0)
        print("[%5.1f %%, about %s left] %s" % (100.0 * self.done / max(self.total, 1e-9),
                                               format_seconds(eta), text), flush=True)
        self.done += planned


def format_seconds(s):
    s = int(round(s))
    if s >= 3600:
        return "%dh%02dm" % (s // 3600, (s % 3600) // 60)
    if s >= 60:
        return "%dm%02ds" % (s // 60, s % 60)
    return "%ds" % s


def reference_seconds(suite):
    ref = suite["reference"]
    if "seconds" in ref:
        return float(ref["seconds"])
    if "factor" in ref:
        return float(ref["factor"]) * float(suite["seconds"])
    return 0.0


def reference_path(suite, scene, scene_path, out, version):
    key = reference_key(suite, scene, scene_path, version)
    return os.path.join(out, "references", "%s_%s.exr" % (scene["name"], key))


def ensure_reference(suite, scene, scene_path, ears, out, version, progress):
    path = reference_path(suite, scene, scene_path, out, version)
    if os.path.exists(path):
        return path
    os.makedirs(os.path.dirname(path), exist_ok=True)
    ref = suite["reference"]
    cmd = [ears, "reference", scene_path, "-o", path, "--rrs", ref.get("method", "classic"),
           "--seed", str(ref.get("seed", 99))] + common_args(suite, scene)
    if "spp" in ref:
        cmd += ["--spp", str(ref["spp"])]
    else:
        cmd += ["--time", str(reference_seconds(suite))]
    progress.line("reference of %s (%s)" % (scene["name"], " ".join(cmd[3:])),
                  reference_seconds(suite))
    partial = path + ".partial.exr"
    cmd[cmd.index("-o") + 1] = partial
    run(cmd, "reference of " + scene["name"])
    # Renamed only when complete, so an interrupted reference is rendered again.
    for ext in (".exr", ".json", ".png"):
        src = partial[:-len(".exr")] + ext
        if os.path.exists(src):
            os.replace(src, path[:-len(".exr")] + ext)
    return path


def run_one(suite, scene, scene_path, spec, seed, seconds, reference, ears, out, progress):
    label, method, extra = spec
    folder = os.path.join(out, "runs", scene["name"])
    stem = os.path.join(folder, "%s_s%d" % (file_name(label), seed))
    result_path = stem + ".result.json"
    if os.path.exists(result_path):
        with open(result_path) as f:
            return json.load(f), True
    os.makedirs(folder, exist_ok=True)
    progress.line("%s / %s / seed %d (%g s)" % (scene["name"], label, seed, seconds), seconds)
    cmd = [ears, "compare", scene_path, "--reference", reference, "--time", str(seconds),
           "--methods", method, "--baseline", method, "--seed", str(seed), "-o", stem] + \
        common_args(suite, scene) + extra
    # A --seconds override below the suite's budget drops the checkpoints past it.
    checkpoints = [t for t in suite.get("checkpoints", []) if t <= seconds]
    if checkpoints:
        cmd += ["--checkpoints", ",".join("%g" % t for t in checkpoints)]
    if suite.get("rrs_maps"):
        cmd += ["--rrs-maps"]
    start = time.time()
    run(cmd, "%s / %s / seed %d" % (scene["name"], label, seed))
    wall = time.time() - start
    with open(stem + ".json") as f:
        row = json.load(f)[0]
    with open("%s_%s.json" % (stem, file_name(row["method"]))) as f:
        stats = json.load(f)
    result = {
        "suite": suite["name"], "scene": scene["name"], "method": label, "seed": seed,
        "options": extra,
        "budget_seconds": seconds, "seconds": row["seconds"], "spp": row["spp"],
        "relmse": row["relmse"], "mse": row.get("mse"), "checkpoints": row.get("checkpoints", []),
        "rays_per_second": row["rays_per_second"], "rays_per_sample": row["rays_per_sample"],
        "mean_cost_per_sample": stats.get("mean_cost_per_sample"),
        "mean_path_length": stats.get("mean_path_length"),
        "paths_per_camera_sample": stats.get("paths_per_camera_sample"),
        "mean_primary_rrs_factor": stats.get("mean_primary_rrs_factor"),
        "rrs_by_kind": stats.get("rrs_by_kind"),
        "wall_seconds": wall, "commit": git("rev-parse", "HEAD"), "machine": machine(),
        "date": datetime.datetime.now().isoformat(timespec="seconds"),
        "image": os.path.relpath("%s_%s.exr" % (stem, file_name(row["method"])), out),
        "reference": os.path.relpath(reference, out),
    }
    with open(result_path + ".partial", "w") as f:
        json.dump(result, f, indent=1)
    os.replace(result_path + ".partial", result_path)
    return result, False


CSV_FIELDS = ["scene", "method", "seed", "budget_seconds", "seconds", "spp", "relmse", "mse",
              "rays_per_second", "rays_per_sample", "mean_cost_per_sample", "mean_path_length",
              "paths_per_camera_sample", "mean_primary_rrs_factor", "surface_vertices",
              "surface_mean_factor", "surface_split", "surface_killed", "surface_cost_share",
              "medium_vertices", "medium_mean_factor", "medium_split", "medium_killed",
              "medium_cost_share", "wall_seconds", "commit", "machine", "date"]


def flat(result):
    row = {k: result.get(k) for k in CSV_FIELDS}
    kinds = result.get("rrs_by_kind") or {}
    for kind in ("surface", "medium"):
        k = kinds.get(kind, {})
        row[kind + "_vertices"] = k.get("vertices_per_camera_sample")
        row[kind + "_mean_factor"] = k.get("mean_factor")
        row[kind + "_split"] = k.get("split_vertices")
        row[kind + "_killed"] = k.get("roulette_kills")
        row[kind + "_cost_share"] = k.get("cost_share")
    return row


def summarize(results, baseline):
    """Per scene and method: mean relMSE over seeds, its relative spread (standard deviation
    over seeds / mean), and the equal-time speed-up (baseline relMSE x time over the
    method's, each averaged over seeds)."""
    table = {}
    for r in results:
        table.setdefault(r["scene"], {}).setdefault(r["method"], []).append(r)
    out = []
    for scene, methods in table.items():
        def work(rs):
            return sum(x["relmse"] * x["seconds"] for x in rs) / len(rs)
        base = methods.get(baseline)
        for method, rs in methods.items():
            errs = [x["relmse"] for x in rs]
            mean = sum(errs) / len(errs)
            spread = (math.sqrt(sum((e - mean) ** 2 for e in errs) / (len(errs) - 1)) / mean
                      if len(errs) > 1 and mean > 0 else 0.0)
            speedup = work(base) / work(rs) if base and work(rs) > 0 else None
            out.append({"scene": scene, "method": method, "seeds": len(rs), "relmse": mean,
                        "relmse_spread": spread, "speedup": speedup})
    return out


def print_table(summary, baseline):
    print("\n%-22s %-20s %5s %12s %8s %10s" % ("scene", "method", "seeds", "relMSE", "spread",
                                               "vs " + baseline))
    for row in summary:
        sp = "%.2fx" % row["speedup"] if row["speedup"] else "-"
        print("%-22s %-20s %5d %12.5g %7.0f%% %10s" % (row["scene"], row["method"], row["seeds"],
                                                      row["relmse"], 100 * row["relmse_spread"],
                                                      sp))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("suite")
    ap.add_argument("--out", help="output folder (default out/bench/<suite name>)")
    ap.add_argument("--ears", default=os.path.join(ROOT, "build", "ears"))
    ap.add_argument("--scenes", help="comma-separated scene names: only these")
    ap.add_argument("--methods", help="comma-separated methods instead of the suite's")
    ap.add_argument("--seeds", help="comma-separated seeds instead of the suite's")
    ap.add_argument("--seconds", type=float, help="budget per render instead of the suite's")
    ap.add_argument("--reference-factor", type=float,
                    help="reference budget as this multiple of the render budget instead of "
                         "the suite's reference")
    ap.add_argument("--renderer-version",
                    help="commit that keys the cached references instead of the last one that "
                         "changed src/ or media/ (to summarise or extend a finished run after "
                         "later commits; only when those commits do not change images)")
    ap.add_argument("--dry-run", action="store_true", help="list the renders and stop")
    args = ap.parse_args(argv)
    try:
        suite = load_suite(args.suite)
        if args.methods:
            suite["methods"] = args.methods.split(",")
        if args.seeds:
            suite["seeds"] = [int(s) for s in args.seeds.split(",")]
        if args.seconds:
            suite["seconds"] = args.seconds
        if args.reference_factor:
            suite["reference"] = {k: v for k, v in suite["reference"].items()
                                  if k not in ("seconds", "spp")}
            suite["reference"]["factor"] = args.reference_factor
        overrides = [(flag, value) for flag, value in (
            ("--scenes", args.scenes), ("--methods", args.methods), ("--seeds", args.seeds),
            ("--seconds", args.seconds), ("--reference-factor", args.reference_factor)) if value]
        if overrides:
            # The suite's own description names its budgets; say what this run changed.
            suite["description"] = suite.get("description", "") + " [this run: %s]" % " ".join(
                "%s %s" % (flag, "%g" % v if isinstance(v, float) else v) for flag, v in overrides)
        if not os.access(args.ears, os.X_OK):
            raise SuiteError("no renderer at %s (build it: scripts/build.sh)" % args.ears)
        out = args.out or os.path.join(ROOT, "out", "bench", suite["name"])
        os.makedirs(out, exist_ok=True)
        version = args.renderer_version or renderer_version()
        wanted = set(args.scenes.split(",")) if args.scenes else None
        scenes = []
        for scene in suite["scenes"]:
            if wanted and scene["name"] not in wanted:
                continue
            path = os.path.normpath(os.path.join(ROOT, scene["file"]))
            if not os.path.exists(path):
                if scene.get("optional"):
                    print("suite: skipping %s: %s not found" % (scene["name"], path))
                    continue
                raise SuiteError("scene %s: %s not found" % (scene["name"], path))
            scenes.append((scene, path))
        seconds = float(suite["seconds"])
        runs = [(s, p, m, seed) for s, p in scenes for m in methods_of(suite, s)
                for seed in suite["seeds"]]
        if args.dry_run:
            for s, _, m, seed in runs:
                print("%s / %s / seed %d %s" % (s["name"], m[0], seed, " ".join(m[2])))
            return 0
        todo = sum(1 for s, _, m, seed in runs if not os.path.exists(os.path.join(
            out, "runs", s["name"], "%s_s%d.result.json" % (file_name(m[0]), seed))))
        # Only references not yet cached count towards the time left.
        missing_references = sum(1 for scene, path in scenes if not os.path.exists(
            reference_path(suite, scene, path, out, version)))
        progress = Progress(todo * seconds + reference_seconds(suite) * missing_references)
        print("suite %s: %d scenes, %d renders (%d to do) of %g s, renderer %s" % (
            suite["name"], len(scenes), len(runs), todo, seconds, version[:12]), flush=True)
        results = []
        for scene, path in scenes:
            reference = ensure_reference(suite, scene, path, args.ears, out, version, progress)
            # Seed-major, so that the methods take turns: a slow spell of the machine
            # then falls on every method alike rather than on one method's renders.
            for seed in suite["seeds"]:
                for spec in methods_of(suite, scene):
                    r, _ = run_one(suite, scene, path, spec, seed, seconds, reference,
                                   args.ears, out, progress)
                    results.append(r)
        with open(os.path.join(out, "results.json"), "w") as f:
            json.dump({"suite": suite, "runs": results,
                       "summary": summarize(results, suite.get("baseline", "classic"))}, f,
                      indent=1)
        with open(os.path.join(out, "results.csv"), "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=CSV_FIELDS)
            w.writeheader()
            for r in results:
                w.writerow(flat(r))
        print_table(summarize(results, suite.get("baseline", "classic")),
                    suite.get("baseline", "classic"))
        print("\nsuite: wrote %s and %s" % (os.path.join(out, "results.csv"),
                                           os.path.join(out, "results.json")))
        return 0
    except SuiteError as e:
        print("suite: error: %s" % e, file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("\nsuite: interrupted; run the same command again to continue", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
