"""Run many seeded runs: in this process, on local worker processes, or on a Ray cluster.

Every run is a fresh World of its seed (``rgc.runner.run_tree``) with the faults its seed
draws, so a report depends on the seed alone, not on the worker or what ran there before.
Workers are spawned, not forked (MuJoCo's rendering contexts and fork do not mix). A run that
raises is a failed run with its reason; a worker process that dies (a crash in native code)
breaks the pool: the runs that were in flight are run again one at a time, and the one that
kills its worker again is recorded as a failure.
"""

from __future__ import annotations

import multiprocessing
import os
import sys
import time
import traceback
from collections import deque
from collections.abc import Callable, Iterable
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from typing import TextIO

from configs.errors import InputError
from rgc.listener import RunListener
from rgc.provenance import source_commit
from rgc.report import BoardReport, Failure, JudgeReport, RunReport
from rgc.runner import RunOptions, run_tree
from sim.faults import FaultProfile, draw_faults
from sim.judge import Judge

Report = RunReport
OnDone = Callable[[Report], None]
RunJob = Callable[["BenchJob"], Report]


@dataclass(frozen=True)
class BenchJob:
    """One run of the bench: everything a worker needs, picklable.

    Attributes:
        rrd: save a rerun recording of the run here (``None``: no recording).
        placement: where the board is put (``sim.placement``; ``random``: drawn).
    """

    tree: str
    seed: int
    profile_name: str
    profile: FaultProfile
    rrd: str | None = None
    placement: str = "random"


def crash_report(tree: str, seed: int, reason: str, wall: float, detail: str = "") -> Report:
    """The report of a run that crashed outside the tree: a failure, nothing measured."""
    return RunReport(
        seed=seed,
        tree=tree,
        status="FAILURE",
        sim_time_s=None,
        wall_time_s=wall,
        board=BoardReport(),
        judge=JudgeReport.from_json(Judge().report(0.0)),
        skills=[],
        failure=Failure("", reason),
        commit=source_commit(),
        traceback=detail or None,
    )


def run_job(job: BenchJob) -> Report:
    """The run's report with the faults it drew; never raises for a failed or crashed run."""
    wall0 = time.perf_counter()
    faults = None
    try:
        faults = draw_faults(job.profile, job.seed)
        listeners: list[RunListener] = []
        if job.rrd is not None:
            from rgc.recording import Recorder

            listeners.append(Recorder(rrd=job.rrd, spawn=False, tree=job.tree, seed=job.seed))
        options = RunOptions(
            seed=job.seed,
            quiet=True,
            faults=faults,
            profile=job.profile_name,
            listeners=listeners,
            placement=job.placement,
        )
        report = run_tree(job.tree, options)
    except Exception as exc:  # World construction, a config, the recorder: record, go on
        reason = f"crash: {type(exc).__name__}: {exc}"
        detail = "".join(traceback.format_exception(exc))
        report = crash_report(job.tree, job.seed, reason, time.perf_counter() - wall0, detail)
    return report.with_profile(job.profile_name, faults.as_dict() if faults else {})


class Progress:
    """``[ 7/20] 35% ok 6 failed 1 | 1:02 elapsed, ~1:55 left`` on stderr.

    On a terminal the line is rewritten in place; otherwise one line per finished run.
    """

    def __init__(self, total: int, stream: TextIO | None = None, enabled: bool = True) -> None:
        self.total, self.done, self.failed = total, 0, 0
        self.stream = stream or sys.stderr
        self.enabled = enabled
        self.tty = self.stream.isatty() if hasattr(self.stream, "isatty") else False
        self.t0 = time.perf_counter()

    @staticmethod
    def clock(seconds: float) -> str:
        m, s = divmod(round(seconds), 60)
        h, m = divmod(m, 60)
        return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"

    def line(self, seed: int | None = None) -> str:
        elapsed = time.perf_counter() - self.t0
        left = elapsed / self.done * (self.total - self.done) if self.done else None
        width = len(str(self.total))
        return (
            f"[{self.done:>{width}}/{self.total}] {100 * self.done // max(self.total, 1):3d}% "
            f"ok {self.done - self.failed} failed {self.failed} | {self.clock(elapsed)} elapsed"
            + ("" if left is None else f", ~{self.clock(left)} left")
            + ("" if seed is None or self.tty else f" (seed {seed})")
        )

    def update(self, report: Report) -> None:
        self.done += 1
        self.failed += not report.succeeded
        if not self.enabled:
            return
        end = "\n" if not self.tty or self.done == self.total else ""
        print(("\r" if self.tty else "") + self.line(report.seed), end=end, file=self.stream)
        self.stream.flush()


