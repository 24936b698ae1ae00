"""The docs hold up: every example answers --help, the study format page parses as written, and
nothing points outside the repository."""

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = sorted((ROOT / "examples").glob("[0-9][0-9]_*.py"))


@pytest.mark.parametrize("script", EXAMPLES, ids=[p.stem for p in EXAMPLES])
def test_every_example_answers_help(script):
    env = dict(os.environ, PYTHONPATH=str(ROOT), MPLBACKEND="Agg")
    res = subprocess.run([sys.executable, str(script), "--help"], env=env, capture_output=True, text=True,
                         timeout=120, cwd=ROOT)
    assert res.returncode == 0, res.stderr
    assert "usage:" in res.stdout and "Traceback" not in res.stderr


def test_there_are_examples():
    assert len(EXAMPLES) >= 5


def test_study_format_example_parses(tmp_path):
    from kpdyn.study import parse

    text = (ROOT / "docs" / "studies.md").read_text()
    example = re.search(r"```toml\n(.*?)```", text, re.S).group(1)
    (tmp_path / "anchors.txt").write_text("0 0\n1 0\n0 1\n1 1\n")
    study = parse(example, path=tmp_path / "example.toml")
    assert [lay.name for lay in study.layouts] == ["regular:5", "triangle", "anchors.txt", "random:n=6,seed=1"]
    assert study.accelerations[-1] == float("inf") and study.output == tmp_path / "results" / "example.nc"
    for key in ("name", "output", "capture_radius", "evader_speed", "tol", "critical_speed", "batch",
                "pursuers", "speeds", "accelerations", "jerk", "regular", "points", "file", "random",
                "min_separation", "size", "seed"):
        assert f"`{key}`" in text, key  # every key of kpdyn/study/spec.py is documented


def test_no_reference_points_outside_the_repository():
    files = [ROOT / "README.md", *(ROOT / "docs").glob("*.md"), *(ROOT / "kpdyn").rglob("*.py")]
    stale = [str(f.relative_to(ROOT)) for f in files if "MODEL.md" in f.read_text()]
    assert not stale
    for link in re.findall(r"\]\(([^)#]+\.md)\)", (ROOT / "README.md").read_text()):
        assert (ROOT / link).exists(), link
    for doc in (ROOT / "docs").glob("*.md"):
        for link in re.findall(r"\]\(([^)#:]+\.md)\)", doc.read_text()):
            assert (doc.parent / link).exists(), (doc.name, link)
