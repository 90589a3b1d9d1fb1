"""The suite report in a real headless browser (Debian's chromium; skipped with exit 77
when it is absent, add it with scripts/install-deps.sh --with-chromium): the page of the
smoke suite loads without console errors, shows its tables and loads every image."""

import os
import re
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import report  # noqa: E402
from test_suite import run_suite  # noqa: E402

FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--allow-file-access-from-files", "--virtual-time-budget=8000",
         "--enable-logging=stderr", "--v=0"]


def main():
    browser = shutil.which("chromium") or shutil.which("chromium-browser")
    if not browser:
        print("report browser test: skipped: chromium is not installed "
              "(scripts/install-deps.sh --with-chromium)")
        return 77
    with tempfile.TemporaryDirectory() as out:
        run_suite(out)
        page = report.build(out)
        profile = os.path.join(out, "profile")
        done = subprocess.run([browser] + FLAGS + ["--user-data-dir=" + profile, "--dump-dom",
                                                   "file://" + page],
                              capture_output=True, text=True, timeout=180)
        dom, log = done.stdout, done.stderr
        failures = []
        console = [l for l in log.splitlines() if "CONSOLE" in l or "Uncaught" in l]
        errors = [l for l in console if re.search(r"error|uncaught", l, re.I)]
        if errors:
            failures.append("console errors:\n" + "\n".join(errors))
        if dom.count("<table") < 4:  # per scene: the relMSE table and the statistics
            failures.append("expected the tables of two scenes, found %d tables" % dom.count("<table"))
        for method in ("classic", "ears-rrs"):
            if ">%s</td>" % method not in dom:
                failures.append("no table row for %s" % method)
        total = re.search(r'data-images-total="(\d+)"', dom)
        loaded = re.search(r'data-images-loaded="(\d+)"', dom)
        if not total or not loaded:
            failures.append("the page's load check did not run (JavaScript failed?)")
        elif int(total.group(1)) == 0 or total.group(1) != loaded.group(1):
            failures.append("%s of %s images loaded" % (loaded.group(1), total.group(1)))
        # A screenshot, for a look when the test fails.
        shot = os.path.join(out, "report.png")
        subprocess.run([browser] + FLAGS + ["--user-data-dir=" + profile,
                                            "--screenshot=" + shot, "--window-size=1200,1600",
                                            "file://" + page],
                       capture_output=True, text=True, timeout=180)
        if not os.path.exists(shot) or os.path.getsize(shot) < 1000:
            failures.append("no screenshot")
        if failures:
            print("\n".join(failures))
            return 1
        print("report browser test: %s images loaded, no console errors" % total.group(1))
        return 0


if __name__ == "__main__":
    sys.exit(main())
