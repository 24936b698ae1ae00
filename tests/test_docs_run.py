"""Every shell command shown in README.md and docs/*.md runs, and so does every example.

Commands are read from the docs: lines of indented and fenced code blocks, and inline code spans,
that start with `kpdyn ` or `python examples/` (`a && b` lines are split, `# comments` dropped).
Each runs in a temporary folder (nothing is written into the repository) holding copies of the
example study files and the placeholder files the docs name: `points.txt`, a four-cell
`STUDY.toml` whose results are `RESULTS.nc`, and `FILE`, `s.json` (saved solutions). It must exit
with status 0 and print no traceback. A command that is a long run, or a fragment of one, is
listed below with what runs instead:

- `QUICK`: replaced by the command given (a template filled in, or the same run made small);
- `SLOW`: run as written, in the slow suite only (`python -m pytest -m slow`);
- `NOT_RUN`: not run as written, for the reason given (its `QUICK` form, if any, still runs).

Examples (`examples/NN_*.py`) run with their defaults, or with `--quick` where the defaults are
long (each example documents its `--quick` in `--help`); the defaults of those run in the slow
suite, except example 03's (`NOT_RUN`).
"""

import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
EXAMPLES = sorted((ROOT / "examples").glob("[0-9][0-9]_*.py"))
CLI = "import sys; from kpdyn.cli import main; sys.exit(main())"

STUDY = """\
[study]
name = "docs check"
output = "RESULTS.nc"
capture_radius = 0.02
critical_speed = false
[grid]
pursuers = [1]
speeds = [0.75, 0.8]
accelerations = [1e4, "kinematic"]
[[layouts]]
regular = 4
"""

TINY_SOLVE = "kpdyn solve --layout regular:5 --pursuers 2 --speed 0.35 --save s.json"
VERIFY = "kpdyn verify --layout regular:5 --pursuers 2 --speed 0.35 --capture-radius 0.02 --max-acceleration 10"

