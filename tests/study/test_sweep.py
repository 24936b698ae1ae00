import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import kpdyn
from kpdyn.dynamic import Limits
from kpdyn.study import load, open_results, run
from kpdyn.study.results import journal_path

STUDY = """\
[study]
name = "sweep-test"
output = "{output}"
capture_radius = 0.02
tol = 0.01
critical_speed = {critical}
batch = 2

[grid]
pursuers = [1]
speeds = {{start = 0.45, stop = 0.95, num = {speeds}}}
accelerations = ["kinematic", 1e4]

[[layouts]]
regular = 4
[[layouts]]
regular = 3
"""

COMPARED = ("outcome", "message", "k_low", "k_high", "bracket_probes", "anchors")


def write(tmp_path, name, *, critical="true", speeds=3):
    f = tmp_path / f"{name}.toml"
    f.write_text(STUDY.format(output=f"{name}.nc", critical=critical, speeds=speeds))
    return load(f)


def same(a, b):
    for var in COMPARED:
        x, y = a[var].values, b[var].values
        assert np.array_equal(x, y, equal_nan=x.dtype.kind == "f"), var
    for coord in ("layout", "pursuers", "speed", "acceleration"):
        assert np.array_equal(a[coord].values, b[coord].values)


def test_local_sweep_matches_direct_solves(tmp_path):
    study = write(tmp_path, "local")
    ds = run(study, workers=1, progress=False)
    assert ds["outcome"].shape == (2, 1, 3, 2) and (ds["outcome"] >= 0).all()
    for i, n in enumerate((4, 3)):
        for s, k in enumerate(study.speeds):
            game = kpdyn.Game(kpdyn.regular_polygon(n), 1, k, capture_radius=0.02)
            kin = kpdyn.solve(game).outcome
            dyn = kpdyn.solve(game, limits=Limits(1e4)).outcome
            codes = {"evader": 0, "undecided": 1, "pursuers": 2}
            assert ds["outcome"].values[i, 0, s, 1] == codes[kin]
            assert ds["outcome"].values[i, 0, s, 0] == codes[dyn]
    # the grid bracket is the least winning grid speed, and no win lies below the evader's bound
    for i in range(2):
        for a in range(2):
            wins = [k for s, k in enumerate(study.speeds) if ds["outcome"].values[i, 0, s, a] == 2]
            assert ds["k_high_grid"].values[i, 0, a] == (min(wins) if wins else np.inf)
            assert all(k >= ds["k_low"].values[i, 0, a] for k in wins)
    back = open_results(study.output)
    same(ds, back)
    assert back.attrs["kpdyn_version"] == kpdyn.__version__ and "sweep-test" in back.attrs["study_text"]
    study.output.unlink()
    with pytest.raises(ValueError, match="--resume"):
        run(study, workers=1, progress=False)  # an earlier journal is never silently discarded


def test_dask_cluster_gives_the_same_dataset(tmp_path):
    """Cells only: the brackets' grid certificates are the same code on either engine, and cost
    minutes twice over (the local test above covers them)."""
    distributed = pytest.importorskip("distributed")
    study = write(tmp_path, "viadask", critical="false")
    local = run(write(tmp_path, "reference", critical="false"), workers=1, progress=False)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                  dashboard_address=None) as cluster:
        from kpdyn.cli import main

        assert main(["sweep", str(study.path), "--scheduler", cluster.scheduler_address, "--quiet"]) == 0
    same(open_results(study.output), local)


