#!/usr/bin/env python3
"""A static HTML report of a benchmark suite (tests/bench/suite.py): opens from disk, no
server.

    python3 tests/bench/report.py out/bench/media [--baseline classic] [-o report.html]

Per scene: the reference and every method side by side (first seed), in a viewer with a
zoom (mouse wheel, pixels stay sharp), pan (drag) and a flip control (keys 1..9 or the
buttons; space toggles the last two), crops of the 64 x 64 pixels around the worst error,
false-colour relative-error maps and RRS factor maps where the runs wrote them; the table
of relMSE (mean and spread over seeds) with equal-time speed-ups against the baseline;
relMSE against time (log-log, SVG) when the runs wrote checkpoints; and the Table-1
statistics of the EARS paper (time, spp, rays per second, path length, paths per camera
sample, primary factor) with the per-kind RRS statistics. Images are the renders' sRGB
PNGs at exposure 1 (as written by the renderer); every image links its EXR.
Pure Python 3 standard library.
"""

import argparse
import html
import json
import math
import os
import sys

STYLE = """
body { font-family: sans-serif; margin: 1.5em; color: #222; }
h1 { font-size: 1.5em; } h2 { font-size: 1.2em; margin-top: 2em; border-bottom: 1px solid #ccc; }
table { border-collapse: collapse; margin: 0.6em 0; font-size: 0.9em; }
td, th { border: 1px solid #ccc; padding: 0.2em 0.5em; text-align: right; }
th { background: #f3f3f3; } td.l, th.l { text-align: left; }
.best { font-weight: bold; background: #e8f4e8; }
.strip { display: flex; flex-wrap: wrap; gap: 0.6em; }
.strip figure { margin: 0; text-align: center; font-size: 0.8em; }
.strip img { width: 192px; image-rendering: pixelated; cursor: pointer; border: 1px solid #aaa; }
.viewer { position: relative; width: 512px; height: 512px; overflow: hidden; background: #111;
          border: 1px solid #888; cursor: grab; }
.viewer img { position: absolute; left: 0; top: 0; image-rendering: pixelated;
              transform-origin: 0 0; user-select: none; -webkit-user-drag: none; }
.controls button { margin: 0.1em; } .controls button.on { background: #cde; }
.note { color: #666; font-size: 0.85em; }
"""

SCRIPT = """
function initViewer(id) {
  const box = document.getElementById(id), img = box.querySelector('img');
  const buttons = Array.from(document.querySelectorAll('[data-viewer="' + id + '"]'));
  let scale = 1, x = 0, y = 0, drag = null, current = 0, previous = 0;
  function apply() { img.style.transform = 'translate(' + x + 'px,' + y + 'px) scale(' + scale + ')'; }
  function fit() { const w = img.naturalWidth || 1; scale = box.clientWidth / w; x = 0; y = 0; apply(); }
  function show(i) {
    if (i < 0 || i >= buttons.length) return;
    if (i !== current) previous = current;
    current = i; img.src = buttons[i].dataset.src;
    buttons.forEach((b, k) => b.classList.toggle('on', k === i));
    box.dataset.label = buttons[i].textContent;
  }
  buttons.forEach((b, i) => b.addEventListener('click', () => show(i)));
  img.addEventListener('load', () => { if (!box.dataset.fitted) { fit(); box.dataset.fitted = 1; } });
  box.addEventListener('wheel', e => {
    e.preventDefault();
    const r = box.getBoundingClientRect(), mx = e.clientX - r.left, my = e.clientY - r.top;
    const f = e.deltaY < 0 ? 1.25 : 0.8;
    x = mx - (mx - x) * f; y = my - (my - y) * f; scale *= f; apply();
  });
  box.addEventListener('mousedown', e => { drag = [e.clientX - x, e.clientY - y]; });
  window.addEventListener('mouseup', () => { drag = null; });
  window.addEventListener('mousemove', e => { if (drag) { x = e.clientX - drag[0]; y = e.clientY - drag[1]; apply(); } });
  box.addEventListener('dblclick', fit);
  box.tabIndex = 0;
  box.addEventListener('keydown', e => {
    if (e.key >= '1' && e.key <= '9') show(parseInt(e.key) - 1);
    if (e.key === ' ') { e.preventDefault(); show(previous); }
  });
  document.querySelectorAll('[data-open="' + id + '"]').forEach(el =>
    el.addEventListener('click', () => { show(parseInt(el.dataset.index)); box.focus(); }));
  show(0);
}
document.querySelectorAll('.viewer').forEach(v => initViewer(v.id));
// A self-check a headless browser can read from the DOM: how many images loaded.
window.addEventListener('load', () => {
  const imgs = Array.from(document.images);
  document.body.dataset.imagesTotal = imgs.length;
  document.body.dataset.imagesLoaded = imgs.filter(i => i.complete && i.naturalWidth > 0).length;
});
"""


