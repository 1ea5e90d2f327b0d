"""`cell bench` end to end on a tiny budget: tables, JSON, figures, the pymoo column, bad names."""

import json

import pytest

from cell.cli import main


def test_bench_writes_tables_json_and_figures(tmp_path, capsys):
    out = tmp_path / "b.json"
    code = main(["bench", "--runs", "2", "--problems", "SCH,ZDT1", "--n-iter", "5", "--pop-size", "20",
                 "--json", str(out), "--plot", str(tmp_path / "fig"), "--no-progress", "--peer", "pymoo"])
    assert code == 0
    text = capsys.readouterr().out
    for title in ("Spacing", "Generational distance", "Time per run", "IGD", "Hypervolume", "pymoo NSGA-II"):
        assert title in text
    doc = json.loads(out.read_text())
    runs = doc["runs"]["ZDT1"]
    assert set(runs) == {"mopso", "nsga2", "mogwo", "pymoo"}
    assert [r["seed"] for r in runs["nsga2"]] == [0, 1]
    assert all(r["n_eval"] == 100 for c in runs for r in runs[c])
    assert (tmp_path / "fig" / "SCH.png").stat().st_size > 1000


@pytest.mark.parametrize("args, what", [(["--problems", "ZDT9"], "unknown problem"),
                                        (["--algorithms", "pso"], "unknown algorithm")])
def test_bench_bad_names_exit_2(args, what, capsys):
    assert main(["bench", "--runs", "1", "--no-progress", *args]) == 2
    assert what in capsys.readouterr().err
