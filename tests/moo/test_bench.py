"""`cell bench` end to end on a tiny budget: tables, JSON, figures, the pymoo column, every problem,
the article's claims, bad names."""

import json

import numpy as np
import pytest

from cell.bench.moo import article_verdicts, run_benchmark
from cell.cli import main
from cell.moo import PROBLEMS
from cell.moo.indicators import igd


def test_bench_writes_tables_json_and_figures(tmp_path, capsys):
    out = tmp_path / "b.json"
    code = main(["bench", "--runs", "2", "--problems", "SCH,ZDT1", "--n-iter", "5", "--pop-size", "20",
                 "--json", str(out), "--plot", str(tmp_path / "fig"), "--no-progress", "--peer", "pymoo"])
    assert code == 0
    text = capsys.readouterr().out
    for title in ("Spacing", "Generational distance", "Time per run", "IGD", "Hypervolume", "pymoo NSGA-II",
                  "MOPSO (coello)", "The true front itself at 20 points"):
        assert title in text
    doc = json.loads(out.read_text())
    runs = doc["runs"]["ZDT1"]
    assert set(runs) == {"mopso", "mopso:coello", "nsga2", "mogwo", "pymoo"}
    assert doc["config"]["variants"]["mopso"] == "smpso" and doc["config"]["variants"]["mopso:coello"] == "coello"
    assert [r["seed"] for r in runs["nsga2"]] == [0, 1]
    assert set(doc["front_igd"]) == {"SCH", "ZDT1"} and 0 < doc["front_igd"]["ZDT1"] < runs["nsga2"][0]["igd"]
    assert all(r["n_eval"] == 100 for c in runs for r in runs[c])
    assert (tmp_path / "fig" / "SCH.png").stat().st_size > 1000


def test_the_true_fronts_own_igd_is_that_of_evenly_spread_points_on_it():
    """ZDT1's front f2 = 1 − √f1: 100 points evenly spaced by arc length (an independent resampling)
    score the IGD the bench reports for the true front at the population's size."""
    bench = run_benchmark(["ZDT1"], ["nsga2"], runs=1, pop_size=100, n_iter=2)
    f1 = np.linspace(0.0, 1.0, 200_001) ** 2                           # dense near f1 = 0, where it bends
    curve = np.column_stack([f1, 1.0 - np.sqrt(f1)])
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(curve, axis=0), axis=1))])
    even = np.column_stack([np.interp(np.linspace(0, s[-1], 100), s, curve[:, k]) for k in (0, 1)])
    assert bench.front_igd["ZDT1"] == pytest.approx(igd(even, bench.fronts["ZDT1"]), rel=0.01)
    assert bench.front_igd["ZDT1"] < bench.summary["ZDT1"]["nsga2"]["igd"]["mean"]    # 2 iterations: far off


def test_all_problems_run_and_three_objective_ones_are_measured():
    bench = run_benchmark(["all"], ["nsga2"], runs=1, pop_size=12, n_iter=3, front_points=50)
    assert list(bench.summary) == list(PROBLEMS)
    dtlz = bench.records["DTLZ2"]["nsga2"][0]
    assert dtlz["n_eval"] == 36 and dtlz["igd"] > 0 and dtlz["hv"] >= 0


def test_article_verdicts_follow_the_numbers(capsys):
    assert main(["bench", "--article", "--runs", "2", "--n-iter", "4", "--pop-size", "12", "--no-progress",
                 "--problems", "SCH,ZDT1"]) == 0
    text = capsys.readouterr().out
    assert "The article's claims, re-measured" in text and text.count("reproduced") >= 3
    bench = run_benchmark(["SCH", "ZDT1"], ["mopso:coello", "nsga2:article", "mogwo:mirjalili"], runs=2,
                          pop_size=12, n_iter=4)
    spacing, gd, speed = article_verdicts(bench)
    assert set(spacing.detail) == {"ZDT1"} and set(gd.detail) == {"SCH"} and set(speed.detail) == {"SCH", "ZDT1"}
    s = bench.summary["ZDT1"]
    best = min(s, key=lambda c: s[c]["spacing"]["mean"])
    assert spacing.reproduced == (best == "mopso:coello")


@pytest.mark.parametrize("args, what", [(["--problems", "ZDT9"], "unknown problem"),
                                        (["--algorithms", "pso"], "unknown algorithm"),
                                        (["--algorithms", "mopso:fast"],
                                         "unknown variant of mopso 'fast'; known: coello")])
def test_bench_bad_names_exit_2(args, what, capsys):
    assert main(["bench", "--runs", "1", "--no-progress", *args]) == 2
    assert what in capsys.readouterr().err