def esc(s):
    return html.escape(str(s))


def fmt(v, digits=4):
    if v is None:
        return "-"
    if isinstance(v, float):
        if v != 0 and (abs(v) < 1e-3 or abs(v) >= 1e5):
            return "%.*e" % (digits - 1, v)
        return "%.*g" % (digits, v)
    return esc(v)


def png_of(exr):
    return exr[:-4] + ".png" if exr.endswith(".exr") else exr


def mean(values):
    values = [v for v in values if v is not None]
    return sum(values) / len(values) if values else None


def summary_rows(runs, baseline):
    by = {}
    for r in runs:
        by.setdefault(r["method"], []).append(r)
    base = by.get(baseline)

    def work(rs):
        return sum(x["relmse"] * x["seconds"] for x in rs) / len(rs)

    rows = []
    for method, rs in by.items():
        errs = [x["relmse"] for x in rs]
        m = sum(errs) / len(errs)
        spread = (math.sqrt(sum((e - m) ** 2 for e in errs) / (len(errs) - 1)) / m
                  if len(errs) > 1 and m > 0 else 0.0)
        rows.append({"method": method, "seeds": len(rs), "relmse": m, "spread": spread,
                     "speedup": work(base) / work(rs) if base and work(rs) > 0 else None,
                     "runs": rs})
    return rows


def svg_error_over_time(runs):
    """Log-log relMSE against seconds from the runs' checkpoints (mean over seeds per
    method and checkpoint time). None when no run has checkpoints."""
    series = {}
    for r in runs:
        for c in r.get("checkpoints") or []:
            series.setdefault(r["method"], {}).setdefault(c["seconds"], []).append(c["relmse"])
    if not series:
        return None
    pts = {m: sorted((t, sum(v) / len(v)) for t, v in s.items() if t > 0 and v and min(v) > 0)
           for m, s in series.items()}
    allp = [p for s in pts.values() for p in s]
    if len(allp) < 2:
        return None
    lx = [math.log10(p[0]) for p in allp]
    ly = [math.log10(p[1]) for p in allp]
    x0, x1 = min(lx), max(lx) + 1e-9
    y0, y1 = min(ly), max(ly) + 1e-9
    w, h, pad = 520, 300, 46
    colours = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2",
               "#17becf", "#7f7f7f"]

    def px(t):
        return pad + (math.log10(t) - x0) / (x1 - x0) * (w - 2 * pad)

    def py(e):
        return h - pad - (math.log10(e) - y0) / (y1 - y0) * (h - 2 * pad)

    out = ['<svg width="%d" height="%d" xmlns="http://www.w3.org/2000/svg" '
           'font-size="11" font-family="sans-serif">' % (w + 150, h)]
    out.append('<rect x="%d" y="%d" width="%d" height="%d" fill="none" stroke="#888"/>' %
               (pad, pad, w - 2 * pad, h - 2 * pad))
    for decade in range(int(math.floor(y0)), int(math.ceil(y1)) + 1):
        if y0 <= decade <= y1:
            y = py(10 ** decade)
            out.append('<line x1="%d" x2="%d" y1="%.1f" y2="%.1f" stroke="#ddd"/>'
                       '<text x="%d" y="%.1f" text-anchor="end">1e%d</text>' %
                       (pad, w - pad, y, y, pad - 4, y + 4, decade))
    for decade in range(int(math.floor(x0)), int(math.ceil(x1)) + 1):
        for m in (1, 2, 5):
            t = m * 10 ** decade
            if x0 <= math.log10(t) <= x1:
                x = px(t)
                out.append('<line x1="%.1f" x2="%.1f" y1="%d" y2="%d" stroke="#eee"/>'
                           '<text x="%.1f" y="%d" text-anchor="middle">%g</text>' %
                           (x, x, pad, h - pad, x, h - pad + 14, t))
    out.append('<text x="%d" y="%d" text-anchor="middle">seconds</text>' % (w / 2, h - 8))
    out.append('<text x="12" y="%d" transform="rotate(-90 12 %d)" text-anchor="middle">'
               'relMSE</text>' % (h / 2, h / 2))
    for i, (method, p) in enumerate(sorted(pts.items())):
        c = colours[i % len(colours)]
        path = " ".join("%s%.1f,%.1f" % ("M" if k == 0 else "L", px(t), py(e))
                        for k, (t, e) in enumerate(p))
        out.append('<path d="%s" fill="none" stroke="%s" stroke-width="2"/>' % (path, c))
        for t, e in p:
            out.append('<circle cx="%.1f" cy="%.1f" r="2.5" fill="%s"/>' % (px(t), py(e), c))
        out.append('<text x="%d" y="%d" fill="%s">%s</text>' % (w - pad + 10, pad + 14 * i, c,
                                                               esc(method)))
    out.append("</svg>")
    return "\n".join(out)


