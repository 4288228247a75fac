"""Tests of cts-subset on the real data in shared/cts: the deqp log sample
written by lavapipe, its results CSV and the open case list. The expected
figures are counted here independently of the parser (plain line and regex
scans of the file) and cross-checked with lavapipe-open-results.csv.

Run directly (as ctest does), it exits 77 -- ctest's SKIP_RETURN_CODE --
when shared/ is not there, so the test shows as skipped, not passed."""

import re
import subprocess
import sys
import tempfile
import unittest
from collections import Counter
from pathlib import Path

from cts_test_support import RUN_PY

import caselist
import qpa
import results

SHARED = caselist.find_shared_dir()
SKIP_CODE = 77


@unittest.skipIf(SHARED is None, "shared/cts not found beside the repo (set MOSAIC_SHARED_DIR)")
class SharedSampleTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.sample = SHARED / "cts" / "lavapipe-open-sample.qpa"
        cls.text = cls.sample.read_text(encoding="utf-8")
        cls.records = qpa.parse_file(cls.sample)
        cls.lavapipe = results.read_csv(SHARED / "cts" / "lavapipe-open-results.csv")

    def test_one_record_per_begin_line(self):
        begins = [line.split(" ", 1)[1] for line in self.text.splitlines() if line.startswith("#beginTestCaseResult ")]
        self.assertGreater(len(begins), 100)
        self.assertEqual([r.case for r in self.records], begins)

    def test_status_counts_match_a_grep_of_the_file(self):
        grepped = Counter(re.findall(r'<Result StatusCode="(\w+)"', self.text))
        self.assertEqual(Counter(r.status for r in self.records), grepped)
        self.assertGreater(grepped["Pass"], 0)
        self.assertGreater(grepped["NotSupported"], 0)

    def test_records_agree_with_lavapipe_results_csv(self):
        # The sample is the start of the run that produced the CSV, so every
        # record is in it, and written in our CSV format it gives its very line.
        with tempfile.TemporaryDirectory() as tmp:
            out = Path(tmp) / "sample.csv"
            results.write_csv(out, self.records)
            ours = out.read_text(encoding="utf-8").splitlines()
        csv_lines = {line.split(",", 1)[0]: line for line in
                     (SHARED / "cts" / "lavapipe-open-results.csv").read_text(encoding="utf-8").splitlines()}
        self.assertEqual(ours, [csv_lines[r.case] for r in self.records])
        # And spot checks that name what they expect.
        by_case = {r.case: r for r in self.records}
        self.assertEqual(by_case["dEQP-VK.info.device_layers"].status, "Pass")
        conformance = by_case["dEQP-VK.api.driver_properties.conformance_version"]
        self.assertEqual((conformance.status, conformance.detail),
                         ("Fail", "Wrong driver conformance version (not known) at vktApiDriverPropertiesTests.cpp:117"))

    def test_truncated_sample_ends_with_a_crash(self):
        cut_at = self.text.index("<Result", self.text.index("#beginTestCaseResult", len(self.text) // 2))
        records = qpa.parse_text(self.text[:cut_at])
        expected_cases = [line.split(" ", 1)[1] for line in self.text[:cut_at].splitlines()
                          if line.startswith("#beginTestCaseResult ")]
        self.assertEqual([r.case for r in records], expected_cases)
        self.assertEqual((records[-1].status, records[-1].detail), ("Crash", qpa.CRASH_DETAIL))
        self.assertEqual(records[:-1], self.records[:len(records) - 1])

    def test_committed_caselist_covers_the_open_caselist(self):
        ours = caselist.load_caselist(caselist.DEFAULT_CASELIST)
        theirs = caselist.load_caselist(SHARED / "cts" / "open-caselist.txt")
        self.assertEqual(set(theirs) - set(ours), set())
        self.assertEqual(len(ours), len(self.lavapipe))

    def test_run_py_on_the_sample_reports_against_lavapipe(self):
        # A copy of the sample where one case lavapipe passes now fails.
        victim = "dEQP-VK.info.device_layers"
        start = self.text.index(f"#beginTestCaseResult {victim}\n")
        end = self.text.index("#endTestCaseResult", start)
        body = self.text[start:end].replace('StatusCode="Pass">Pass<', 'StatusCode="Fail">broken<')
        with tempfile.TemporaryDirectory() as tmp:
            log = Path(tmp) / "mosaic.qpa"
            log.write_text(self.text[:start] + body + self.text[end:], encoding="utf-8")
            baseline = Path(tmp) / "baseline.csv"
            results.write_csv(baseline, self.records)  # the unmodified results
            proc = subprocess.run([sys.executable, str(RUN_PY), "--from-qpa", str(log), "--out",
                                   str(Path(tmp) / "out.csv"), "--baseline", str(baseline)],
                                  capture_output=True, text=True, timeout=120)
        self.assertEqual(proc.returncode, 1, proc.stdout + proc.stderr)
        total = next(line for line in proc.stdout.splitlines() if line.startswith("Total "))
        self.assertEqual(total.split()[1], str(len(self.records)))
        lavapipe_passes = sum(self.lavapipe[r.case].status == "Pass" for r in self.records)
        self.assertEqual(total.split()[-2:], [str(lavapipe_passes), "1"])  # lvp Pass, Bugs
        self.assertIn("Cases lavapipe passes and Mosaic does not (bugs): 1", proc.stdout)
        self.assertIn(f"{victim}: Pass -> Fail  (broken)", proc.stdout)
        self.assertIn("Regressions against the baseline: 1", proc.stdout)


if __name__ == "__main__":
    if SHARED is None:
        print(f"SKIPPED: no shared/cts data (looked in ${caselist.SHARED_ENV} if set, "
              f"else {caselist.REPO_ROOT.parent / 'shared'})")
        sys.exit(SKIP_CODE)
    unittest.main()
