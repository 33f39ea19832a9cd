"""The two ensemble engines give the same rows (docs/ensembles.md, issue 22): the rayon engine,
`rotor-studies drop --ensemble` (the model in-process), and the Dask engine, `rotor-ensemble
run` (the packaged FMU through fmpy on a LocalCluster), run one file; every case is in both
stores once, and every field parses to the same value, bit for bit (a failed case is a row
with an error and no values in both)."""

import csv
import math
import os
import subprocess
import sys
from pathlib import Path

from rotor_tools.paths import ROOT

# Short levitated drops over the phase, μ and the race, one grid point refused (rotor.m < 0):
# 3 x 2 grid points x 4 cases = 24 rows, with the default outputs (each engine's own list: the
# same header shows the lists are one).
ENSEMBLE = (Path(__file__).parent / "fixtures" / "ensemble-engines.toml").read_text(encoding="utf-8")


def rows(store: Path) -> dict:
    with open(store / "cases.csv", newline="") as f:
        return {int(r["case"]): r for r in csv.DictReader(f)}


def same(a: str, b: str) -> bool:
    if a == "" or b == "":
        return a == b
    x, y = float(a), float(b)
    return x == y or (math.isnan(x) and math.isnan(y))


def test_the_rayon_and_the_dask_engine_give_the_same_rows(tmp_path, fmu_path):
    file = tmp_path / "ensemble.toml"
    file.write_text(ENSEMBLE)
    subprocess.run(
        ["cargo", "run", "--release", "-q", "-p", "rotor_studies", "--bin", "rotor-studies",
         "--", "drop", "--ensemble", str(file), "--out", str(tmp_path / "rayon")],
        cwd=ROOT, check=True, capture_output=True, text=True,
    )
    subprocess.run(
        [sys.executable, "-m", "rotor_tools.ensemble", "run", str(file),
         "--out", str(tmp_path / "dask"), "--fmu", str(fmu_path), "--workers", "2"],
        cwd=ROOT, check=True, capture_output=True, text=True,
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
    )
    rayon, dask = rows(tmp_path / "rayon"), rows(tmp_path / "dask")
    assert sorted(rayon) == sorted(dask) == list(range(24))
    failed = 0
    for case in rayon:
        a, b = rayon[case], dask[case]
        assert list(a) == list(b), "the same columns"
        assert bool(a["error"]) == bool(b["error"]), (case, a["error"], b["error"])
        failed += bool(a["error"])
        for column in a:
            if column != "error":
                assert same(a[column], b[column]), (case, column, a[column], b[column])
    # rotor.m = -1 is refused at initialization: its grid point's 8 cases.
    assert failed == 8
