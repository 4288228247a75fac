"""End-to-end tests of cts-subset/run.py as a process: the skip without
deqp-vk, the --from-qpa pipeline with its baseline verdict, and batch runs of
a fake deqp-vk (fake_deqp.py) that crashes, hangs and skips cases."""

import json
import os
import signal
import subprocess
import sys
import tempfile
import time
import unittest
from pathlib import Path

from cts_test_support import FAKE_DEQP, RUN_PY, SESSION_HEADER, record

import results


class RunPyTest(unittest.TestCase):
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory()
        self.tmp = Path(self._tmp.name)
        self.build = self.tmp / "build"
        self.build.mkdir()
        (self.build / "mosaic_icd.x86_64.json").write_text("{}\n")
        self.out = self.tmp / "out.csv"
        self.calls = self.tmp / "calls.jsonl"

    def tearDown(self):
        self._tmp.cleanup()

    def run_py(self, *args, env_extra=None, deqp=None):
        env = {k: v for k, v in os.environ.items() if k != "DEQP_VK"}
        env["PYTHONDONTWRITEBYTECODE"] = "1"
        env["FAKE_DEQP_CALLS"] = str(self.calls)
        if deqp:
            env["DEQP_VK"] = str(deqp)
        env.update(env_extra or {})
        # An empty baseline unless the test names one: no surprise from the committed file.
        base = [] if "--baseline" in args else ["--baseline", str(self.tmp / "no-baseline.csv")]
        return subprocess.run([sys.executable, str(RUN_PY), "--build", str(self.build), "--out", str(self.out),
                               "--workdir", str(self.tmp / "work"), *base, *args],
                              capture_output=True, text=True, env=env, timeout=120)

    def write(self, name, text):
        path = self.tmp / name
        path.write_text(text)
        return path

    # -- without deqp-vk -------------------------------------------------
    def test_without_deqp_it_says_it_skipped_and_exits_zero(self):
        proc = self.run_py()
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assertIn("SKIPPED: no deqp-vk given", proc.stdout)
        self.assertIn("DEQP_VK", proc.stdout)
        self.assertFalse(self.out.exists())

    def test_a_deqp_that_is_not_executable_is_an_error(self):
        proc = self.run_py(deqp=self.write("not-deqp", "text"))
        self.assertEqual(proc.returncode, 2)
        self.assertIn("not an executable", proc.stderr)

    # -- from an existing log --------------------------------------------
    def sample_log(self):
        return self.write("log.qpa", SESSION_HEADER + record("dEQP-VK.api.x.one", "Pass")
                          + record("dEQP-VK.api.x.two", "Fail", "wrong, badly")
                          + record("dEQP-VK.draw.three", "NotSupported", "no")
                          + "\n#beginTestCaseResult dEQP-VK.draw.four\n<?xml")  # died here

    def test_from_qpa_writes_the_csv_and_the_table(self):
        proc = self.run_py("--from-qpa", str(self.sample_log()),
                           "--reference", str(self.write("lvp.csv", "dEQP-VK.api.x.two,Pass,Pass\n")))
        self.assertEqual(proc.returncode, 0, proc.stdout + proc.stderr)
        self.assertEqual(self.out.read_text().splitlines(),
                         ["dEQP-VK.api.x.one,Pass,Pass", "dEQP-VK.api.x.two,Fail,wrong; badly",
                          "dEQP-VK.draw.three,NotSupported,no",
                          "dEQP-VK.draw.four,Crash,process ended during this case"])
        rows = {line.split()[0]: line.split()[1:] for line in proc.stdout.splitlines()
                if line.startswith(("dEQP-VK.api ", "dEQP-VK.draw ", "Total "))}
        # Cases Pass Fail Crash Timeout NotSupported Warning Other lvp-Pass Bugs
        self.assertEqual(rows["dEQP-VK.api"], ["2", "1", "1", "0", "0", "0", "0", "0", "1", "1"])
        self.assertEqual(rows["dEQP-VK.draw"], ["2", "0", "0", "1", "0", "1", "0", "0", "0", "0"])
        self.assertEqual(rows["Total"][0], "4")
        self.assertIn("Cases lavapipe passes and Mosaic does not (bugs): 1", proc.stdout)
        self.assertIn("dEQP-VK.api.x.two: Pass -> Fail", proc.stdout)

    def test_group_filter_applies_to_logs(self):
        proc = self.run_py("--from-qpa", str(self.sample_log()), "--group", "dEQP-VK.draw")
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assertEqual([line.split(",")[0] for line in self.out.read_text().splitlines()],
                         ["dEQP-VK.draw.three", "dEQP-VK.draw.four"])

    def test_regression_against_the_baseline_exits_one(self):
        baseline = self.write("baseline.csv", "dEQP-VK.api.x.one,Pass,Pass\ndEQP-VK.api.x.two,Pass,Pass\n"
                                              "dEQP-VK.draw.three,NotSupported,no\ndEQP-VK.other,Pass,Pass\n")
        proc = self.run_py("--from-qpa", str(self.sample_log()), "--baseline", str(baseline))
        self.assertEqual(proc.returncode, 1, proc.stdout + proc.stderr)
        self.assertIn("Regressions against the baseline: 1", proc.stdout)
        self.assertIn("dEQP-VK.api.x.two: Pass -> Fail", proc.stdout)
        self.assertIn("1 cases are not in the baseline", proc.stdout)  # draw.four

    def test_no_regression_exits_zero_and_update_merges(self):
        baseline = self.write("baseline.csv", "dEQP-VK.api.x.two,Crash,\ndEQP-VK.other,Pass,Pass\n")
        proc = self.run_py("--from-qpa", str(self.sample_log()), "--baseline", str(baseline))
        self.assertEqual(proc.returncode, 0, proc.stdout)
        self.assertIn("Regressions against the baseline: 0", proc.stdout)
        proc = self.run_py("--from-qpa", str(self.sample_log()), "--baseline", str(baseline), "--update-baseline")
        self.assertEqual(proc.returncode, 0, proc.stdout)
        merged = results.read_csv(baseline)
        self.assertEqual(len(merged), 5)
        self.assertEqual(merged["dEQP-VK.other"].status, "Pass")
        self.assertEqual(merged["dEQP-VK.api.x.two"].status, "Fail")

    # -- with a (fake) deqp-vk -------------------------------------------
    def calls_made(self):
        return [json.loads(line) for line in self.calls.read_text().splitlines()]

    def test_batches_resume_after_a_crash_and_a_hang(self):
        cases = ["dEQP-VK.g.pass1", "dEQP-VK.g.crash1", "dEQP-VK.g.fail1", "dEQP-VK.g.hang1",
                 "dEQP-VK.g.notsupported1", "dEQP-VK.h.pass2", "dEQP-VK.h.pass3"]
        caselist = self.write("cases.txt", "\n".join(cases) + "\n")
        proc = self.run_py("--caselist", str(caselist), "--batch-size", "5", "--timeout", "3", deqp=FAKE_DEQP)
        self.assertEqual(proc.returncode, 0, proc.stdout + proc.stderr)
        got = results.read_csv(self.out)
        self.assertEqual(list(got), cases)  # written in case-list order
        self.assertEqual({c: r.status for c, r in got.items()},
                         {"dEQP-VK.g.pass1": "Pass", "dEQP-VK.g.crash1": "Crash", "dEQP-VK.g.fail1": "Fail",
                          "dEQP-VK.g.hang1": "Timeout", "dEQP-VK.g.notsupported1": "NotSupported",
                          "dEQP-VK.h.pass2": "Pass", "dEQP-VK.h.pass3": "Pass"})
        self.assertEqual(got["dEQP-VK.g.crash1"].detail, "process ended during this case")
        self.assertEqual(got["dEQP-VK.g.hang1"].detail, "terminated")
        self.assertEqual(got["dEQP-VK.g.fail1"].detail, "Fail from the fake; with a comma")

        calls = self.calls_made()
        # Batch 1 (5 cases, run sorted): crash1 kills the first process; the
        # restart runs fail1 then hangs; the third finishes; batch 2 is one.
        self.assertEqual([sorted(c["cases"]) for c in calls],
                         [sorted(cases[:5]), sorted(["dEQP-VK.g.fail1", "dEQP-VK.g.hang1", "dEQP-VK.g.notsupported1",
                                                     "dEQP-VK.g.pass1"]),
                          ["dEQP-VK.g.notsupported1", "dEQP-VK.g.pass1"], cases[5:]])
        for call in calls:
            self.assertEqual(call["icd"], str((self.build / "mosaic_icd.x86_64.json").resolve()))
            self.assertEqual(call["cwd"], str(FAKE_DEQP.parent))
            for flag in ("--deqp-log-images=disable", "--deqp-log-shader-sources=disable"):
                self.assertIn(flag, call["argv"])
            self.assertTrue(any(a.startswith("--deqp-caselist-file=") for a in call["argv"]))
            self.assertTrue(any(a.startswith("--deqp-log-filename=") for a in call["argv"]))
        self.assertIn("restarting on the 4 cases left", proc.stdout)

    def test_group_selects_cases_given_to_deqp(self):
        caselist = self.write("cases.txt", "dEQP-VK.g.pass1\ndEQP-VK.h.pass2\ndEQP-VK.h.fail3\n")
        proc = self.run_py("--caselist", str(caselist), "--group", "dEQP-VK.h", deqp=FAKE_DEQP)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        self.assertEqual([c["cases"] for c in self.calls_made()], [["dEQP-VK.h.pass2", "dEQP-VK.h.fail3"]])
        self.assertEqual(list(results.read_csv(self.out)), ["dEQP-VK.h.pass2", "dEQP-VK.h.fail3"])

    def test_cases_deqp_does_not_have_are_reported_not_lost(self):
        # The fake exits 1 for the failure, as deqp-vk does: still a finished run.
        caselist = self.write("cases.txt", "dEQP-VK.g.pass1\ndEQP-VK.g.missing1\ndEQP-VK.g.fail1\n")
        proc = self.run_py("--caselist", str(caselist), deqp=FAKE_DEQP)
        self.assertEqual(proc.returncode, 0, proc.stderr)
        got = results.read_csv(self.out)
        self.assertEqual(got["dEQP-VK.g.fail1"].status, "Fail")
        self.assertEqual(got["dEQP-VK.g.missing1"].status, "InternalError")
        self.assertIn("not run by this deqp-vk", got["dEQP-VK.g.missing1"].detail)
        self.assertEqual(len(self.calls_made()), 1)

    def test_a_deqp_that_cannot_start_is_an_error_not_a_loop(self):
        caselist = self.write("cases.txt", "dEQP-VK.g.pass1\ndEQP-VK.g.pass2\n")
        proc = self.run_py("--caselist", str(caselist), deqp=FAKE_DEQP, env_extra={"FAKE_DEQP_BROKEN": "1"})
        self.assertEqual(proc.returncode, 2)
        self.assertIn("without running a case", proc.stderr)
        self.assertIn("no Vulkan device found", proc.stderr)

    def test_interrupt_stops_deqp_and_keeps_results(self):
        caselist = self.write("cases.txt", "dEQP-VK.g.fail1\ndEQP-VK.g.hang1\n")
        env = {k: v for k, v in os.environ.items() if k != "DEQP_VK"}
        env.update(PYTHONDONTWRITEBYTECODE="1", FAKE_DEQP_CALLS=str(self.calls), DEQP_VK=str(FAKE_DEQP))
        work = self.tmp / "work"
        proc = subprocess.Popen([sys.executable, str(RUN_PY), "--build", str(self.build), "--workdir", str(work),
                                 "--caselist", str(caselist), "--timeout", "120"],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
        deadline = time.monotonic() + 30
        # Wait until the fake is inside the hanging case (its log has the record open).
        while time.monotonic() < deadline and "hang1" not in "".join(
                p.read_text() for p in work.glob("part*.qpa")):
            time.sleep(0.05)
        fake_pid = self.calls_made()[0]["pid"]
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=30)
        self.assertEqual(proc.returncode, 130, err)
        self.assertIn("interrupted", err)
        with self.assertRaises(ProcessLookupError):
            os.kill(fake_pid, 0)
        partial = results.read_csv(work / "mosaic-open-results.partial.csv")
        self.assertEqual(list(partial), ["dEQP-VK.g.fail1"])

    def test_missing_icd_manifest_is_an_error(self):
        (self.build / "mosaic_icd.x86_64.json").unlink()
        proc = self.run_py(deqp=FAKE_DEQP)
        self.assertEqual(proc.returncode, 2)
        self.assertIn("mosaic_icd.x86_64.json not found", proc.stderr)


if __name__ == "__main__":
    unittest.main()
