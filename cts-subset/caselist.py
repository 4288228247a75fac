"""The case list Mosaic targets, group selection, and where the shared data is.

caselist.txt holds one dEQP-VK case name per line; '#' starts a comment line.
A group is a name prefix at a dot boundary: `dEQP-VK.api` selects
`dEQP-VK.api.buffer.x` but not `dEQP-VK.apix.y`; a group containing '*' or '?'
is a shell-style pattern over whole case names instead.
"""

import fnmatch
import os
from pathlib import Path

CTS_SUBSET_DIR = Path(__file__).resolve().parent
REPO_ROOT = CTS_SUBSET_DIR.parent
DEFAULT_CASELIST = CTS_SUBSET_DIR / "caselist.txt"
DEFAULT_BASELINE = CTS_SUBSET_DIR / "baseline.csv"
SHARED_ENV = "MOSAIC_SHARED_DIR"


def find_shared_dir(repo_root=REPO_ROOT):
    """The shared data folder: $MOSAIC_SHARED_DIR if set, else <repo>/../shared
    (where CI puts the copy beside the fresh clone). None when it has no cts/."""
    override = os.environ.get(SHARED_ENV)
    candidate = Path(override) if override else Path(repo_root).parent / "shared"
    return candidate if (candidate / "cts").is_dir() else None


def load_caselist(path):
    """Case names in file order, without comments, blanks or repeats."""
    seen = set()
    cases = []
    with open(path, encoding="utf-8") as f:
        for line in f:
            name = line.strip()
            if name and not name.startswith("#") and name not in seen:
                seen.add(name)
                cases.append(name)
    return cases


def matches_group(case, group):
    if any(ch in group for ch in "*?["):
        return fnmatch.fnmatchcase(case, group)
    group = group.rstrip(".")
    return case == group or case.startswith(group + ".")


def select_groups(cases, groups):
    """The cases in at least one of `groups` (all cases when groups is empty)."""
    if not groups:
        return list(cases)
    return [c for c in cases if any(matches_group(c, g) for g in groups)]
