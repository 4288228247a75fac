"""Running an external deqp-vk on a list of cases, with Mosaic as the driver.

Cases go to deqp-vk in batches (`--deqp-caselist-file`), each batch in a fresh
process that logs to its own .qpa. When the process crashes or is killed at
the batch timeout, the batch is restarted with only the cases that have no
record yet: deqp runs cases in its own tree order, not the file's, so "the
cases after the crash" means exactly those. The case that was running when
the process died is recorded as Crash (or Timeout, when the runner killed it).
"""

import os
import signal
import subprocess
from dataclasses import dataclass, field
from pathlib import Path

import qpa

# Consecutive attempts without a single new record after which deqp-vk is
# judged unable to start (no device, bad arguments, missing data files).
MAX_STALLS = 2


class DeqpError(Exception):
    """deqp-vk could not run at all; the message says what it printed."""


@dataclass
class DeqpConfig:
    deqp: Path                # the deqp-vk executable
    icd_json: Path            # Mosaic's manifest, given to the loader
    workdir: Path             # caselists, .qpa logs and deqp's output go here
    cwd: Path = None          # where deqp-vk runs (its data files); default: its own folder
    batch_size: int = 200
    timeout: float = 900.0    # seconds per process
    extra_args: list = field(default_factory=list)


def _kill_group(proc):
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass  # it ended on its own meanwhile


def _session_ended(log):
    """Whether deqp closed its log normally: it writes #endSession when its
    test log is destroyed at exit, never after a crash or a kill."""
    try:
        with open(log, encoding="utf-8", errors="replace") as f:
            return any(line.rstrip("\r\n") == "#endSession" for line in f)
    except OSError:
        return False


def _tail(path, limit=2000):
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            return f.read()[-limit:]
    except OSError:
        return ""


class Runner:
    def __init__(self, config, progress=print):
        self.config = config
        self.progress = progress
        self.attempt = 0  # deqp-vk processes started
        self.results = {}  # case -> CaseResult so far; kept when a DeqpError ends the run

    def _environment(self):
        env = dict(os.environ)
        # Both names: a newer loader prefers VK_DRIVER_FILES when it is set.
        env["VK_ICD_FILENAMES"] = str(self.config.icd_json)
        env["VK_DRIVER_FILES"] = str(self.config.icd_json)
        return env

    def _log_path(self):
        """The .qpa log of the latest process."""
        return self.config.workdir / f"part{self.attempt:04d}.qpa"

    def _launch(self, cases):
        """Runs deqp-vk once on `cases`; returns (records, exit code, timed out, output path)."""
        self.attempt += 1
        log = self._log_path()
        caselist, output = log.with_suffix(".txt"), log.with_suffix(".out")
        caselist.write_text("".join(c + "\n" for c in cases), encoding="utf-8")
        if log.exists():
            log.unlink()  # a stale log must not pass for this process's
        cmd = [str(self.config.deqp),
               f"--deqp-caselist-file={caselist}",
               f"--deqp-log-filename={log}",
               "--deqp-log-images=disable",
               "--deqp-log-shader-sources=disable",
               *self.config.extra_args]
        cwd = self.config.cwd or Path(self.config.deqp).resolve().parent
        timed_out = False
        with open(output, "wb") as out:
            # Own process group, so that a timeout also kills deqp's children.
            proc = subprocess.Popen(cmd, cwd=cwd, env=self._environment(), stdout=out,
                                    stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                                    start_new_session=True)
            try:
                rc = proc.wait(timeout=self.config.timeout)
            except subprocess.TimeoutExpired:
                timed_out = True
                _kill_group(proc)
                rc = proc.wait()
            except BaseException:
                # Ctrl-C: deqp is in its own session and did not get the
                # signal; do not leave it running. Keep the cases it finished,
                # not the one it was in (that one did not crash).
                _kill_group(proc)
                proc.wait()
                if log.exists():
                    finished = qpa.parse_file(log)
                    if finished and finished[-1].detail == qpa.CRASH_DETAIL:
                        finished.pop()
                    self.results.update((r.case, r) for r in finished if r.case in cases)
                raise
        records = qpa.parse_file(log) if log.exists() else []
        if timed_out and records and records[-1].status == qpa.CRASH \
                and records[-1].detail == qpa.CRASH_DETAIL:
            # The record left open is the case we killed: it hung, not crashed.
            records[-1] = qpa.CaseResult(records[-1].case, qpa.TIMEOUT, qpa.TERMINATED_DETAIL)
        return records, rc, timed_out and not _session_ended(log), output

    def run_batch(self, batch, results):
        """Runs one batch to completion (restarting as needed) into `results`."""
        pending = list(batch)
        stalls = 0
        while pending:
            wanted = set(pending)
            records, rc, timed_out, output = self._launch(pending)
            new = {r.case for r in records if r.case in wanted}
            for r in records:
                if r.case in wanted:
                    results[r.case] = r  # a case logged twice: the last record wins
            pending = [c for c in pending if c not in results]
            if not pending:
                return
            if _session_ended(self._log_path()):
                # deqp went through its whole list yet skipped these: it does
                # not have them. (Its exit status says nothing here: it is 1
                # whenever a case failed.)
                for c in pending:
                    results[c] = qpa.CaseResult(c, qpa.INTERNAL_ERROR,
                                                "not run by this deqp-vk (unknown case name?)")
                return
            if not new:
                stalls += 1
                if stalls >= MAX_STALLS:
                    why = "timed out" if timed_out else f"exited with status {rc}"
                    raise DeqpError(f"deqp-vk {why} {stalls} times without running a case; "
                                    f"its output ({output}) ends with:\n{_tail(output)}")
            else:
                stalls = 0
            why = f"timed out after {self.config.timeout:g} s" if timed_out else f"exited with status {rc}"
            self.progress(f"  deqp-vk {why}; restarting on the {len(pending)} cases left")

    def run(self, cases):
        """Runs all `cases`; returns a dict case -> CaseResult in `cases` order."""
        self.config.workdir.mkdir(parents=True, exist_ok=True)
        for stale in self.config.workdir.glob("part[0-9]*.*"):  # an earlier run's logs
            stale.unlink()
        results = self.results
        size = max(1, self.config.batch_size)
        for start in range(0, len(cases), size):
            batch = cases[start:start + size]
            self.progress(f"batch {start // size + 1}: cases {start + 1}..{start + len(batch)} of {len(cases)}")
            self.run_batch(batch, results)
        return {c: results[c] for c in cases}
