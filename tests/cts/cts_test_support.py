"""Shared by the cts-subset tests: the import path of cts-subset/ and a
writer of synthetic .qpa records in deqp's layout."""

import sys
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parents[2]
CTS_SUBSET = REPO_ROOT / "cts-subset"
RUN_PY = CTS_SUBSET / "run.py"
FAKE_DEQP = Path(__file__).resolve().parent / "fake_deqp.py"
if str(CTS_SUBSET) not in sys.path:
    sys.path.insert(0, str(CTS_SUBSET))

SESSION_HEADER = ('#sessionInfo releaseName test\n'
                  '#sessionInfo targetName "Default"\n'
                  '\n#beginSession\n')


def xml_escape(text):
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


def record(case, status, detail=None, extra=""):
    """One complete record, as deqp writes it."""
    detail = status if detail is None else detail
    return (f"\n#beginTestCaseResult {case}\n"
            '<?xml version="1.0" encoding="UTF-8"?>\n'
            f'<TestCaseResult CasePath="{case}" Version="0.3.4" CaseType="SelfValidate">\n'
            f"{extra}"
            ' <Number Name="TestDuration" Description="Test case duration in microseconds" '
            'Tag="Time" Unit="us">42</Number>\n'
            f' <Result StatusCode="{status}">{xml_escape(detail)}</Result>\n'
            "</TestCaseResult>\n\n#endTestCaseResult\n")


def open_record(case):
    """The start of a record whose process died before it ended."""
    return (f"\n#beginTestCaseResult {case}\n"
            '<?xml version="1.0" encoding="UTF-8"?>\n'
            f'<TestCaseResult CasePath="{case}" Version="0.3.4" CaseType="SelfValidate">\n'
            " <Text>starting</Text>\n")
