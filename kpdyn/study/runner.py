"""Run a study: on a local process pool (default) or an existing Dask cluster, resumably."""

from __future__ import annotations

import os
import sys
import time

from ..errors import KpdynError
from ..outcome import NOT_COMPUTED
from .boundaries import gather, trace_folder, trace_keys, trace_task
from .cells import batches, cells, evaluate_batch
from .certificates import prepare
from .monotone import close
from .results import Journal, journal_path, to_dataset, write_dataset
from .spec import Study, StudyError

__all__ = ["run", "Progress"]


class Progress:
    """A one-line progress bar on `stream`: done, remaining and ETA (redrawn at most 5 times a second)."""

    def __init__(self, total: int, *, stream=None, enabled: bool = True, done: int = 0):
        self.total, self.done, self.stream = total, done, stream or sys.stderr
        self.enabled, self.start, self.last, self.first = enabled, time.monotonic(), 0.0, done
        self.tty = hasattr(self.stream, "isatty") and self.stream.isatty()
        self.closed = False

    def update(self, n: int = 1):
        self.done += n
        now = time.monotonic()
        final = self.done >= self.total
        if not self.enabled or self.closed or (now - self.last < (0.2 if self.tty else 10.0) and not final):
            return
        self.last = now
        rate = (self.done - self.first) / max(now - self.start, 1e-9)
        left = self.total - self.done
        eta = left / rate if rate > 0 else float("inf")
        eta_text = f"{int(eta // 60)}m{int(eta % 60):02d}s" if eta < float("inf") else "?"
        width = 30
        fill = int(width * self.done / max(self.total, 1))
        line = f"[{'#' * fill}{'.' * (width - fill)}] {self.done}/{self.total} cells, {left} left, ETA {eta_text}"
        self.stream.write(("\r" + line) if self.tty else line + "\n")
        if self.tty and final:
            self.stream.write("\n")
        self.stream.flush()
        self.closed = final  # the final line is drawn once, however often `update` is called after it


def _watch_parent(parent: int, interval: float = 0.5):
    """Pool initializer: a daemon thread that ends this worker once its parent is gone.

    A worker killed parent (even by SIGKILL, which runs no handler) is re-parented, so
    `os.getppid()` changes; polling it is portable (no `prctl`) and costs nothing.
    """
    import threading

    def watch():
        while os.getppid() == parent:
            time.sleep(interval)
        os._exit(1)

    threading.Thread(target=watch, name="kpdyn-parent-watch", daemon=True).start()


def _local_pool(workers: int):
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    return ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"),
                               initializer=_watch_parent, initargs=(os.getpid(),))


def _run_local(study, todo, folder, workers, on_done, evaluate):
    from concurrent.futures import FIRST_COMPLETED, wait

    if workers == 1:
        for batch in todo:
            on_done(evaluate(study, batch, folder))
        return
    with _local_pool(workers) as pool:
        pending = {pool.submit(evaluate, study, batch, folder) for batch in todo}
        while pending:
            finished, pending = wait(pending, return_when=FIRST_COMPLETED)
            for future in finished:
                on_done(future.result())


def _run_dask(study, todo, folder, client, on_done, evaluate):
    from distributed import as_completed

    shared = client.scatter(study, broadcast=True)
    futures = [client.submit(evaluate, shared, batch, folder, pure=False) for batch in todo]
    for future in as_completed(futures):
        on_done(future.result())
        future.release()


def _client(scheduler):
    if scheduler is None or not isinstance(scheduler, str):
        return scheduler
    try:
        from distributed import Client
    except ImportError:
        raise StudyError("--scheduler needs dask.distributed: pip install 'kpdyn[cluster]'") from None
    try:
        return Client(scheduler, timeout=30)
    except (OSError, TimeoutError, ValueError, TypeError) as exc:  # ValueError: "missing port number"
        raise StudyError(f"--scheduler {scheduler!r}: cannot reach a Dask scheduler there "
                         f"(expected an address such as tcp://host:8786): {exc}") from None


def _check_workers(workers):
    if workers is None:
        return
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise StudyError(f"--workers must be an integer >= 1, got {workers!r}")


