"""The smoke suite end to end (run by ctest): suite.py renders its two tiny scenes with two
methods, writes a CSV, a JSON and a report whose every referenced file exists; a second
run renders nothing; removing one run's result renders exactly that one again."""

import csv
import json
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import report  # noqa: E402

EARS = os.environ.get("EARS_BINARY", os.path.join(HERE, "..", "..", "build", "ears"))
SMOKE = os.path.join(HERE, "suites", "smoke.json")


def run_suite(out):
    done = subprocess.run([sys.executable, os.path.join(HERE, "suite.py"), SMOKE, "--out", out,
                           "--ears", EARS], capture_output=True, text=True)
    if done.returncode != 0:
        raise AssertionError("suite.py failed:\n" + done.stdout + done.stderr)
    return done.stdout


class SmokeSuite(unittest.TestCase):
    def test_runs_reports_and_resumes(self):
        with tempfile.TemporaryDirectory() as out:
            first = run_suite(out)
            self.assertIn("(4 to do)", first)
            with open(os.path.join(out, "results.csv")) as f:
                rows = list(csv.DictReader(f))
            self.assertEqual(len(rows), 4)
            for row in rows:
                self.assertGreater(float(row["relmse"]), 0)
                self.assertGreater(float(row["spp"]), 0)
            with open(os.path.join(out, "results.json")) as f:
                data = json.load(f)
            self.assertEqual({r["method"] for r in data["runs"]}, {"classic", "ears-rrs"})
            # Checkpoints give relMSE over time from each render.
            for r in data["runs"]:
                self.assertEqual([c["target"] for c in r["checkpoints"]], [0.5, 1.0])
            path = report.build(out)
            files = report.referenced_files(path)
            self.assertTrue(any(f.endswith("_error.png") for f in files))
            self.assertTrue(any("_rrs_surface_d1.png" in f for f in files))
            missing = [f for f in files if not os.path.exists(os.path.join(out, f))]
            self.assertEqual(missing, [])
            # A second run reuses the references and every finished run.
            self.assertIn("(0 to do)", run_suite(out))
            # An interrupted suite continues where it stopped: one result gone, one render.
            os.remove(os.path.join(out, "runs", "fog-caustic", "ears-rrs_s1.result.json"))
            again = run_suite(out)
            self.assertIn("(1 to do)", again)
            self.assertNotIn("reference of", again)


if __name__ == "__main__":
    unittest.main()
