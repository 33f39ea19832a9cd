"""rotor_tools.ensemble.stats on a store written by hand (docs/ensembles.md, "Statistics"): with
a grid, the statistics are per grid point (the pooled figures would mix the points'
distributions), failed cases are counted at their point and left out of its figures, and the
count of positive values is reported for every numeric column. The expected values are numpy's
mean and quantiles of each point's rows, recomputed here."""

from pathlib import Path

import numpy as np

from rotor_tools.ensemble import stats

TOML = (Path(__file__).parent / "fixtures" / "ensemble-stats.toml").read_text(encoding="utf-8")

# case, contact.mu (grid), rotor.theta (drawn), whirl.backwardTime, touchdown.rolled, error
ROWS = [
    (0, "0.1", "0.5", "0.0", "0", ""),
    (1, "0.1", "1.5", "0.25", "1", ""),
    (2, "0.1", "2.5", "0.5", "1", ""),
    (3, "0.2", "0.1", "0.75", "1", ""),
    (4, "0.2", "0.2", "", "", "doStep: the step could not be finished"),
    (5, "0.2", "0.3", "0.125", "0", ""),
]


def _store(tmp_path):
    (tmp_path / "ensemble.toml").write_text(TOML, encoding="utf-8")
    lines = ["case,contact.mu,rotor.theta,whirl.backwardTime,touchdown.rolled,error"]
    # rows in any order, as the engines append them
    lines += [",".join(str(f) for f in row) for row in reversed(ROWS)]
    (tmp_path / "cases.csv").write_text("\n".join(lines) + "\n", encoding="utf-8")
    return tmp_path


def test_the_statistics_are_per_grid_point(tmp_path):
    result = stats.summary(_store(tmp_path))
    assert (result["cases"], result["failed"]) == (6, 1)
    points = result["points"]
    assert [p["point"] for p in points] == [{"contact.mu": "0.1"}, {"contact.mu": "0.2"}]
    assert [(p["cases"], p["failed"]) for p in points] == [(3, 0), (3, 1)]
    for p, times in zip(points, ([0.0, 0.25, 0.5], [0.75, 0.125])):
        e = p["columns"]["whirl.backwardTime"]
        assert e["n"] == len(times)
        assert e["mean"] == np.mean(times)
        assert e["quantiles"]["50%"] == np.quantile(times, 0.5)
        assert e["positive"] == sum(t > 0 for t in times)
    rolled = [p["columns"]["touchdown.rolled"] for p in points]
    assert [(r["true"], r["positive"]) for r in rolled] == [(2, 2), (1, 1)]
    # the pooled figures are still there (for compare), over every case that ran
    assert result["columns"]["whirl.backwardTime"]["n"] == 5
    text = stats.table(result)
    assert "grid point contact.mu = 0.1: 3 cases, 0 failed" in text
    assert "grid point contact.mu = 0.2: 3 cases, 1 failed" in text


def test_without_a_grid_the_statistics_are_pooled(tmp_path):
    store = _store(tmp_path)
    text = (store / "ensemble.toml").read_text(encoding="utf-8")
    (store / "ensemble.toml").write_text(text.split("[grid]")[0], encoding="utf-8")
    result = stats.summary(store)
    assert "points" not in result
    assert "grid point" not in stats.table(result)
    assert result["columns"]["whirl.backwardTime"]["positive"] == 4
