import json

import numpy as np
import pytest

import kpdyn
from kpdyn.kinematic.checker import check_strategy
from kpdyn.persistence import dumps, loads
from kpdyn.study import load, open_results, parse, run
from kpdyn.study.certificates import certificate_dir
from kpdyn.study.monotone import ContradictionError, close
from kpdyn.study.results import journal_path

PENTAGON = """\
[study]
name = "closure"
critical_speed = false

[grid]
pursuers = [2]
speeds = [0.25, 0.3, 0.35, 0.5]
accelerations = ["kinematic"]

[[layouts]]
regular = 5
"""
S25, S30, S35, S50 = range(4)  # speed indices of PENTAGON


@pytest.fixture(scope="module")
def pentagon():
    """The study and the solutions (as saved, then read back) of the pentagon with 2 pursuers:
    the angular evader certificate at k = 0.3 (it holds for k < 0.309), pursuer wins at 0.35, 0.5."""
    study = parse(PENTAGON)
    texts = {str(k): dumps(kpdyn.solve(kpdyn.Game(kpdyn.regular_polygon(5), 2, k))) for k in (0.3, 0.35, 0.5)}
    assert [loads(texts[k]).value.outcome for k in ("0.3", "0.35", "0.5")] == ["evader", "pursuers", "pursuers"]
    return study, texts


def record(s, outcome, certificate=None):
    r = {"key": ["verdict", 0, 0, s, 0], "outcome": outcome, "seconds": 0.0, "message": "solved"}
    if certificate is not None:
        r["certificate"] = certificate
    return r


def closure(study, texts, *records):
    return close(study, {tuple(r["key"]): r for r in records}, load=lambda name: loads(texts[name]).value)


def key(s):
    return ("verdict", 0, 0, s, 0)


def test_undecided_cell_above_a_win_is_carried_after_a_recheck(pentagon):
    study, texts = pentagon
    out = closure(study, texts, record(S35, "pursuers", "0.35"), record(S50, "undecided"))
    carried = out.records[key(S50)]
    assert out.carried == (key(S50),) and carried["outcome"] == "pursuers"
    assert carried["carried_from"] == list(key(S35))
    assert carried["message"] == "carried from cell (k=0.35, a=inf), re-checked here"
    assert out.records[key(S35)]["outcome"] == "pursuers" and "carried_from" not in out.records[key(S35)]
    # the oracle: the kinematic checker, at the strategy's caps, in the k = 0.5 game
    strategy = loads(texts["0.35"]).value.strategy
    assert check_strategy(kpdyn.Game(kpdyn.regular_polygon(5), 2, 0.5), strategy).ok
    # an evader certificate is carried down, and only where it re-checks
    out = closure(study, texts, record(S25, "undecided"), record(S30, "evader", "0.3"))
    assert out.carried == (key(S25),) and out.records[key(S25)]["outcome"] == "evader"
    assert out.records[key(S25)]["carried_from"] == list(key(S30))


def test_tampered_certificate_is_not_carried(pentagon):
    study, texts = pentagon
    data = json.loads(texts["0.35"])
    for node in data["strategy"]["nodes"]:
        node["positions"] = [[x + 0.3, y] for x, y in node["positions"]]
    tampered = {**texts, "moved": json.dumps(data)}
    assert not check_strategy(kpdyn.Game(kpdyn.regular_polygon(5), 2, 0.5), loads(tampered["moved"]).value.strategy).ok
    out = closure(study, tampered, record(S35, "pursuers", "moved"), record(S50, "undecided"))
    assert out.carried == () and out.records[key(S50)]["outcome"] == "undecided"
    assert "carried_from" not in out.records[key(S50)]


def test_closure_never_carries_the_wrong_way(pentagon):
    study, texts = pentagon
    # a win at k = 0.5 says nothing at k = 0.35 (nor does its strategy re-check there)
    out = closure(study, texts, record(S35, "undecided"), record(S50, "pursuers", "0.5"))
    assert out.carried == () and out.records[key(S35)]["outcome"] == "undecided"
    # an evader certificate at k = 0.3 says nothing at k = 0.35, where the pursuers do win
    out = closure(study, texts, record(S30, "evader", "0.3"), record(S35, "undecided"))
    assert out.carried == ()
    # a record without a certificate (a journal from before certificates) is not a source
    out = closure(study, texts, record(S35, "pursuers"), record(S50, "undecided"))
    assert out.carried == () and out.unreadable == ()