QUICK = {
    # templates and bare names in running text
    "kpdyn critical-speed --layout regular:N --pursuers 1 --capture-radius R":
        "kpdyn critical-speed --layout regular:3 --pursuers 1 --capture-radius 0.05 --tol 0.01",
    "kpdyn verify --slack": VERIFY + " --slack 1e-3",
    "kpdyn sweep": "kpdyn sweep --help",
    "kpdyn regions": "kpdyn regions --help",
    "kpdyn sweep examples/<file> --workers 2": "kpdyn sweep examples/quick_dynamic_pentagon.toml --workers 2",
    "kpdyn check": "kpdyn check --help",
    "kpdyn plot RESULTS.nc --out regions.png [--kind curves]": "kpdyn plot RESULTS.nc --out regions.png",
    # the pentagon-hexagon sweep is NOT_RUN: its figures are drawn from the four-cell study instead
    "kpdyn plot examples/results/pentagon_hexagon.nc --out regions.png": "kpdyn plot RESULTS.nc --out regions.png",
    "kpdyn plot examples/results/pentagon_hexagon.nc --out curves.pdf --kind curves":
        "kpdyn plot RESULTS.nc --out curves.pdf --kind curves",
    # long runs made small (the originals are SLOW)
    "kpdyn critical-speed --layout regular:7 --pursuers 3 --tol 1e-3 --workers 2 --projected-targets":
        "kpdyn solve --layout regular:7 --pursuers 3 --speed 0.245 --projected-targets",  # one probe it wins
    "kpdyn critical-speed --layout regular:5 --pursuers 1": "kpdyn critical-speed --layout regular:5 --pursuers 1 --tol 0.01",
    "kpdyn curve --layout regular:4 --pursuers 1 --capture-radius 0.02 --accelerations 50,100,1e3,1e4":
        "kpdyn curve --layout regular:4 --pursuers 1 --capture-radius 0.02 --accelerations 1e4 --tol 0.01",
    "python examples/01_reproduce_brackets.py": "python examples/01_reproduce_brackets.py --quick",
    "kpdyn sweep examples/study_dynamic_pentagon.toml --workers 1":  # 2 of its 39 cells
        "kpdyn sweep examples/quick_dynamic_pentagon.toml --workers 1",
    # boundary traces: the triangle from two rows, the kinematic evader only
    "kpdyn regions --layout regular:3 --pursuers 1 --capture-radius 0.05 --accelerations 2:100 --rows 3 --tol 0.02 "
    "--plot tri.png": "kpdyn regions --layout regular:3 --pursuers 1 --capture-radius 0.05 --accelerations 3:30 "
                      "--rows 2 --max-rows 2 --tol 0.05 --no-dynamic-evader --plot tri.png",
    "kpdyn regions --layout regular:4 --pursuers 1 --capture-radius 0.05 --accelerations 0.25:1000":
        "kpdyn regions --layout regular:4 --pursuers 1 --capture-radius 0.05 --accelerations 5:50 --rows 2 "
        "--max-rows 2 --tol 0.05 --no-dynamic-evader",
    "kpdyn sweep examples/study_regions.toml": "kpdyn sweep examples/quick_regions.toml",
    # position-velocity certificates of the square, made small (the originals are NOT_RUN)
    "kpdyn solve --layout regular:4 --pursuers 1 --capture-radius 0.05 --speed 2 --max-acceleration 0.25 "
    "--save a025.json": "kpdyn solve --layout regular:4 --pursuers 1 --capture-radius 0.05 --speed 0.65 "
                        "--max-acceleration 0.25 --dynamic-cells 0.1,0.2 --save a025.json",
    "kpdyn solve --layout regular:4 --pursuers 1 --capture-radius 0.05 --speed 1 --max-acceleration 0.5 "
    "--dynamic-cells 0.025,0.1": "kpdyn solve --layout regular:4 --pursuers 1 --capture-radius 0.05 --speed 0.65 "
                                 "--max-acceleration 0.25 --dynamic-cells 0.1,0.2",
    "kpdyn plot examples/results/regions.nc --out maps.png": "kpdyn plot examples/results/quick_regions.nc --out maps.png",
    # the square's trace with the ring on two rows (the original is SLOW)
    "kpdyn regions --layout regular:4 --pursuers 1 --capture-radius 0.05 --accelerations 0.5,1,2,5,10,20 "
    "--max-rows 6 --out sq.nc --plot sq.png":
        "kpdyn regions --layout regular:4 --pursuers 1 --capture-radius 0.05 --accelerations 2,20 --rows 2 "
        "--max-rows 2 --tol 0.05 --out sq.nc --plot sq.png",
    # the pentagon's pursuer-side trace on two rows (the original is SLOW)
    "kpdyn regions --layout regular:5 --pursuers 2 --capture-radius 0.05 --accelerations "
    "0.25,0.5,1,2,5,10,20,50,100,1000 --evader none --max-rows 10 --out pent.nc --plot pent.png":
        "kpdyn regions --layout regular:5 --pursuers 2 --capture-radius 0.05 --accelerations 5,50 --evader none "
        "--rows 2 --max-rows 2 --tol 0.05 --out pent.nc --plot pent.png",
}
SLOW = {  # run as written, in the slow suite only
    "kpdyn critical-speed --layout regular:5 --pursuers 1",
    "kpdyn critical-speed --layout regular:7 --pursuers 3 --tol 1e-3 --workers 2 --projected-targets",  # 3 minutes
    "kpdyn curve --layout regular:4 --pursuers 1 --capture-radius 0.02 --accelerations 50,100,1e3,1e4",
    "python examples/01_reproduce_brackets.py",  # six brackets, minutes
    "kpdyn sweep examples/study_dynamic_pentagon.toml --workers 1",  # 39 cells, 1-3 minutes
    "kpdyn regions --layout regular:3 --pursuers 1 --capture-radius 0.05 --accelerations 2:100 --rows 3 --tol 0.02 "
    "--plot tri.png",  # about a minute with the position-velocity grid
    "kpdyn sweep examples/study_regions.toml",  # two traces, about 2 minutes
    "kpdyn regions --layout regular:4 --pursuers 1 --capture-radius 0.05 --accelerations 0.5,1,2,5,10,20 "
    "--max-rows 6 --out sq.nc --plot sq.png",  # 66 probes, 3-6 minutes
    "kpdyn regions --layout regular:5 --pursuers 2 --capture-radius 0.05 --accelerations "
    "0.25,0.5,1,2,5,10,20,50,100,1000 --evader none --max-rows 10 --out pent.nc --plot pent.png",  # 57 probes, about 11 minutes
}
NOT_RUN = {  # times on 2 shared cores
    "python examples/06_play_sweep_certificates.py pent.certificates --depth 3 --samples 4":
        "plays the certificates of the pentagon's trace above; the example itself runs on a sweep's",
    "python examples/01_reproduce_brackets.py --cases 11:5": "one process: 13-16 probes of 0.5-2 minutes each, not timed as a whole (README)",
    "kpdyn critical-speed --layout regular:11 --pursuers 5 --tol 1e-3 --workers 2":
        "2 minutes on both cores (README); 8 with --full-synthesis",
    "kpdyn critical-speed --layout regular:7 --pursuers 3 --tol 1e-3 --workers 2 --projected-targets --scan 12":
        "4 minutes on both cores (README); the same bracket search without --scan 12 runs in the slow suite",
    "kpdyn critical-speed --layout regular:9 --pursuers 4 --tol 1e-3 --workers 2 --projected-targets":
        "12 minutes on both cores (README)",
    "kpdyn critical-speed --layout regular:11 --pursuers 5 --tol 1e-3 --workers 2 --projected-targets":
        "9.5 minutes on both cores, 5.7 GB (README)",
    "kpdyn critical-speed --layout regular:13 --pursuers 6 --tol 1e-3 --workers 2 --projected-targets":
        "53 minutes on both cores, 21.9 GB (README)",
    "kpdyn critical-speed --layout regular:12 --pursuers 6 --tol 1e-3 --workers 2":
        "11 minutes on both cores (README)",
    "kpdyn critical-speed --layout regular:13 --pursuers 6 --tol 1e-3 --workers 2":
        "4-5 minutes on both cores (README)",
    "kpdyn critical-speed --layout regular:5 --pursuers 2 --capture-radius 0.05 --tol 1e-3":
        "19 minutes on one core, most of it the two-pursuer grid safe set (docs/win-regions.md)",
    "kpdyn sweep examples/study_pentagon_hexagon.toml": "1080 cells: hours on 2 cores (README, Studies)",
    "kpdyn sweep STUDY.toml --scheduler tcp://host:8786": "needs a running dask.distributed scheduler",
    "python examples/03_dynamic_speed_curve.py --out k_star.png":  # its --quick runs as the example test's
        "six brackets of the pentagon, m = 2: over half an hour",
    "kpdyn regions --layout regular:4 --pursuers 1 --capture-radius 0.05 --accelerations 0.25:1000":
        "the square's trace with the position-velocity grid: 26 minutes before the midpoint lemma, longer "
        "now that its evader probes succeed up to higher k (docs/win-regions.md)",
    "kpdyn regions --layout regular:4 --pursuers 1 --capture-radius 0.05 --accelerations 0.25:1000 --out square.nc "
    "--plot square.png": "the same trace, over 26 minutes",
    "kpdyn regions --layout regular:5 --pursuers 2 --capture-radius 0.05 --accelerations 0.25:1000 --out pentagon.nc "
    "--plot pentagon.png": "the pentagon's trace, m = 2: about 17 minutes (docs/win-regions.md)",
    "kpdyn regions --layout regular:4 --pursuers 1 --capture-radius 0.05 --accelerations "
    "0.25,0.5,1,2,5,10,20,50,100,1000 --max-rows 10": "ten rows with the position-velocity grid: over 40 minutes",
    "kpdyn solve --layout regular:4 --pursuers 1 --capture-radius 0.05 --speed 2 --max-acceleration 0.25 "
    "--save a025.json": "a position-velocity grid at k = 2: about 18 minutes",
    "kpdyn solve --layout regular:4 --pursuers 1 --capture-radius 0.05 --speed 1 --max-acceleration 0.5 "
    "--dynamic-cells 0.025,0.1": "fine position-velocity cells: about 15 minutes, and 6 more for its check",
    "kpdyn solve --layout regular:4 --pursuers 1 --capture-radius 0.05 --speed 1.2 --max-acceleration 0.5 "
    "--dynamic-cells 0.035,0.1": "finer position-velocity cells at k = 1.2: about 20 minutes with its check",
    "kpdyn critical-speed --layout regular:5 --pursuers 2 --evader grid --cell-size 0.035":
        "22 probes, most of them two-pursuer grids of 50-150 s: about 18 minutes",
    "kpdyn critical-speed --layout regular:5 --pursuers 2 --capture-radius 0.05 --evader grid --cell-size 0.035":
        "24 probes, most of them two-pursuer grids: about 14 minutes",
}
EXIT = {  # the exit status a command is shown for, where it is not 0
    VERIFY: 1,  # the README shows how a kinematic strategy fails at a = 10: exit 1, naming the first failure
    "kpdyn verify --slack": 1,
}


