"""The row store of docs/ensembles.md ("The row"): DIR/cases.csv with DIR/ensemble.toml; a rerun
with the same file skips the cases present, another file is refused, a torn last line (a crash
mid-write) is dropped and its case written again, a case is never stored twice, and Reals are
written in their shortest round-trip form (every field parses back to the same bits)."""

import math
import struct
from pathlib import Path

import pytest

from rotor_tools.ensemble import engine, spec as spec_mod, store
from rotor_tools.ensemble.store import Store, StoreError

FILE = (Path(__file__).parent / "fixtures" / "ensemble-store.toml").read_text(encoding="utf-8")


@pytest.fixture
def spec(model_description):
    return spec_mod.parse(FILE, model_description)


def fake_row(spec, i):
    return {"case": i, **spec.case_inputs(i), "contact.count": i, "contact.Nmax": 0.1 * i,
            "energy.friction": None, "rotor.x": -1e-300, "error": ""}


def lines(directory):
    return (directory / "cases.csv").read_text().splitlines()


def test_a_new_store_has_the_header_and_the_copy(spec, tmp_path):
    s = Store(tmp_path, spec)
    assert s.done == set()
    assert lines(tmp_path) == [",".join(spec.columns)]
    assert (tmp_path / "ensemble.toml").read_text() == FILE


def test_a_case_is_stored_once_and_a_reopened_store_knows_its_cases(spec, tmp_path):
    s = Store(tmp_path, spec)
    assert [r["case"] for r in s.append([fake_row(spec, 3), fake_row(spec, 5)])] == [3, 5]
    assert [r["case"] for r in s.append([fake_row(spec, 5), fake_row(spec, 6)])] == [6]  # 5 again: dropped
    assert Store(tmp_path, spec).done == {3, 5, 6}
    assert [r["case"] for r in store.read(tmp_path)[1]] == ["3", "5", "6"]


def test_another_file_into_the_same_dir_is_refused(spec, tmp_path, model_description):
    Store(tmp_path, spec).append([fake_row(spec, 0)])
    other = spec_mod.parse(FILE.replace("seed = 7", "seed = 8"), model_description)
    with pytest.raises(StoreError, match="holds the rows of another ensemble file"):
        Store(tmp_path, other)
    # The same ensemble with other comments and layout is the same file.
    same = spec_mod.parse("# rerun\n" + FILE.replace("count = 12", "count =12"), model_description)
    assert Store(tmp_path, same).done == {0}


def test_a_torn_last_line_is_dropped_and_its_case_written_again(spec, tmp_path):
    s = Store(tmp_path, spec)
    s.append([fake_row(spec, i) for i in range(3)])
    whole = (tmp_path / "cases.csv").read_text()
    with open(tmp_path / "cases.csv", "a") as f:
        f.write("3,0.0147,2.2")  # the process died in the middle of case 3's line
    assert [r["case"] for r in store.read(tmp_path)[1]] == ["0", "1", "2"]  # readers skip it
    s = Store(tmp_path, spec)
    assert s.torn and s.done == {0, 1, 2}
    assert (tmp_path / "cases.csv").read_text() == whole
    s.append([fake_row(spec, 3)])
    rows = store.read(tmp_path)[1]
    assert [r["case"] for r in rows] == ["0", "1", "2", "3"]
    assert rows[3]["contact.Nmax"] == repr(0.1 * 3)


def test_a_torn_header_is_rewritten(spec, tmp_path):
    (tmp_path / "ensemble.toml").write_text(FILE)
    (tmp_path / "cases.csv").write_text("case,contact.m")
    Store(tmp_path, spec).append([fake_row(spec, 1)])
    assert lines(tmp_path)[0] == ",".join(spec.columns)
    assert len(lines(tmp_path)) == 2


@pytest.mark.parametrize("x", [0.1 + 0.2, 1e-300, 5e-324, -2.5e-5, 1285.3, 1.0 / 3.0, 2.0 ** 60])
def test_reals_are_written_in_their_shortest_round_trip_form(x):
    text = store.format_value(x)
    assert text == repr(x)
    back = store.parse_value(text)
    assert struct.pack("<d", back) == struct.pack("<d", x)
    assert store.format_value(True) == "1" and store.format_value(False) == "0"
    assert store.format_value(7) == "7" and store.format_value(None) == ""
    assert math.isnan(store.parse_value(store.format_value(math.nan)))


def test_resume_runs_only_the_missing_cases(spec, fmu_path, tmp_path):
    full, partial = tmp_path / "full", tmp_path / "partial"
    assert engine.run_serial(spec, fmu_path, full, progress=False)["ran"] == 12
    engine.run_serial(spec, fmu_path, partial, progress=False)
    text = lines(partial)
    kept = [text[0]] + text[1:5] + text[9:]        # cases 4..7 lost
    (partial / "cases.csv").write_text("\n".join(kept) + "\n" + "8,0.01")  # and a torn line
    again = engine.run_serial(spec, fmu_path, partial, progress=False)
    assert again["ran"] == 4
    assert engine.run_serial(spec, fmu_path, partial, progress=False)["ran"] == 0
    by_case = lambda d: sorted(store.read(d)[1], key=lambda r: int(r["case"]))
    assert by_case(partial) == by_case(full)