def test_a_win_that_rechecks_in_an_evader_cell_is_a_contradiction(pentagon):
    study, texts = pentagon
    # the record claims an evader win at k = 0.5, but the k = 0.35 strategy re-checks there
    with pytest.raises(ContradictionError, match=r"k=0\.35.*cell-l0-m0-s2-a0\.json.*k=0\.5.*cell-l0-m0-s3-a0\.json"):
        closure(study, texts, record(S35, "pursuers", "0.35"), record(S50, "evader", "0.3"))


SQUARE = """\
[study]
name = "certificates"
output = "out/square.nc"
capture_radius = 0.02
critical_speed = false
batch = 1

[grid]
pursuers = [1]
speeds = [0.45, 0.95]
accelerations = [1e4, "kinematic"]

[[layouts]]
regular = 4
"""


def test_sweep_writes_cell_certificates_and_resume_carries_into_undecided_cells(tmp_path):
    from kpdyn.cli import main
    from kpdyn.persistence import read
    from kpdyn.recheck import recheck

    (tmp_path / "square.toml").write_text(SQUARE)
    study = load(tmp_path / "square.toml")
    ds = run(study, workers=2, progress=False)
    assert ds["carried"].dtype == bool and not ds["carried"].values.any()
    assert ds["outcome"].values[0, 0].tolist() == [[0, 0], [2, 2]]  # evader at k = 0.45, pursuers at 0.95
    folder = certificate_dir(study)
    assert folder == tmp_path / "out" / "square.certificates"
    journal = journal_path(study)
    header, *lines = journal.read_text().splitlines()
    records = {tuple(r["key"]): r for r in map(json.loads, lines)}
    names = sorted(r["certificate"] for r in records.values())
    assert names == [f"square.certificates/cell-l0-m0-s{s}-a{a}.json" for s in (0, 1) for a in (0, 1)]
    assert sorted(p.name for p in folder.iterdir()) == [n.split("/")[1] for n in names]  # no temporary left
    win = study.output.parent / records[("verdict", 0, 0, 1, 0)]["certificate"]
    assert recheck(read(win)).ok and main(["check", str(win)]) == 0
    assert recheck(read(study.output.parent / records[("verdict", 0, 0, 0, 1)]["certificate"])).ok

    # a journal whose kinematic win at k = 0.95 and dynamic evader win at k = 0.45 were left
    # undecided, with no certificate (as from an earlier kpdyn): the closure fills both, re-checked
    for k in (("verdict", 0, 0, 1, 1), ("verdict", 0, 0, 0, 0)):
        records[k] = {**records[k], "outcome": "undecided", "message": "not found"}
        del records[k]["certificate"]
    journal.write_text("\n".join([header, *map(json.dumps, records.values())]) + "\n")
    study.output.unlink()
    ds = run(study, workers=1, resume=True, progress=False)
    back = open_results(study.output)
    assert back["outcome"].values[0, 0].tolist() == [[0, 0], [2, 2]]
    assert back["carried"].values[0, 0].tolist() == [[True, False], [False, True]]
    assert str(back["message"].values[0, 0, 1, 1]) == "carried from cell (k=0.95, a=10000), re-checked here"
    assert str(back["message"].values[0, 0, 0, 0]) == "carried from cell (k=0.45, a=inf), re-checked here"
    assert np.array_equal(back["k_high_grid"].values, ds["k_high_grid"].values)


def test_unwritable_certificate_folder_is_a_clear_error(tmp_path):
    (tmp_path / "square.toml").write_text(SQUARE)
    study = load(tmp_path / "square.toml")
    (tmp_path / "out").mkdir()
    certificate_dir(study).write_text("in the way")
    with pytest.raises(ValueError, match=r"cannot create the certificate folder .*square\.certificates"):
        run(study, workers=1, progress=False)
    assert not journal_path(study).exists()
