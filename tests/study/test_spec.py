import math
import subprocess
import sys

import pytest

from kpdyn.study import StudyError, parse

GOOD = """\
[study]
name = "t"
capture_radius = 0.02

[grid]
pursuers = [1, 2]
speeds = {start = 0.3, stop = 0.9, num = 4}
accelerations = ["kinematic", 10, 1e4]

[[layouts]]
regular = 4
[[layouts]]
points = [[0, 0], [1, 0], [0, 1]]
name = "triangle"
[[layouts]]
random = {n = 5, seed = 3, min_separation = 0.3}
"""


def test_good_study_parses():
    s = parse(GOOD)
    assert s.shape == (3, 2, 4, 3)
    assert s.accelerations == (10.0, 1e4, math.inf)
    assert [lay.name for lay in s.layouts] == ["regular:4", "triangle", "random:n=5,seed=3"]
    assert s.speeds == pytest.approx((0.3, 0.5, 0.7, 0.9))
    rnd = s.layouts[2].anchors
    gaps = [math.dist(p, q) for i, p in enumerate(rnd) for q in rnd[i + 1:]]
    assert min(gaps) >= 0.3
    assert parse(GOOD).layouts[2].anchors.tolist() == rnd.tolist()  # seeded


@pytest.mark.parametrize("old, new, needle", [
    ('name = "t"', 'name = "t"\ncolour = "red"', "<study>:3: unknown key study.colour = 'red'"),
    ("pursuers = [1, 2]", 'pursuers = [1, "two"]', "<study>:6: grid.pursuers must be an integer, got 'two'"),
    ("speeds = {start = 0.3, stop = 0.9, num = 4}", "speeds = []", "<study>:7: grid.speeds is empty"),
    ('accelerations = ["kinematic", 10, 1e4]', 'accelerations = ["kinematic", -1]', "<study>:8: grid.accelerations must be > 0"),
    ('accelerations = ["kinematic", 10, 1e4]', 'accelerations = ["fast"]', "numbers or \"kinematic\""),
    ("regular = 4", "regular = 1", "<study>:11: layouts[0].regular must be an integer >= 2, got 1"),
    ("regular = 4", "hexagon = 6", "<study>:11: layouts[0]: unknown key 'hexagon'"),
    ("regular = 4", 'file = "missing.txt"', "cannot read layout file"),
    ("capture_radius = 0.02", "capture_radius = -1", "<study>:3: study.capture_radius must be >= 0"),
    ('accelerations = ["kinematic", 10, 1e4]', 'accelerations = ["kinematic", 10]\njerk = -3.0', "grid.jerk must be > 0"),
    ('accelerations = ["kinematic", 10, 1e4]', 'accelerations = ["kinematic", 10]\njerk = "fast"', "grid.jerk must be a"),
    ("[grid]", "[grids]", "unknown table 'grids'"),
])
def test_bad_study_names_key_value_and_line(old, new, needle):
    assert old in GOOD
    with pytest.raises(StudyError) as info:
        parse(GOOD.replace(old, new, 1))
    assert needle in str(info.value)


def test_a_jerk_bound_reaches_every_dynamic_cell():
    from kpdyn.study.cells import cell_game

    study = parse(GOOD.replace('accelerations = ["kinematic", 10, 1e4]', 'accelerations = ["kinematic", 10]\njerk = 3.0'))
    assert study.jerk == 3.0
    _, limits = cell_game(study, ("verdict", 0, 0, 0, 0))
    assert limits.max_acceleration == 10.0 and limits.max_jerk == 3.0
    assert cell_game(study, ("verdict", 0, 0, 0, 1))[1] is None  # the kinematic row


def test_bad_study_file_exits_2_before_any_work(tmp_path):
    f = tmp_path / "bad.toml"
    f.write_text(GOOD.replace("regular = 4", "regular = 0"))
    res = subprocess.run([sys.executable, "-m", "kpdyn.cli", "sweep", str(f)], capture_output=True, text=True)
    assert res.returncode == 2 and "Traceback" not in res.stderr
    assert len(res.stderr.strip().splitlines()) == 1 and "bad.toml:11" in res.stderr
    assert not list(tmp_path.glob("*.nc")) and not list(tmp_path.glob("*.jsonl"))