def default_workers() -> int:
    """The cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except (AttributeError, OSError):  # not on Linux
        return multiprocessing.cpu_count()


def run_jobs(
    jobs: Iterable[BenchJob],
    workers: int,
    on_done: OnDone,
    ray_address: str | None = None,
) -> list[Report]:
    """Every job's report, in the jobs' order; ``on_done`` is called as each one finishes.

    ``workers == 1`` runs them in this process, one after the other; more spawn that many
    local processes; ``ray_address`` sends them to a Ray cluster instead.
    """
    jobs = list(jobs)
    if ray_address is not None:
        reports = _run_ray(jobs, ray_address, on_done)
    elif workers <= 1:
        reports = {}
        for job in jobs:
            reports[job.seed] = run_job(job)
            on_done(reports[job.seed])
    else:
        reports = _run_local(jobs, workers, on_done)
    return [reports[job.seed] for job in jobs]


def _died(job: BenchJob, wall: float) -> Report:
    return crash_report(
        job.tree,
        job.seed,
        "crash: the worker process died (a crash in native code, or out of memory)",
        wall,
    )


def _run_local(
    jobs: Iterable[BenchJob], workers: int, on_done: OnDone, run: RunJob = run_job
) -> dict[int, Report]:
    """On spawned processes; ``run`` is what a worker calls (a module-level function)."""
    reports: dict[int, Report] = {}
    pending = deque(jobs)
    suspects: list[BenchJob] = []
    while pending:
        suspects += _pool_round(pending, workers, reports, on_done, run)
    for job in suspects:  # alone, so that a death is this run's own
        wall0 = time.perf_counter()
        if _pool_round(deque([job]), 1, reports, on_done, run):
            reports[job.seed] = _died(job, time.perf_counter() - wall0)
            on_done(reports[job.seed])
    return reports


def _pool_round(
    pending: deque[BenchJob],
    workers: int,
    reports: dict[int, Report],
    on_done: OnDone,
    run: RunJob,
) -> list[BenchJob]:
    """Run jobs from ``pending`` on one pool until it is empty or the pool breaks; returns
    the jobs that were in flight when it broke (none if it did not)."""
    context = multiprocessing.get_context("spawn")
    in_flight: dict[Future[Report], BenchJob] = {}
    with ProcessPoolExecutor(max_workers=workers, mp_context=context) as pool:
        try:
            while pending or in_flight:
                # no more queued than running: when a worker dies, the suspects are few
                while pending and len(in_flight) < workers:
                    job = pending.popleft()
                    in_flight[pool.submit(run, job)] = job
                done, _ = wait(in_flight, return_when=FIRST_COMPLETED)
                for future in done:
                    report = future.result()  # run_job never raises: only a broken pool
                    job = in_flight.pop(future)
                    reports[job.seed] = report
                    on_done(report)
        except BrokenProcessPool:
            return list(in_flight.values())
        except BaseException:  # Ctrl-C: drop what is queued, let the workers end
            pool.shutdown(wait=False, cancel_futures=True)
            raise
    return []


def _run_ray(jobs: list[BenchJob], address: str, on_done: OnDone) -> dict[int, Report]:
    try:
        import ray
    except ImportError:
        raise InputError(
            "--ray needs Ray, which is not installed: pip install 'rgc[ray]'"
        ) from None
    try:
        ray.init(address=address, log_to_driver=False)
    except (ConnectionError, RuntimeError, ValueError) as exc:
        raise InputError(f"cannot connect to the Ray cluster at {address}: {exc}") from None
    try:
        remote = ray.remote(num_cpus=1, max_retries=0)(run_job)
        refs = {remote.remote(job): job for job in jobs}
        reports: dict[int, Report] = {}
        while refs:
            done, _ = ray.wait(list(refs), num_returns=1)
            for ref in done:
                job = refs.pop(ref)
                try:
                    report = ray.get(ref)
                except ray.exceptions.RayError as exc:  # the worker died, or the node
                    report = crash_report(
                        job.tree, job.seed, f"crash: Ray: {type(exc).__name__}: {exc}", 0.0
                    )
                reports[job.seed] = report
                on_done(report)
        return reports
    finally:
        ray.shutdown()
