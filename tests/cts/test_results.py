"""Tests of cts-subset/results.py and caselist.py: CSV files, the group
table, the lavapipe and baseline comparisons, group selection."""

import os
import tempfile
import unittest
from collections import OrderedDict
from pathlib import Path
from unittest import mock

from cts_test_support import REPO_ROOT

import caselist
import results
from qpa import CaseResult


def as_results(*triples):
    return OrderedDict((c, CaseResult(c, s, d)) for c, s, d in triples)


class CsvTest(unittest.TestCase):
    def test_round_trip_in_lavapipe_format(self):
        found = as_results(("dEQP-VK.a.x", "Pass", "Pass"),
                           ("dEQP-VK.a.y", "Fail", "got 1, want 2,\nsee log"),
                           ("dEQP-VK.b.z", "Crash", ""))
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "r.csv"
            results.write_csv(path, found)
            lines = path.read_text().splitlines()
            self.assertEqual(lines, ["dEQP-VK.a.x,Pass,Pass", "dEQP-VK.a.y,Fail,got 1; want 2; see log",
                                     "dEQP-VK.b.z,Crash,"])
            back = results.read_csv(path)
        self.assertEqual(list(back), list(found))
        self.assertEqual(back["dEQP-VK.a.y"].detail, "got 1; want 2; see log")
        self.assertEqual(back["dEQP-VK.b.z"], CaseResult("dEQP-VK.b.z", "Crash", ""))

    def test_reader_tolerates_header_blank_lines_and_commas(self):
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "r.csv"
            path.write_text("case,status,detail\n\ndEQP-VK.a.x,Fail,a, b\ndEQP-VK.a.y,Pass\ndEQP-VK.a.x,Pass,again\n")
            back = results.read_csv(path)
        self.assertEqual(list(back), ["dEQP-VK.a.x", "dEQP-VK.a.y"])
        self.assertEqual(back["dEQP-VK.a.x"], CaseResult("dEQP-VK.a.x", "Pass", "again"))  # last line wins
        self.assertEqual(back["dEQP-VK.a.y"].detail, "")


class GroupTableTest(unittest.TestCase):
    FOUND = as_results(("dEQP-VK.api.a.1", "Pass", ""), ("dEQP-VK.api.a.2", "Fail", "x"),
                       ("dEQP-VK.api.b", "NotSupported", ""), ("dEQP-VK.draw.q", "Crash", ""),
                       ("dEQP-VK.draw.r", "Timeout", ""), ("dEQP-VK.draw.s", "QualityWarning", ""),
                       ("dEQP-VK.draw.t", "InternalError", ""), ("dEQP-VK.api.c", "Pass", ""))
    LAVAPIPE = as_results(("dEQP-VK.api.a.1", "Pass", ""), ("dEQP-VK.api.a.2", "Pass", ""),
                          ("dEQP-VK.api.b", "Pass", ""), ("dEQP-VK.draw.q", "Fail", ""),
                          ("dEQP-VK.draw.r", "Pass", ""), ("dEQP-VK.draw.s", "Pass", ""))

    def test_group_of(self):
        self.assertEqual(results.group_of("dEQP-VK.api.buffer.x.y"), "dEQP-VK.api")
        self.assertEqual(results.group_of("dEQP-VK.info"), "dEQP-VK.info")

    def test_counts_per_group_and_total(self):
        table = dict(results.group_table(self.FOUND))
        self.assertEqual(list(table), ["dEQP-VK.api", "dEQP-VK.draw", "Total"])
        api, draw, total = table["dEQP-VK.api"], table["dEQP-VK.draw"], table["Total"]
        self.assertEqual((api["Cases"], api["Pass"], api["Fail"], api["NotSupported"]), (4, 2, 1, 1))
        self.assertEqual((draw["Cases"], draw["Crash"], draw["Timeout"], draw["Warning"], draw["Other"]),
                         (4, 1, 1, 1, 1))
        self.assertEqual(total["Cases"], 8)
        self.assertEqual(sum(total[c] for c in results.TABLE_COLUMNS), 8)
        self.assertNotIn("lvp Pass", total)

    def test_reference_columns_count_lavapipe_passes_and_bugs(self):
        table = dict(results.group_table(self.FOUND, self.LAVAPIPE))
        # api: lavapipe passes a.1, a.2, b; Mosaic fails a.2 and lacks b.
        self.assertEqual((table["dEQP-VK.api"]["lvp Pass"], table["dEQP-VK.api"]["Bugs"]), (3, 2))
        # draw: lavapipe passes r and s; a QualityWarning counts as a pass.
        self.assertEqual((table["dEQP-VK.draw"]["lvp Pass"], table["dEQP-VK.draw"]["Bugs"]), (2, 1))
        self.assertEqual(table["Total"]["Bugs"], 3)

    def test_formatted_table_has_the_numbers(self):
        text = results.format_table(results.group_table(self.FOUND, self.LAVAPIPE), True)
        rows = {line.split()[0]: line.split()[1:] for line in text.splitlines() if line.startswith(("dEQP", "Total"))}
        header = text.splitlines()[0].replace("lvp Pass", "lvp_Pass").split()[1:]
        self.assertEqual(header, ["Cases", *results.TABLE_COLUMNS, "lvp_Pass", "Bugs"])
        self.assertEqual(rows["dEQP-VK.api"], ["4", "2", "1", "0", "0", "1", "0", "0", "3", "2"])
        self.assertEqual(rows["Total"][0], "8")

    def test_lavapipe_bugs(self):
        bugs = [(m.case, m.status) for m, ref in results.lavapipe_bugs(self.FOUND, self.LAVAPIPE)]
        self.assertEqual(bugs, [("dEQP-VK.api.a.2", "Fail"), ("dEQP-VK.api.b", "NotSupported"),
                                ("dEQP-VK.draw.r", "Timeout")])


