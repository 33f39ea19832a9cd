"""The engines of docs/ensembles.md ("Running on a cluster"): the Dask engine on a LocalCluster
gives the rows of the serial in-process run of case.py, bit for bit; a case the FMU refuses is
a row with its error and the run goes on; a worker that lacks fmpy or the platform binary is
named in one message; the CLI runs, summarises and compares stores."""

from pathlib import Path

import pytest

from rotor_tools.ensemble import cli, engine, spec as spec_mod, stats, store

FILE = spec_mod.drop_file(40, seed=2024, stop=0.02, fail=0.002, race="fixed",
                          outputs=("contact.count", "contact.Nmax", "energy.friction", "rotor.Omega", "race.omega", "rotor.x", "rotor.y"))

FAILING = (Path(__file__).parent / "fixtures" / "ensemble-failing.toml").read_text(encoding="utf-8")


def by_case(directory):
    columns, rows = store.read(directory)
    return columns, sorted(rows, key=lambda r: int(r["case"]))


@pytest.fixture(scope="module")
def serial(model_description, fmu_path, tmp_path_factory):
    out = tmp_path_factory.mktemp("serial")
    spec = spec_mod.parse(FILE, model_description)
    engine.run_serial(spec, fmu_path, out, progress=False)
    return out


def test_the_localcluster_engine_equals_the_serial_run_bit_for_bit(serial, fmu_path, tmp_path, capsys):
    file = tmp_path / "drop.toml"
    file.write_text(FILE)
    out = tmp_path / "dask"
    cli.main(["run", str(file), "--out", str(out), "--fmu", str(fmu_path), "--workers", "2",
              "--batch", "3"])
    captured = capsys.readouterr()
    assert "40/40 cases, 0 failed" in captured.err  # the progress line
    columns, rows = by_case(out)
    ref_columns, ref_rows = by_case(serial)
    assert columns == ref_columns
    assert [int(r["case"]) for r in rows] == list(range(40))
    assert all(r["error"] == "" for r in rows)
    assert rows == ref_rows  # every field's text: repr of the same bits
    # The runs did something: the draws vary and the rotor touched down.
    assert len({r["contact.mu"] for r in rows}) == 40
    assert all(int(r["contact.count"]) >= 1 for r in rows)
    # A rerun finds every case present and runs none.
    cli.main(["run", str(file), "--out", str(out), "--fmu", str(fmu_path), "--workers", "0"])
    assert "0 cases run" in capsys.readouterr().out


def test_a_refused_case_is_a_row_with_its_error_and_the_run_goes_on(model_description, fmu_path, tmp_path):
    spec = spec_mod.parse(FAILING, model_description)
    result = engine.run_dask(spec, fmu_path, tmp_path / "dask", workers=2, batch=4, progress=False)
    engine.run_serial(spec, fmu_path, tmp_path / "serial", progress=False)
    _, rows = by_case(tmp_path / "dask")
    assert len(rows) == 16
    bad = [r for r in rows if r["rotor.m"] == "-1.0"]
    good = [r for r in rows if r["rotor.m"] == "3.36"]
    assert bad and good and result["failed"] == len(bad)
    for r in bad:
        assert r["error"].startswith("exitInitializationMode: ")
        assert "rotor.m" in r["error"]  # the FMU's own message, from its logger
        assert r["contact.count"] == r["rotor.x"] == r["contact.sticking"] == ""
    for r in good:
        assert r["error"] == "" and r["rotor.x"] != "" and r["contact.sticking"] in ("0", "1")
    # Reset after a refused case leaves no trace: the serial run (other batches) agrees.
    assert rows == by_case(tmp_path / "serial")[1]
    # The statistics leave the failed cases out and count a Boolean's true cases.
    summary = stats.summary(tmp_path / "dask")
    assert summary["failed"] == len(bad)
    sticking = summary["columns"]["contact.sticking"]
    assert sticking["n"] == len(good)
    assert sticking["true"] == sum(r["contact.sticking"] == "1" for r in good)


class FakeClient:
    """client.run(eval, PROBE) of two workers: one complete, one without fmpy on macOS."""

    def run(self, function, expression):
        assert function is eval
        here = eval(expression)
        return {"tcp://10.0.0.1:1": here,
                "tcp://10.0.0.2:2": {"missing": ["fmpy"], "system": "Darwin", "machine": "arm64",
                                     "python": "3.12.1"}}


def test_a_worker_lacking_fmpy_or_the_binary_is_named(fmu_path):
    with pytest.raises(engine.EngineError) as info:
        engine.check_workers(FakeClient(), fmu_path, "RotorAuxBearing")
    message = str(info.value)
    assert message.startswith("worker tcp://10.0.0.2:2 (Python 3.12.1) lacks fmpy, the FMU's darwin64 binary")
    assert "10.0.0.1" not in message  # this machine's worker has everything
    assert "linux64" in message       # what the archive has


def test_stats_and_compare(serial, tmp_path, capsys, model_description, fmu_path):
    cli.main(["stats", str(serial), "--plots"])
    text = capsys.readouterr().out
    assert text.startswith("40 cases, 0 failed")
    assert "contact.Nmax" in text and "convergence of the mean" in text
    assert (serial / "stats.json").is_file()
    assert (serial / "plots" / "contact.Nmax.png").stat().st_size > 1000
    assert (serial / "plots" / "convergence.png").stat().st_size > 1000
    result = stats.summary(serial)
    e = result["columns"]["contact.mu"]
    assert e["n"] == 40
    assert e["mean_ci"][0] < e["mean"] < e["mean_ci"][1]
    assert e["median_ci"][0] <= e["quantiles"]["50%"] <= e["median_ci"][1]
    assert [c[0] for c in e["convergence"]] == [10, 20, 40]
    # the same bootstrap seed: the same intervals
    assert stats.summary(serial)["columns"]["contact.mu"]["mean_ci"] == e["mean_ci"]
    # Another seed is another sample of the same distributions.
    other = tmp_path / "other"
    spec = spec_mod.parse(FILE.replace("seed = 2024", "seed = 2025").replace("count = 40", "count = 10"),
                          model_description)
    engine.run_serial(spec, fmu_path, other, progress=False)
    cli.main(["compare", str(serial), str(other), "--plots", str(tmp_path / "cmp")])
    text = capsys.readouterr().out
    assert "A = " in text and "contact.Nmax" in text
    assert (tmp_path / "cmp" / "contact.Nmax.png").is_file()



def test_a_worker_with_two_threads_gives_each_thread_its_own_instance(serial, fmu_path, model_description, tmp_path):
    from distributed import Client, LocalCluster

    spec = spec_mod.parse(FILE, model_description)
    with LocalCluster(n_workers=1, threads_per_worker=2, processes=True, dashboard_address=":0") as cluster, \
            Client(cluster) as client:
        engine.run_dask(spec, fmu_path, tmp_path / "threads", client=client, batch=2, progress=False)
    assert by_case(tmp_path / "threads") == by_case(serial)


def test_bench_prints_its_figures(fmu_path, capsys):
    # The figures are timings: only their presence is checked, not their values.
    cli.main(["bench", "--fmu", str(fmu_path), "--cases", "8", "--repeats", "1", "--stop", "0.01",
              "--batch", "4"])
    out = capsys.readouterr().out
    for text in ("bench: 8 cases of 0.01 s", "serial in-process:", "dask, 1 worker:",
                 "dask, 2 workers:", "overhead", "scaling 1 -> 2 workers: x"):
        assert text in out, out
