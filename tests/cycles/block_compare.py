"""Block-by-block comparison of two renderers' converged images, with a tolerance derived
from both images' noise.

Each renderer renders K independent images (different seeds). Per block (default 8x8
pixels) and per renderer, the K block means (averaged over RGB) give a mean and its
standard error; the two means are compared by Welch's t-test. A block disagrees when its
p-value falls below the Sidak-corrected level (alpha over all blocks of the case) and its
ratio also differs from 1 by more than a practical floor (default 1 %): with a few million
samples a block resolves differences far below what matters, and both renderers compute in
single precision. The whole image's mean is tested the same way (one more test in the Sidak
correction): a small bias spread over every block can be significant there while no single
block shows it. A case passes when neither a block nor the image mean disagrees. Pure
Python, so that it runs in Blender's interpreter without extra modules.
"""

import math


def _betacf(a, b, x):
    # Continued fraction of the incomplete beta function (modified Lentz).
    tiny = 1e-300
    qab, qap, qam = a + b, a + 1.0, a - 1.0
    c, d = 1.0, 1.0 - qab * x / qap
    d = 1.0 / (d if abs(d) > tiny else tiny)
    h = d
    for m in range(1, 300):
        m2 = 2 * m
        aa = m * (b - m) * x / ((qam + m2) * (a + m2))
        d = 1.0 + aa * d
        d = 1.0 / (d if abs(d) > tiny else tiny)
        c = 1.0 + aa / c
        c = c if abs(c) > tiny else tiny
        h *= d * c
        aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2))
        d = 1.0 + aa * d
        d = 1.0 / (d if abs(d) > tiny else tiny)
        c = 1.0 + aa / c
        c = c if abs(c) > tiny else tiny
        delta = d * c
        h *= delta
        if abs(delta - 1.0) < 1e-14:
            break
    return h


def regularized_beta(a, b, x):
    if x <= 0:
        return 0.0
    if x >= 1:
        return 1.0
    lbt = math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) + a * math.log(x) + b * math.log(1 - x)
    if x < (a + 1) / (a + b + 2):
        return math.exp(lbt) * _betacf(a, b, x) / a
    return 1.0 - math.exp(lbt) * _betacf(b, a, 1 - x) / b


def two_sided_t_p(t, dof):
    """P(|T| >= |t|) for Student's t with `dof` degrees of freedom."""
    if not math.isfinite(t):
        return 0.0
    return regularized_beta(dof / 2.0, 0.5, dof / (dof + t * t))


def sidak_level(alpha, count):
    return 1.0 - (1.0 - alpha) ** (1.0 / max(1, count))


def block_means(image, block):
    """image: rows of (r, g, b). Returns rows of block means (RGB averaged)."""
    h, w = len(image), len(image[0])
    out = []
    for by in range(0, h, block):
        row = []
        for bx in range(0, w, block):
            total, n = 0.0, 0
            for y in range(by, min(h, by + block)):
                for x in range(bx, min(w, bx + block)):
                    p = image[y][x]
                    total += (p[0] + p[1] + p[2]) / 3.0
                    n += 1
            row.append(total / n)
        out.append(row)
    return out


def _mean_se(values):
    k = len(values)
    m = sum(values) / k
    var = sum((v - m) ** 2 for v in values) / (k - 1)
    return m, math.sqrt(var / k), var


def welch(values_a, values_b):
    """Means, standard errors and the two-sided p-value of Welch's t-test."""
    ma, sea, va = _mean_se(values_a)
    mb, seb, vb = _mean_se(values_b)
    se = math.sqrt(sea * sea + seb * seb)
    if se > 0:
        ka, kb = len(values_a), len(values_b)
        num = (va / ka + vb / kb) ** 2
        den = (va / ka) ** 2 / (ka - 1) + (vb / kb) ** 2 / (kb - 1)
        dof = num / den if den > 0 else ka + kb - 2  # Welch-Satterthwaite
        p = two_sided_t_p((ma - mb) / se, dof)
    else:
        p = 1.0 if ma == mb else 0.0
    return ma, sea, mb, seb, p


def _ratio(a, b):
    return a / b if b > 0 else (1.0 if a == 0 else float("inf"))


def compare(images_a, images_b, block=8, alpha=0.01, floor=0.01):
    """images_a / images_b: K >= 2 independent images per renderer. Returns a dict with
    per-block ratios (a / b), p-values, the failing blocks and the overall verdict."""
    if len(images_a) < 2 or len(images_b) < 2:
        raise ValueError("need at least two independent images per renderer")
    ba = [block_means(img, block) for img in images_a]
    bb = [block_means(img, block) for img in images_b]
    rows, cols = len(ba[0]), len(ba[0][0])
    if (len(bb[0]), len(bb[0][0])) != (rows, cols):
        raise ValueError("the two renderers' images differ in size")
    level = sidak_level(alpha, rows * cols + 1)
    ratio, pvalue, failures = [], [], []
    for y in range(rows):
        rrow, prow = [], []
        for x in range(cols):
            ma, sea, mb, seb, p = welch([b[y][x] for b in ba], [b[y][x] for b in bb])
            r = _ratio(ma, mb)
            rrow.append(r)
            prow.append(p)
            if p < level and abs(r - 1.0) > floor:
                failures.append({"block": [x, y], "ours": ma, "cycles": mb, "ratio": r,
                                 "p": p, "se_ours": sea, "se_cycles": seb})
        ratio.append(rrow)
        pvalue.append(prow)
    image_a = [sum(sum(row) for row in blocks) / (rows * cols) for blocks in ba]
    image_b = [sum(sum(row) for row in blocks) / (rows * cols) for blocks in bb]
    ma, sea, mb, seb, image_p = welch(image_a, image_b)
    mean_ratio = _ratio(ma, mb)
    if image_p < level and abs(mean_ratio - 1.0) > floor:
        failures.append({"block": "image", "ours": ma, "cycles": mb, "ratio": mean_ratio,
                         "p": image_p, "se_ours": sea, "se_cycles": seb})
    finite = [r for row in ratio for r in row if math.isfinite(r)]
    return {
        "block": block, "alpha": alpha, "floor": floor, "level": level,
        "mean_ratio": mean_ratio, "image_p": image_p,
        "ratio": ratio, "p": pvalue, "failures": failures,
        "min_ratio": min(finite) if finite else None,
        "max_ratio": max(finite) if finite else None,
        "passed": not failures,
    }


def ratio_table(result):
    """The block ratios as a Markdown table."""
    cols = len(result["ratio"][0])
    lines = ["| row | " + " | ".join(str(i) for i in range(cols)) + " |",
             "|---" * (cols + 1) + "|"]
    failing = {tuple(f["block"]) for f in result["failures"] if f["block"] != "image"}
    for y, row in enumerate(result["ratio"]):
        cells = []
        for x, r in enumerate(row):
            text = "%.3f" % r if math.isfinite(r) else "-"
            cells.append("**%s**" % text if (x, y) in failing else text)
        lines.append("| %d | " % y + " | ".join(cells) + " |")
    return "\n".join(lines)