def scene_section(folder, scene, runs, baseline, index):
    rows = summary_rows(runs, baseline)
    best = min(r["relmse"] for r in rows)
    parts = ["<h2 id=\"%s\">%s</h2>" % (esc(scene), esc(scene))]
    # Table of errors and speed-ups.
    parts.append("<table><tr><th class=l>method</th><th>seeds</th><th>relMSE (mean)</th>"
                 "<th>spread over seeds</th><th>speed-up vs %s</th><th>spp</th>"
                 "<th>Mrays/s</th></tr>" % esc(baseline))
    for r in rows:
        cls = ' class="best"' if r["relmse"] == best else ""
        parts.append("<tr%s><td class=l>%s</td><td>%d</td><td>%s</td><td>%.0f %%</td>"
                     "<td>%s</td><td>%s</td><td>%s</td></tr>" % (
                         cls, esc(r["method"]), r["seeds"], fmt(r["relmse"]),
                         100 * r["spread"], ("%.2fx" % r["speedup"]) if r["speedup"] else "-",
                         fmt(mean(x["spp"] for x in r["runs"]), 5),
                         fmt(mean(x["rays_per_second"] for x in r["runs"]) / 1e6, 3)))
    parts.append("</table>")
    # The viewer: reference first, then each method's first seed, then error maps.
    first = {r["method"]: sorted(r["runs"], key=lambda x: x["seed"])[0] for r in rows}
    ref_exr = runs[0]["reference"]
    entries = [("reference", png_of(ref_exr), ref_exr)]
    for m, run in first.items():
        entries.append((m, png_of(run["image"]), run["image"]))
    for m, run in first.items():
        err = run["image"][:-4] + "_error.png"
        if os.path.exists(os.path.join(folder, err)):
            entries.append((m + " error", err, run["image"]))
    vid = "viewer%d" % index
    parts.append('<div class="controls">' + "".join(
        '<button data-viewer="%s" data-src="%s">%d %s</button>' % (vid, esc(src), i + 1, esc(name))
        for i, (name, src, _) in enumerate(entries)) + "</div>")
    parts.append('<div class="viewer" id="%s"><img alt="%s"></div>' % (vid, esc(scene)))
    parts.append('<p class="note">Wheel: zoom; drag: pan; double-click: fit; keys 1-9: flip; '
                 'space: the previous image. sRGB PNGs at exposure 1; the captions link the '
                 'EXRs. Error maps: per-pixel relative squared error on a log scale, black '
                 '1e-4 to pale yellow 10.</p>')
    parts.append('<div class="strip">')
    for i, (name, src, exr) in enumerate(entries):
        parts.append('<figure><img src="%s" data-open="%s" data-index="%d" alt="%s">'
                     '<figcaption><a href="%s">%s</a></figcaption></figure>' % (
                         esc(src), vid, i, esc(name), esc(exr), esc(name)))
    parts.append("</div>")
    # RRS factor maps where the runs wrote them.
    maps = []
    for m, run in first.items():
        stem = run["image"][:-4]
        found = [(kind, d, "%s_rrs_%s_d%d.png" % (stem, kind, d))
                 for kind in ("surface", "medium") for d in (1, 2, 3)]
        found = [f for f in found if os.path.exists(os.path.join(folder, f[2]))]
        if found:
            maps.append((m, found))
    if maps:
        parts.append("<h3>RRS factor maps (surface and medium vertices, depths 1-3; "
                     "red: roulette, blue: splitting)</h3>"
                     '<div class="strip">')
        for m, found in maps:
            for kind, d, src in found:
                parts.append('<figure><img src="%s" alt=""><figcaption>%s, %s, depth %d'
                             '</figcaption></figure>' % (esc(src), esc(m), kind, d))
        parts.append("</div>")
    svg = svg_error_over_time(runs)
    if svg:
        parts.append("<h3>relMSE over time (mean over seeds)</h3>" + svg)
    # Table 1 of the EARS paper, and the per-kind statistics.
    parts.append("<h3>Statistics (means over seeds)</h3><table><tr><th class=l>method</th>"
                 "<th>time (s)</th><th>spp</th><th>Mrays/s</th><th>path length</th>"
                 "<th>paths / camera sample</th><th>primary factor</th>"
                 "<th>cost / sample</th>"
                 "<th>surface: vertices / factor / split / killed / share of cost</th>"
                 "<th>medium: vertices / factor / split / killed / share of cost</th></tr>")
    for r in rows:
        rs = r["runs"]

        def kind(k, field):
            return mean((x.get("rrs_by_kind") or {}).get(k, {}).get(field) for x in rs)

        def kinds(k):
            return "%s / %s / %s / %s / %s" % (fmt(kind(k, "vertices_per_camera_sample"), 3),
                                               fmt(kind(k, "mean_factor"), 3),
                                               fmt(kind(k, "split_vertices"), 3),
                                               fmt(kind(k, "roulette_kills"), 3),
                                               fmt(kind(k, "cost_share"), 3))
        parts.append("<tr><td class=l>%s</td><td>%s</td><td>%s</td><td>%s</td><td>%s</td>"
                     "<td>%s</td><td>%s</td><td>%s</td><td>%s</td><td>%s</td></tr>" % (
                         esc(r["method"]), fmt(mean(x["seconds"] for x in rs), 4),
                         fmt(mean(x["spp"] for x in rs), 5),
                         fmt(mean(x["rays_per_second"] for x in rs) / 1e6, 3),
                         fmt(mean(x["mean_path_length"] for x in rs), 3),
                         fmt(mean(x["paths_per_camera_sample"] for x in rs), 3),
                         fmt(mean(x["mean_primary_rrs_factor"] for x in rs), 3),
                         fmt(mean(x["mean_cost_per_sample"] for x in rs), 3),
                         kinds("surface"), kinds("medium")))
    parts.append("</table>")
    return "\n".join(parts)