def test_killed_sweep_resumes_without_loss_or_duplicates(tmp_path):
    study = write(tmp_path, "killed", critical="false", speeds=8)
    reference = run(write(tmp_path, "whole", critical="false", speeds=8), workers=1, progress=False)
    env = dict(os.environ, PYTHONPATH=str(Path(kpdyn.__file__).resolve().parents[1]))
    proc = subprocess.Popen([sys.executable, "-m", "kpdyn.cli", "sweep", str(study.path), "--workers", "1",
                             "--quiet"], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    journal = journal_path(study)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:  # wait until some, not all, cells are done
        if journal.exists() and journal.read_text().count("\n") >= 4:
            break
        time.sleep(0.02)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    partial = journal.read_text().count('"key"')
    assert 0 < partial < 32, "the kill must land mid-sweep"
    assert not study.output.exists()
    ds = run(study, workers=1, resume=True, progress=False)
    same(ds, reference)
    lines = [line for line in journal.read_text().splitlines() if '"key"' in line]
    keys = [line.split('"key": ')[1].split("]")[0] for line in lines]
    assert len(keys) == len(set(keys)) == 32  # every cell once: none lost, none recomputed


def test_plot_command_writes_maps_and_curves(tmp_path):
    from kpdyn.cli import main

    study = write(tmp_path, "plotted", critical="false", speeds=3)
    run(study, workers=1, progress=False)
    for kind, name in (("regions", "maps.png"), ("curves", "curves.svg")):
        out = tmp_path / name
        assert main(["plot", str(study.output), "--out", str(out), "--kind", kind]) == 0
        assert out.stat().st_size > 1000
    res = subprocess.run([sys.executable, "-m", "kpdyn.cli", "plot", str(study.output), "--out", "x.gif"],
                         capture_output=True, text=True)
    assert res.returncode == 2 and "--out" in res.stderr and "Traceback" not in res.stderr


def cli(*argv):
    env = dict(os.environ, PYTHONPATH=str(Path(kpdyn.__file__).resolve().parents[1]))
    return subprocess.run([sys.executable, "-m", "kpdyn.cli", *argv], env=env, capture_output=True, text=True,
                          timeout=300)


def one_line_error(res, *words):
    assert res.returncode == 2, res.stderr
    assert "Traceback" not in res.stderr and len(res.stderr.strip().splitlines()) == 1, res.stderr
    for word in words:
        assert word in res.stderr, res.stderr


def test_finished_study_rerun_is_a_no_op(tmp_path):
    import io

    study = write(tmp_path, "twice", critical="false", speeds=2)
    first = run(study, workers=1, progress=False)
    stamp = study.output.stat().st_mtime_ns
    log = io.StringIO()
    again = run(study, workers=1, progress=False, stream=log)
    assert f"sweep-test: already complete (8 cells) -> {study.output}; use --overwrite" in log.getvalue()
    assert study.output.stat().st_mtime_ns == stamp  # nothing recomputed or rewritten
    same(first, again)
    res = cli("sweep", str(study.path), "--quiet")
    assert res.returncode == 0 and "already complete" in res.stderr
    # an edited study file is not "complete": the journal of the old one is still protected
    study.path.write_text(study.path.read_text().replace("sweep-test", "sweep-test-2"))
    with pytest.raises(ValueError, match="--resume"):
        run(load(study.path), workers=1, progress=False)


def test_bad_starts_are_one_line_errors_and_leave_no_journal(tmp_path):
    study = write(tmp_path, "bad", critical="false", speeds=2)
    for workers in ("0", "-3"):
        one_line_error(cli("sweep", str(study.path), "--workers", workers), "--workers", workers)
        assert not journal_path(study).exists()
    with pytest.raises(ValueError, match="--workers"):
        run(study, workers=0, progress=False)
    if __import__("importlib").util.find_spec("distributed") is not None:
        one_line_error(cli("sweep", str(study.path), "--scheduler", "notanaddress"), "--scheduler", "notanaddress")
        assert not journal_path(study).exists() and not study.output.exists()
    blocker = tmp_path / "plainfile"
    blocker.write_text("")
    unreachable = tmp_path / "unreachable.toml"
    unreachable.write_text(study.path.read_text().replace('output = "bad.nc"', f'output = "{blocker}/sub/x.nc"'))
    one_line_error(cli("sweep", str(unreachable)), "cannot create the output folder", "study.output")


def test_final_progress_line_is_printed_once(tmp_path):
    import io

    from kpdyn.study.runner import Progress

    log = io.StringIO()
    run(write(tmp_path, "progress", critical="false", speeds=2), workers=1, stream=log)
    assert log.getvalue().count("8/8 cells") == 1, log.getvalue()
    bar = Progress(3, stream=log)
    bar.update(3)
    bar.update(0)
    bar.update(0)
    assert log.getvalue().count("3/3 cells") == 1


def test_plot_of_a_study_file_says_what_it_expects(tmp_path):
    study = write(tmp_path, "notyet", critical="false", speeds=2)
    one_line_error(cli("plot", str(study.path), "--out", str(tmp_path / "x.png")),
                   "expects a results file written by `kpdyn sweep`")
    other = tmp_path / "other.nc"
    other.write_text("not netcdf")
    one_line_error(cli("plot", str(other), "--out", str(tmp_path / "x.png")), "not a kpdyn results file")


def test_pool_workers_die_with_a_killed_parent(tmp_path):
    psutil = pytest.importorskip("psutil")
    f = tmp_path / "orphans.toml"
    f.write_text(STUDY.format(output="orphans.nc", critical="false", speeds=60).replace("regular = 3", "regular = 6"))
    env = dict(os.environ, PYTHONPATH=str(Path(kpdyn.__file__).resolve().parents[1]))
    proc = subprocess.Popen([sys.executable, "-m", "kpdyn.cli", "sweep", str(f), "--workers", "2", "--quiet"],
                            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    parent = psutil.Process(proc.pid)
    workers = []
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and len(workers) < 2:
        workers = [c for c in parent.children(recursive=True) if "spawn_main" in " ".join(c.cmdline())]
        time.sleep(0.1)
    assert len(workers) == 2, "the pool never started"
    time.sleep(1.0)  # let them take work
    everyone = parent.children(recursive=True)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    gone, alive = psutil.wait_procs(everyone, timeout=10)
    assert not alive, f"orphans still running: {[p.pid for p in alive]}"
