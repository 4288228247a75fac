"""Parser of deqp's test log format (.qpa).

A .qpa log is a sequence of records between control lines:

    #beginTestCaseResult dEQP-VK.api.foo.bar
    <?xml ...?><TestCaseResult ...> ... <Result StatusCode="Pass">Pass</Result> ...
    #endTestCaseResult

A case that deqp's watchdog stops ends with `#terminateTestCaseResult <status>`
instead, and a case during which the process died has no end at all. The
parser turns each into a CaseResult(case, status, detail), with the status
words of deqp itself, and the detail words lavapipe's results CSV uses for the
two abnormal endings, so that both CSVs compare line by line.

Only the three record markers are control lines inside a record: a body line
such as "#version 450" (a logged shader) is content. Anything outside a record
(session info, noise from a restarted process) is ignored.
"""

import html
import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass

CRASH = "Crash"
TIMEOUT = "Timeout"
INTERNAL_ERROR = "InternalError"
# The detail lavapipe-open-results.csv gives a case whose process died...
CRASH_DETAIL = "process ended during this case"
# ... and a case stopped by deqp's watchdog or by the runner's timeout.
TERMINATED_DETAIL = "terminated"
NO_RESULT_DETAIL = "no <Result> element in the log record"

_BEGIN = "#beginTestCaseResult"
_END = "#endTestCaseResult"
_TERMINATE = "#terminateTestCaseResult"

# For bodies the XML parser refuses (cut short, or with stray bytes).
_RESULT_RE = re.compile(r'<Result\s+StatusCode="([^"]*)"\s*>(.*?)</Result>', re.DOTALL)
_RESULT_EMPTY_RE = re.compile(r'<Result\s+StatusCode="([^"]*)"\s*/>')


@dataclass(frozen=True)
class CaseResult:
    case: str
    status: str
    detail: str


def _one_line(text):
    """Details go into one CSV field: collapse newlines and runs of spaces."""
    return " ".join(text.split())


def _result_from_body(case, body_lines):
    body = "\n".join(body_lines)
    try:
        root = ET.fromstring(body)
        result = root.find("Result")
        if result is None:
            result = next(root.iter("Result"), None)
        if result is not None and result.get("StatusCode"):
            return CaseResult(case, result.get("StatusCode"), _one_line(result.text or ""))
    except ET.ParseError:
        match = _RESULT_RE.search(body)
        if match:
            return CaseResult(case, match.group(1), _one_line(html.unescape(match.group(2))))
        match = _RESULT_EMPTY_RE.search(body)
        if match:
            return CaseResult(case, match.group(1), "")
    return CaseResult(case, INTERNAL_ERROR, NO_RESULT_DETAIL)


def _marker(line, marker):
    """The argument of a control line, or None when the line is not `marker`."""
    if line == marker:
        return ""
    if line.startswith(marker) and line[len(marker)] in " \t":
        return line[len(marker):].strip()
    return None


def parse_lines(lines):
    """Yields a CaseResult per record of an iterable of log lines, in log order."""
    case = None
    body = []
    for raw in lines:
        line = raw.rstrip("\r\n")
        begin = _marker(line, _BEGIN)
        if begin is not None:
            if case is not None:  # a new record while one is open: that one died
                yield CaseResult(case, CRASH, CRASH_DETAIL)
            case, body = (begin or None), []
            continue
        if case is None:
            continue  # outside a record: session info or garbage
        if _marker(line, _END) is not None:
            yield _result_from_body(case, body)
            case = None
            continue
        reason = _marker(line, _TERMINATE)
        if reason is not None:
            yield CaseResult(case, reason or CRASH, TERMINATED_DETAIL)
            case = None
            continue
        body.append(line)
    if case is not None:  # the log stops inside a record
        yield CaseResult(case, CRASH, CRASH_DETAIL)


def parse_text(text):
    return list(parse_lines(text.splitlines()))


def parse_file(path):
    # deqp writes UTF-8, but a log cut mid-character, or with a crashing
    # process's bytes in it, must still parse.
    with open(path, encoding="utf-8", errors="replace") as f:
        return list(parse_lines(f))