def _code_lines(text: str):
    """Lines of indented code blocks (after a blank line) and of fenced blocks."""
    fenced, indented, blank = False, False, True
    for line in text.splitlines():
        if line.lstrip().startswith("```"):
            fenced = not fenced
            continue
        if fenced:
            yield line.strip()
            continue
        indented = line.startswith("    ") and (indented or blank)
        if indented:
            yield line.strip()
        blank = not line.strip()


def doc_commands() -> list[str]:
    """Every `kpdyn ...` and `python examples/...` command of the docs, once each, in order."""
    found = []
    for doc in DOCS:
        text = doc.read_text()
        for line in _code_lines(text):
            found += [part.split(" #")[0].strip() for part in line.split("&&")]
        found += [span.strip() for span in re.findall(r"`([^`\n]+)`", text)]
    commands = [c for c in found if c.startswith(("kpdyn ", "python examples/"))]
    return list(dict.fromkeys(commands))


COMMANDS = doc_commands()


def _argv(command: str) -> list[str]:
    words = shlex.split(command)
    if words[0] == "kpdyn":
        return [sys.executable, "-c", CLI, *words[1:]]
    assert words[0] == "python" and words[1].startswith("examples/"), command
    return [sys.executable, str(ROOT / words[1]), *words[2:]]