def build(folder, baseline=None, output=None):
    with open(os.path.join(folder, "results.json")) as f:
        data = json.load(f)
    suite = data["suite"]
    baseline = baseline or suite.get("baseline", "classic")
    scenes = []
    for r in data["runs"]:
        if r["scene"] not in scenes:
            scenes.append(r["scene"])
    runs0 = data["runs"][0] if data["runs"] else {}
    body = ["<h1>Benchmark suite <code>%s</code></h1>" % esc(suite["name"]),
            "<p>%s</p>" % esc(suite.get("description", "")),
            '<p class="note">%d renders of %g s per render at %s, seeds %s; references: %s. '
            "Commit %s, %s, %s.</p>" % (
                len(data["runs"]), float(suite["seconds"]),
                "x".join(str(v) for v in suite["resolution"]),
                ", ".join(str(s) for s in suite["seeds"]), esc(json.dumps(suite["reference"])),
                esc(runs0.get("commit", "?")[:12]), esc(runs0.get("machine", "?")),
                esc(runs0.get("date", "?"))),
            "<p>Scenes: " + ", ".join('<a href="#%s">%s</a>' % (esc(s), esc(s)) for s in scenes) +
            ". Files: <a href=\"results.csv\">results.csv</a>, "
            "<a href=\"results.json\">results.json</a>.</p>"]
    for i, scene in enumerate(scenes):
        body.append(scene_section(folder, scene, [r for r in data["runs"] if r["scene"] == scene],
                                  baseline, i))
    page = ("<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>%s</title><style>%s"
            "</style></head><body>%s<script>%s</script></body></html>" % (
                esc(suite["name"]), STYLE, "\n".join(body), SCRIPT))
    output = output or os.path.join(folder, "report.html")
    with open(output, "w") as f:
        f.write(page)
    return output


def referenced_files(report_path):
    """Every src= and href= of a report (for tests: all of them must exist)."""
    import re
    with open(report_path) as f:
        text = f.read()
    return [html.unescape(m) for m in re.findall(r'(?:src|href)="([^"#][^"]*)"', text)]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("folder", help="a suite's output folder (with results.json)")
    ap.add_argument("--baseline", help="method of the speed-ups (default: the suite's)")
    ap.add_argument("-o", "--output", help="report file (default <folder>/report.html)")
    args = ap.parse_args(argv)
    if not os.path.exists(os.path.join(args.folder, "results.json")):
        print("report: error: %s has no results.json (run tests/bench/suite.py first)" %
              args.folder, file=sys.stderr)
        return 2
    path = build(args.folder, args.baseline, args.output)
    missing = [p for p in referenced_files(path)
               if not os.path.exists(os.path.join(os.path.dirname(path), p))]
    print("report: wrote %s%s" % (path, (" (%d referenced files missing)" % len(missing))
                                  if missing else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
