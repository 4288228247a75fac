"""Tests of cts-subset/qpa.py on synthetic logs: normal records, and the ways
real logs go wrong (a crash mid-case, a watchdog stop, truncation, noise)."""

import tempfile
import unittest
from pathlib import Path

from cts_test_support import SESSION_HEADER, open_record, record

import qpa


def statuses(text):
    return [(r.case, r.status, r.detail) for r in qpa.parse_text(text)]


class QpaParserTest(unittest.TestCase):
    def test_complete_records(self):
        log = SESSION_HEADER + record("dEQP-VK.a.one", "Pass") + record("dEQP-VK.a.two", "NotSupported", "no ext")
        self.assertEqual(statuses(log), [("dEQP-VK.a.one", "Pass", "Pass"),
                                         ("dEQP-VK.a.two", "NotSupported", "no ext")])

    def test_detail_is_unescaped_and_on_one_line(self):
        log = record("dEQP-VK.a.x", "Fail", "value < 3 &\n  \"worse\" at foo.cpp:1")
        self.assertEqual(statuses(log), [("dEQP-VK.a.x", "Fail", 'value < 3 & "worse" at foo.cpp:1')])

    def test_log_cut_inside_a_record_gives_a_crash(self):
        full = record("dEQP-VK.a.one", "Pass") + record("dEQP-VK.a.two", "Pass")
        cut = full[:full.index("<Number", full.index("a.two"))]
        self.assertEqual(statuses(cut), [("dEQP-VK.a.one", "Pass", "Pass"),
                                         ("dEQP-VK.a.two", "Crash", qpa.CRASH_DETAIL)])

    def test_record_with_result_but_no_end_is_a_crash(self):
        # deqp writes #endTestCaseResult after the case's deinit: no end
        # means the process died, even if a result was logged.
        full = record("dEQP-VK.a.one", "Pass")
        cut = full[:full.index("#endTestCaseResult")]
        self.assertEqual(statuses(cut), [("dEQP-VK.a.one", "Crash", qpa.CRASH_DETAIL)])

    def test_a_new_record_while_one_is_open_ends_it_as_a_crash(self):
        log = open_record("dEQP-VK.a.died") + record("dEQP-VK.a.next", "Pass")
        self.assertEqual(statuses(log), [("dEQP-VK.a.died", "Crash", qpa.CRASH_DETAIL),
                                         ("dEQP-VK.a.next", "Pass", "Pass")])

    def test_terminated_record_takes_the_status_deqp_gives(self):
        log = (open_record("dEQP-VK.a.slow") + "#terminateTestCaseResult Timeout\n"
               + open_record("dEQP-VK.a.boom") + "#terminateTestCaseResult Crash\n"
               + record("dEQP-VK.a.after", "Pass"))
        self.assertEqual(statuses(log), [("dEQP-VK.a.slow", "Timeout", qpa.TERMINATED_DETAIL),
                                         ("dEQP-VK.a.boom", "Crash", qpa.TERMINATED_DETAIL),
                                         ("dEQP-VK.a.after", "Pass", "Pass")])

    def test_garbage_between_records_is_ignored(self):
        log = ("random words\n#endTestCaseResult\n\x00\x01 binary\n#terminateTestCaseResult Crash\n"
               + record("dEQP-VK.a.one", "Pass")
               + "Segmentation fault (core dumped)\n<Result StatusCode=\"Fail\">stray</Result>\n"
               + "#sessionInfo releaseName again\n#beginSession\n"
               # Newer deqp logs per-case times in a block of their own.
               + "#beginTestsCasesTime\n<TestsCasesTime>\n<Result StatusCode=\"Fail\">x</Result>\n"
               + "</TestsCasesTime>\n#endTestsCasesTime\n"
               + record("dEQP-VK.a.two", "Fail", "bad")
               + "#endSession\n")
        self.assertEqual(statuses(log), [("dEQP-VK.a.one", "Pass", "Pass"), ("dEQP-VK.a.two", "Fail", "bad")])

    def test_broken_xml_still_yields_its_result(self):
        body = record("dEQP-VK.a.x", "QualityWarning", "a & b", extra=" <Text>unclosed <b\n")
        self.assertEqual(statuses(body), [("dEQP-VK.a.x", "QualityWarning", "a & b")])

    def test_record_without_result_is_an_internal_error(self):
        log = ("#beginTestCaseResult dEQP-VK.a.x\n<?xml version=\"1.0\"?>\n<TestCaseResult>\n</TestCaseResult>\n"
               "#endTestCaseResult\n")
        self.assertEqual(statuses(log), [("dEQP-VK.a.x", "InternalError", qpa.NO_RESULT_DETAIL)])

    def test_only_exact_markers_are_control_lines(self):
        shader = " <ShaderSource>\n#version 450\n#extension GL_EXT_foo : enable\n</ShaderSource>\n"
        log = record("dEQP-VK.a.x", "Pass", extra=shader)
        log += "#beginTestCaseResultX dEQP-VK.a.not_a_case\n"
        self.assertEqual(statuses(log), [("dEQP-VK.a.x", "Pass", "Pass")])

    def test_crlf_and_invalid_utf8_in_a_file(self):
        data = (record("dEQP-VK.a.one", "Pass", "caf\u00e9") + record("dEQP-VK.a.two", "Fail")).replace("\n", "\r\n")
        raw = data.encode("utf-8").replace("caf\u00e9".encode("utf-8"), b"caf\xff\xfe")
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "log.qpa"
            path.write_bytes(raw)
            got = [(r.case, r.status) for r in qpa.parse_file(path)]
        self.assertEqual(got, [("dEQP-VK.a.one", "Pass"), ("dEQP-VK.a.two", "Fail")])

    def test_empty_log(self):
        self.assertEqual(qpa.parse_text(""), [])
        self.assertEqual(qpa.parse_text(SESSION_HEADER), [])


if __name__ == "__main__":
    unittest.main()
