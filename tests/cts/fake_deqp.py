#!/usr/bin/env python3
"""A stand-in for deqp-vk, to test cts-subset/deqp.py without the real one.

It takes deqp's --deqp-caselist-file and --deqp-log-filename, runs the cases
in sorted order (as deqp runs its tree order, not the file's) and logs each
as a .qpa record. What a case does is named by its last name component:
pass*, fail*, notsupported*, crash* (the process dies with SIGSEGV mid-case),
hang* (sleeps until killed), missing* (not in "this build": silently skipped).
Like deqp-vk it ends its log with #endSession and exits 1 if a case failed.
$FAKE_DEQP_CALLS, when set, gets one JSON line per invocation (arguments,
cwd, pid, VK_ICD_FILENAMES, cases). $FAKE_DEQP_BROKEN=1 makes it fail at startup.
"""

import json
import os
import signal
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cts_test_support import open_record, record  # noqa: E402


def main():
    args = dict(a.split("=", 1) for a in sys.argv[1:] if a.startswith("--") and "=" in a)
    if os.environ.get("FAKE_DEQP_BROKEN") == "1":
        print("FATAL ERROR: no Vulkan device found")
        return 1
    with open(args["--deqp-caselist-file"], encoding="utf-8") as f:
        cases = [line.strip() for line in f if line.strip()]
    if os.environ.get("FAKE_DEQP_CALLS"):
        with open(os.environ["FAKE_DEQP_CALLS"], "a", encoding="utf-8") as f:
            f.write(json.dumps({"argv": sys.argv[1:], "cwd": os.getcwd(), "pid": os.getpid(),
                                "icd": os.environ.get("VK_ICD_FILENAMES"), "cases": cases}) + "\n")
    with open(args["--deqp-log-filename"], "a", encoding="utf-8") as log:
        log.write("#sessionInfo releaseName fake\n\n#beginSession\n")
        failed = False
        for case in sorted(cases):
            kind = case.rsplit(".", 1)[-1]
            print(f"Test case '{case}'..", flush=True)
            if kind.startswith("missing"):
                continue
            if kind.startswith("crash") or kind.startswith("hang"):
                log.write(open_record(case))
                log.flush()
                if kind.startswith("crash"):
                    os.kill(os.getpid(), signal.SIGSEGV)
                time.sleep(600)
            status = {"pass": "Pass", "fail": "Fail", "notsupported": "NotSupported"}[kind.rstrip("0123456789")]
            failed = failed or status == "Fail"
            log.write(record(case, status, f"{status} from the fake, with a comma"))
        log.write("\n#endSession\n")
    # As deqp-vk: status 1 when a case failed, even though the run completed.
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