def _run(argv, cwd, timeout=900, status=0):
    env = dict(os.environ, PYTHONPATH=str(ROOT), MPLBACKEND="Agg")
    res = subprocess.run(argv, env=env, cwd=cwd, capture_output=True, text=True, timeout=timeout)
    assert res.returncode == status and "Traceback" not in res.stderr, (argv, res.stdout[-2000:], res.stderr[-2000:])
    return res


@pytest.fixture(scope="module")
def workspace(tmp_path_factory):
    """A folder with the files the docs' commands name, and the four-cell study already swept."""
    root = tmp_path_factory.mktemp("docs")
    (root / "examples").mkdir()
    for study in (ROOT / "examples").glob("study_*.toml"):
        shutil.copy(study, root / "examples" / study.name)
    (root / "points.txt").write_text("# one 'x y' per line\n0 0\n1 0\n1 1\n0 1\n")
    (root / "STUDY.toml").write_text(STUDY)
    pentagon = (ROOT / "examples" / "study_dynamic_pentagon.toml").read_text()
    quick = re.sub(r"(?m)^speeds = .*$", "speeds = [1.5]", pentagon)
    quick = re.sub(r"(?m)^accelerations = .*$", 'accelerations = [5, "kinematic"]', quick)
    assert quick.count("speeds = [1.5]") == 1 and quick.count('[5, "kinematic"]') == 1
    (root / "examples" / "quick_dynamic_pentagon.toml").write_text(quick)
    regions = (ROOT / "examples" / "study_regions.toml").read_text()
    quick = regions.replace("rows = 3", "rows = 2").replace("max_rows = 6", "max_rows = 2")
    quick = quick.replace("[[layouts]]\nregular = 4\n", "").replace("results/regions.nc", "results/quick_regions.nc")
    assert "max_rows = 2" in quick and "regular = 4" not in quick and "quick_regions.nc" in quick
    (root / "examples" / "quick_regions.toml").write_text(quick)
    _run(_argv("kpdyn sweep examples/quick_regions.toml --workers 1 --quiet"), root)  # the map's results
    _run(_argv("kpdyn sweep STUDY.toml --workers 1 --quiet"), root)
    _run(_argv(TINY_SOLVE), root)
    shutil.copy(root / "s.json", root / "FILE")
    return root


def test_the_docs_show_the_commands_this_module_knows():
    assert len(COMMANDS) >= 25
    assert TINY_SOLVE in COMMANDS and VERIFY in COMMANDS
    stale = (set(QUICK) | SLOW | set(NOT_RUN) | set(EXIT)) - set(COMMANDS)
    assert not stale, f"no longer in the docs: {sorted(stale)}"


@pytest.mark.parametrize("command", [c for c in COMMANDS if c in QUICK or c not in NOT_RUN], ids=str)
def test_every_command_in_the_docs_runs(command, workspace):
    res = _run(_argv(QUICK.get(command, command)), workspace, status=EXIT.get(command, 0))
    if command in EXIT:
        assert "first failure:" in res.stdout


@pytest.mark.slow
@pytest.mark.parametrize("command", sorted(SLOW), ids=str)
def test_long_commands_in_the_docs_run_as_written(command, workspace):
    _run(_argv(command), workspace, timeout=3600)


def _quick(script: Path) -> bool:
    return "--quick" in script.read_text()


def _example_args(script: Path, workspace: Path) -> list[str]:
    """What an example needs besides `--quick`: an output folder, or a sweep's certificates."""
    return {"04_paper_figures": ["--out", "figures"],
            "06_play_sweep_certificates": [str(workspace / "RESULTS.certificates")]}.get(script.stem, [])


@pytest.mark.parametrize("script", EXAMPLES, ids=[p.stem for p in EXAMPLES])
def test_every_example_runs_quick_or_with_its_defaults(script, workspace):
    flags = ["--quick"] if _quick(script) else []
    res = _run([sys.executable, str(script), *_example_args(script, workspace), *flags], workspace)
    assert res.stdout.strip(), "an example prints what it found"
    if flags:
        assert "--quick" in _run([sys.executable, str(script), "--help"], workspace).stdout


@pytest.mark.slow
@pytest.mark.parametrize("script", [p for p in EXAMPLES if _quick(p) and p.stem != "03_dynamic_speed_curve"
                                    and f"python examples/{p.name}" not in SLOW],  # run once, not twice
                         ids=lambda p: p.stem)  # 03's defaults: NOT_RUN above
def test_examples_with_a_quick_mode_run_with_their_defaults(script, workspace):
    _run([sys.executable, str(script), *_example_args(script, workspace)], workspace, timeout=3600)
