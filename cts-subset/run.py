#!/usr/bin/env python3
"""Mosaic's conformance runner: runs deqp-vk (or reads its logs) on the case
list, writes mosaic-open-results.csv, and reports per group, against lavapipe
and against the committed baseline. See README.md.

Exit status: 0 done (or skipped: no deqp-vk), 1 regressions against the
baseline, 2 error, 130 interrupted.
"""

import argparse
import os
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import caselist  # noqa: E402
import deqp  # noqa: E402
import qpa  # noqa: E402
import results  # noqa: E402

SKIP_MESSAGE = ("cts-subset: SKIPPED: no deqp-vk given (set DEQP_VK=/path/to/deqp-vk or pass --deqp); "
                "nothing was run")


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--deqp", help="deqp-vk executable (default: $DEQP_VK)")
    p.add_argument("--deqp-cwd", help="folder deqp-vk runs in, for its data files (default: its own)")
    p.add_argument("--deqp-arg", action="append", default=[], metavar="ARG",
                   help="extra argument for deqp-vk, e.g. --deqp-arg=--deqp-watchdog=enable (repeatable)")
    p.add_argument("--build", default=str(caselist.REPO_ROOT / "build"),
                   help="Mosaic build folder holding mosaic_icd.x86_64.json (default: <repo>/build)")
    p.add_argument("--caselist", default=str(caselist.DEFAULT_CASELIST), help="case list (default: cts-subset/caselist.txt)")
    p.add_argument("--group", action="append", default=[], metavar="PREFIX",
                   help="run only cases under this group, e.g. dEQP-VK.api (repeatable)")
    p.add_argument("--from-qpa", action="append", default=[], metavar="FILE",
                   help="read results from an existing deqp log instead of running deqp-vk (repeatable)")
    p.add_argument("--workdir", help="folder for batch logs (default: <build>/cts-subset)")
    p.add_argument("--out", help="results CSV to write (default: <workdir>/mosaic-open-results.csv)")
    p.add_argument("--reference", help="lavapipe results CSV (default: <shared>/cts/lavapipe-open-results.csv)")
    p.add_argument("--baseline", default=str(caselist.DEFAULT_BASELINE), help="baseline CSV (default: cts-subset/baseline.csv)")
    p.add_argument("--update-baseline", action="store_true",
                   help="write this run's results into the baseline instead of failing on regressions")
    p.add_argument("--batch-size", type=int, default=200, help="cases per deqp-vk process (default: 200)")
    p.add_argument("--timeout", type=float, default=900.0, help="seconds per deqp-vk process (default: 900)")
    p.add_argument("--list-limit", type=int, default=200, help="longest list of cases printed (default: 200)")
    return p.parse_args(argv)


def _print_list(title, pairs, limit):
    print(f"\n{title}: {len(pairs)}")
    for new, old in pairs[:limit]:
        print(f"  {new.case}: {old.status} -> {new.status}  ({new.detail})")
    if len(pairs) > limit:
        print(f"  ... and {len(pairs) - limit} more")


def collect(args, build):
    """The run's results (dict case -> CaseResult), or an exit status."""
    if args.from_qpa:
        found = {}
        for path in args.from_qpa:
            for r in qpa.parse_file(path):
                found[r.case] = r
        selected = caselist.select_groups(list(found), args.group)
        print(f"read {len(selected)} results from {len(args.from_qpa)} log(s)")
        return {c: found[c] for c in selected}

    exe = args.deqp or os.environ.get("DEQP_VK")
    if not exe:
        print(SKIP_MESSAGE)
        return 0
    if not (os.path.isfile(exe) and os.access(exe, os.X_OK)):
        print(f"cts-subset: error: deqp-vk '{exe}' is not an executable file", file=sys.stderr)
        return 2
    icd = build / "mosaic_icd.x86_64.json"
    if not icd.is_file():
        print(f"cts-subset: error: {icd} not found; build Mosaic first (or pass --build)", file=sys.stderr)
        return 2
    cases = caselist.select_groups(caselist.load_caselist(args.caselist), args.group)
    if not cases:
        print(f"cts-subset: error: no case of {args.caselist} is in the groups {args.group}", file=sys.stderr)
        return 2
    workdir = Path(args.workdir) if args.workdir else build / "cts-subset"
    config = deqp.DeqpConfig(deqp=Path(exe).resolve(), icd_json=icd.resolve(), workdir=workdir.resolve(),
                             cwd=Path(args.deqp_cwd).resolve() if args.deqp_cwd else None,
                             batch_size=args.batch_size, timeout=args.timeout, extra_args=args.deqp_arg)
    runner = deqp.Runner(config)
    print(f"running {len(cases)} cases with {exe} on {icd}")
    try:
        return runner.run(cases)
    except (deqp.DeqpError, KeyboardInterrupt) as e:
        interrupted = isinstance(e, KeyboardInterrupt)
        print("cts-subset: interrupted" if interrupted else f"cts-subset: error: {e}", file=sys.stderr)
        if runner.results:
            partial = workdir / "mosaic-open-results.partial.csv"
            results.write_csv(partial, runner.results)
            print(f"cts-subset: the {len(runner.results)} results so far are in {partial}", file=sys.stderr)
        return 130 if interrupted else 2


def report(args, found):
    """Prints the tables and comparisons; returns the exit status."""
    shared = caselist.find_shared_dir()
    ref_path = Path(args.reference) if args.reference else (shared / "cts" / "lavapipe-open-results.csv" if shared else None)
    reference = results.read_csv(ref_path) if ref_path and ref_path.is_file() else None
    print()
    print(results.format_table(results.group_table(found, reference), reference is not None))
    if reference is None:
        print("\n(no lavapipe reference: shared/ not found; set MOSAIC_SHARED_DIR or pass --reference)")
    else:
        bugs = results.lavapipe_bugs(found, reference)
        _print_list("Cases lavapipe passes and Mosaic does not (bugs)", [(m, ref) for m, ref in bugs],
                    args.list_limit)

    baseline_path = Path(args.baseline)
    baseline = results.read_csv(baseline_path) if baseline_path.is_file() else {}
    if args.update_baseline:
        merged = results.merge_into_baseline(baseline, found)
        results.write_csv(baseline_path, merged)
        print(f"\nbaseline {baseline_path} updated: {len(merged)} cases")
        return 0
    if not baseline_path.is_file():
        print(f"\nno baseline at {baseline_path}: nothing to compare")
        return 0
    regressions, improvements, unknown = results.compare_with_baseline(found, baseline)
    _print_list("Regressions against the baseline", regressions, args.list_limit)
    _print_list("Improvements against the baseline (run with --update-baseline to keep them)", improvements,
                args.list_limit)
    if unknown:
        print(f"\n{len(unknown)} cases are not in the baseline")
    return 1 if regressions else 0


def main(argv=None):
    args = parse_args(sys.argv[1:] if argv is None else argv)
    build = Path(args.build)
    found = collect(args, build)
    if isinstance(found, int):
        return found
    workdir = Path(args.workdir) if args.workdir else build / "cts-subset"
    out = Path(args.out) if args.out else workdir / "mosaic-open-results.csv"
    out.parent.mkdir(parents=True, exist_ok=True)
    results.write_csv(out, found)
    print(f"wrote {len(found)} results to {out}")
    return report(args, found)


if __name__ == "__main__":
    sys.exit(main())
