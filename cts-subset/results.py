"""Results of a conformance run: the CSV files, the per-group table, and the
comparisons (with lavapipe, the reference driver; with the committed baseline).

The CSV format is lavapipe-open-results.csv's: one `case,status,detail` line
per case, no header, no quoting; commas inside a detail are written as ';'
(as that file does), so `cut -d, -f2` works on it.
"""

from collections import Counter, OrderedDict

from qpa import CaseResult

PASS = "Pass"
NOT_SUPPORTED = "NotSupported"
# deqp counts these as passes with a remark.
WARNINGS = ("QualityWarning", "CompatibilityWarning")

# Columns of the group table, in order; statuses not named go to "Other"
# (InternalError, ResourceError, DeviceLost, Waiver, ...).
TABLE_COLUMNS = ("Pass", "Fail", "Crash", "Timeout", "NotSupported", "Warning", "Other")


def read_csv(path):
    """Reads a results CSV into an OrderedDict case -> CaseResult (last line wins)."""
    results = OrderedDict()
    with open(path, encoding="utf-8", errors="replace") as f:
        for line in f:
            line = line.rstrip("\r\n")
            if not line.strip() or line.startswith("#"):
                continue
            fields = line.split(",", 2)
            if fields[0] == "case" and len(fields) > 1 and fields[1] == "status":
                continue  # tolerate a header line
            while len(fields) < 3:
                fields.append("")
            results[fields[0]] = CaseResult(fields[0], fields[1], fields[2])
    return results


def write_csv(path, results):
    """Writes CaseResults (an iterable, or a dict's values) in the order given."""
    records = results.values() if hasattr(results, "values") else results
    with open(path, "w", encoding="utf-8") as f:
        for r in records:
            detail = " ".join(r.detail.replace(",", ";").split())
            f.write(f"{r.case},{r.status},{detail}\n")


def group_of(case, level=2):
    """The level-2 group of a case: dEQP-VK.api.buffer.x -> dEQP-VK.api."""
    return ".".join(case.split(".")[:level])


def column_of(status):
    if status in TABLE_COLUMNS and status != "Other":
        return status
    if status in WARNINGS:
        return "Warning"
    return "Other"


def is_pass(status):
    return status == PASS or status in WARNINGS


def rank(status):
    """0 passes, 1 not supported, 2 fails in any way. A case regresses when its
    rank grows: a pass that becomes NotSupported lost a feature, and a
    NotSupported that becomes a failure exposes a broken one."""
    if is_pass(status):
        return 0
    if status == NOT_SUPPORTED:
        return 1
    return 2


def group_table(results, reference=None):
    """Rows (group, Counter) per level-2 group, sorted by group, plus a total
    row. Each Counter has the TABLE_COLUMNS, "Cases", and when a reference is
    given "lvp Pass" (cases lavapipe passes) and "Bugs" (of those, not passed)."""
    rows = OrderedDict()
    total = Counter()
    for r in results.values():
        counts = rows.setdefault(group_of(r.case), Counter())
        for c in (counts, total):
            c["Cases"] += 1
            c[column_of(r.status)] += 1
            if reference is not None:
                ref = reference.get(r.case)
                if ref is not None and ref.status == PASS:
                    c["lvp Pass"] += 1
                    if not is_pass(r.status):
                        c["Bugs"] += 1
    table = [(g, rows[g]) for g in sorted(rows)]
    table.append(("Total", total))
    return table


def format_table(table, with_reference):
    columns = ("Cases",) + TABLE_COLUMNS + (("lvp Pass", "Bugs") if with_reference else ())
    width = max([len("Group")] + [len(g) for g, _ in table])
    widths = [max(len(c), 5) for c in columns]
    lines = ["Group".ljust(width) + "".join(f" {c:>{w}}" for c, w in zip(columns, widths))]
    for group, counts in table:
        if group == "Total":
            lines.append("-" * len(lines[0]))
        lines.append(group.ljust(width) + "".join(f" {counts[c]:>{w}}" for c, w in zip(columns, widths)))
    return "\n".join(lines)


def lavapipe_bugs(results, reference):
    """Cases lavapipe passes and Mosaic does not: (mosaic result, lavapipe result)."""
    bugs = []
    for r in results.values():
        ref = reference.get(r.case)
        if ref is not None and ref.status == PASS and not is_pass(r.status):
            bugs.append((r, ref))
    return bugs


def compare_with_baseline(results, baseline):
    """(regressions, improvements, not_in_baseline): lists of (new, old)
    CaseResult pairs for cases in both, and the new cases' names. Baseline
    cases that were not run (a --group run) are not compared."""
    regressions, improvements, unknown = [], [], []
    for r in results.values():
        old = baseline.get(r.case)
        if old is None:
            unknown.append(r.case)
        elif rank(r.status) > rank(old.status):
            regressions.append((r, old))
        elif rank(r.status) < rank(old.status):
            improvements.append((r, old))
    return regressions, improvements, unknown


def merge_into_baseline(baseline, results):
    """The baseline with the run's results replacing or adding their cases."""
    merged = OrderedDict(baseline)
    merged.update(results)
    return merged