class BaselineTest(unittest.TestCase):
    def test_regressions_and_improvements(self):
        baseline = as_results(("c.pass_fail", "Pass", ""), ("c.pass_ns", "Pass", ""), ("c.ns_crash", "NotSupported", ""),
                              ("c.fail_crash", "Fail", ""), ("c.fail_pass", "Fail", ""),
                              ("c.warn_pass", "QualityWarning", ""), ("c.ns_pass", "NotSupported", ""),
                              ("c.not_run", "Pass", ""))
        found = as_results(("c.pass_fail", "Fail", ""), ("c.pass_ns", "NotSupported", ""),
                           ("c.ns_crash", "Crash", ""), ("c.fail_crash", "Crash", ""), ("c.fail_pass", "Pass", ""),
                           ("c.warn_pass", "Pass", ""), ("c.ns_pass", "Pass", ""), ("c.new", "Fail", ""))
        regressions, improvements, unknown = results.compare_with_baseline(found, baseline)
        self.assertEqual([n.case for n, _ in regressions], ["c.pass_fail", "c.pass_ns", "c.ns_crash"])
        self.assertEqual([o.status for _, o in regressions], ["Pass", "Pass", "NotSupported"])
        self.assertEqual([n.case for n, _ in improvements], ["c.fail_pass", "c.ns_pass"])
        self.assertEqual(unknown, ["c.new"])

    def test_merge_keeps_cases_not_run(self):
        merged = results.merge_into_baseline(as_results(("a", "Pass", ""), ("b", "Fail", "")),
                                             as_results(("b", "Pass", ""), ("c", "Crash", "")))
        self.assertEqual([(r.case, r.status) for r in merged.values()], [("a", "Pass"), ("b", "Pass"), ("c", "Crash")])


class CaselistTest(unittest.TestCase):
    CASES = ["dEQP-VK.api.a", "dEQP-VK.api.b.c", "dEQP-VK.apix.d", "dEQP-VK.draw.e", "dEQP-VK.api"]

    def test_group_prefix_stops_at_a_dot(self):
        self.assertEqual(caselist.select_groups(self.CASES, ["dEQP-VK.api"]),
                         ["dEQP-VK.api.a", "dEQP-VK.api.b.c", "dEQP-VK.api"])
        self.assertEqual(caselist.select_groups(self.CASES, ["dEQP-VK.api.b."]), ["dEQP-VK.api.b.c"])
        self.assertEqual(caselist.select_groups(self.CASES, ["dEQP-VK.api.b", "dEQP-VK.draw"]),
                         ["dEQP-VK.api.b.c", "dEQP-VK.draw.e"])
        self.assertEqual(caselist.select_groups(self.CASES, ["dEQP-VK.ap*.[ad]"]), ["dEQP-VK.api.a", "dEQP-VK.apix.d"])
        self.assertEqual(caselist.select_groups(self.CASES, []), self.CASES)
        self.assertEqual(caselist.select_groups(self.CASES, ["dEQP-VK.nothing"]), [])

    def test_load_skips_comments_blanks_and_repeats(self):
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "list.txt"
            path.write_text("# comment\ndEQP-VK.a\n\n  dEQP-VK.b  \ndEQP-VK.a\n")
            self.assertEqual(caselist.load_caselist(path), ["dEQP-VK.a", "dEQP-VK.b"])

    def test_committed_caselist_loads(self):
        cases = caselist.load_caselist(caselist.DEFAULT_CASELIST)
        self.assertGreater(len(cases), 5000)
        self.assertTrue(all(c.startswith("dEQP-VK.") for c in cases))

    def test_shared_dir_is_found_beside_the_repo_or_by_override(self):
        with tempfile.TemporaryDirectory() as tmp:
            repo = Path(tmp) / "repo"
            repo.mkdir()
            with mock.patch.dict(os.environ, {}, clear=False):
                os.environ.pop(caselist.SHARED_ENV, None)
                self.assertIsNone(caselist.find_shared_dir(repo))
                (Path(tmp) / "shared" / "cts").mkdir(parents=True)
                self.assertEqual(caselist.find_shared_dir(repo), Path(tmp) / "shared")
                os.environ[caselist.SHARED_ENV] = str(Path(tmp) / "elsewhere")
                self.assertIsNone(caselist.find_shared_dir(repo))
                (Path(tmp) / "elsewhere" / "cts").mkdir(parents=True)
                self.assertEqual(caselist.find_shared_dir(repo), Path(tmp) / "elsewhere")
        self.assertEqual(caselist.REPO_ROOT, REPO_ROOT)


if __name__ == "__main__":
    unittest.main()