def _complete(study: Study):
    """The results dataset if `study.output` holds a finished run of this very study, else None."""
    from .results import open_results

    if not study.output.exists():
        return None
    try:
        ds = open_results(study.output)
    except (KpdynError, OSError, ValueError):
        return None
    if ds.attrs.get("study_digest") != study.digest:
        return None
    if study.boundaries is not None:  # every trace's file is in place
        files = [study.output.parent / str(f) for f in ds["trace_file"].values.ravel()]
        return ds if all(str(f.name) and f.exists() for f in files) else None
    if int((ds["outcome"] == NOT_COMPUTED).sum()):
        return None
    if study.critical_speed and int(ds["k_high"].isnull().sum()):
        return None
    return ds


def _keys(study: Study) -> list[tuple]:
    return trace_keys(study) if study.boundaries is not None else cells(study)


def _trace_folder(study: Study):
    folder = trace_folder(study).resolve()
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise StudyError(f"cannot create the trace folder {str(folder)!r} (beside study.output = "
                         f"{str(study.output)!r}): {exc.strerror or exc}") from None
    return folder


def _closed_dataset(study: Study, done: dict, out):
    closure = close(study, done)  # undecided cells above a win (below an evader win), re-checked there
    for name in closure.unreadable:
        out.write(f"{study.name}: warning: cannot read the cell certificate {str(study.output.parent / name)!r}; "
                  f"that cell is not carried to others\n")
    return to_dataset(study, closure.records)


def _start(journal: Journal, study: Study):
    try:
        journal.start()
    except OSError as exc:
        raise StudyError(f"cannot create the output folder of study.output = {str(study.output)!r}: "
                         f"{exc.strerror or exc}") from None


def run(study: Study, client=None, *, workers: int | None = None, resume: bool = False, overwrite: bool = False,
        progress: bool = True, stream=None):
    """Evaluate every cell of `study` and write its results file; returns the `xarray.Dataset`.

    `client`: a `distributed.Client` or a scheduler address (default: a local process pool of
    `workers` processes, default the machine's cores). A journal next to the output records each
    finished batch; `resume=True` continues it, `overwrite=True` starts again. Each verdict cell's
    certificate is saved in `<output stem>.certificates/`; once every record is in, the monotone
    closure (`kpdyn.study.monotone.close`) carries wins to the undecided cells they re-check in.
    """
    if not isinstance(study, Study):
        raise StudyError(f"study must be a kpdyn.study.Study (see kpdyn.study.load), got {type(study).__name__}")
    _check_workers(workers)  # every bad argument fails before the journal is touched
    out = stream or sys.stderr
    journal = Journal(journal_path(study), study.digest)
    if not overwrite:
        finished = _complete(study)
        if finished is not None:
            total = len(_keys(study))
            unit = "traces" if study.boundaries is not None else "cells"
            out.write(f"{study.name}: already complete ({total} {unit}) -> {study.output}; "
                      f"use --overwrite to recompute\n")
            out.flush()
            return finished
    if journal.path.exists() and not (resume or overwrite):
        raise StudyError(f"{journal.path} exists from an earlier sweep: pass --resume to continue it or "
                         f"--overwrite to start again")
    done = journal.read() if (resume and journal.path.exists()) else {}
    own = isinstance(client, str)
    client = _client(client)  # connect before writing anything: a failed start leaves no journal
    created = not done
    try:
        if created:
            _start(journal, study)
        keys = [k for k in _keys(study) if k not in done]
        if study.boundaries is not None:
            folder, todo, evaluate = _trace_folder(study), [[k] for k in keys], trace_task
        else:
            folder = prepare(study, fresh=created)  # the workers write the cell certificates there
            todo = sorted(batches(study, keys), key=lambda b: b[0][0] != "bracket")  # long brackets first
            evaluate = evaluate_batch
        bar = Progress(len(done) + len(keys), stream=stream, enabled=progress, done=len(done))

        def on_done(records):
            journal.append(records)
            for r in records:
                done[tuple(r["key"])] = r
            bar.update(len(records))

        if todo:
            if client is not None:
                _run_dask(study, todo, folder, client, on_done, evaluate)
            else:
                _run_local(study, todo, folder, workers or os.cpu_count() or 1, on_done, evaluate)
        bar.update(0)
    except BaseException:
        if created and not done and journal.path.exists():
            journal.path.unlink()  # nothing finished: an empty journal would only block the next start
        raise
    finally:
        if own and client is not None:
            client.close()
    ds = gather(study, done) if study.boundaries is not None else _closed_dataset(study, done, out)
    try:
        write_dataset(ds, study.output)
    except OSError as exc:
        raise StudyError(f"cannot write the results file study.output = {str(study.output)!r}: "
                         f"{exc.strerror or exc}") from None
    return ds
