"""The ensemble file of docs/ensembles.md ("The ensemble file"): what is accepted, how case i
expands (the grid's last variable in name order fastest, [base] overridden by grid and draws,
enumeration items by name), and that each refused input gives one message naming its key."""

from pathlib import Path

import pytest

from rotor_tools.ensemble import spec as spec_mod
from rotor_tools.ensemble.spec import SpecError
from rotor_tools.paths import ROOT

GOOD = (Path(__file__).parent / "fixtures" / "ensemble-good.toml").read_text(encoding="utf-8")


def parse(text, md):
    return spec_mod.parse(text, md)


def test_a_good_file_and_its_cases(model_description):
    s = parse(GOOD, model_description)
    assert s.steps == 4000  # 0.3 / 7.5e-5 = 4000.0000000000005 in floating point
    assert s.total == 2 * 2 * 3
    assert s.columns == ["case", "contact.law", "contact.mu", "gravity", "race.motion",
                         "contact.count", "contact.Nmax", "error"]
    # Points numbered with the grid's variables in name order (gravity, race.motion), the last
    # fastest; case i is at point i // count.
    points = [(s.values(i)["gravity"], s.values(i)["race.motion"]) for i in range(s.total)]
    assert points == [(0.0, 1), (0.0, 1), (0.0, 2), (0.0, 2), (9.81, 1), (9.81, 1),
                      (9.81, 2), (9.81, 2), (1.62, 1), (1.62, 1), (1.62, 2), (1.62, 2)]
    v = s.values(3)
    assert list(v) == sorted(v, key=str.encode)  # set in name order
    assert v["drive.Omega"] == 1285.30           # from [base]
    assert v["contact.mu"] != 0.5                # the draw overrides [base]
    assert v["contact.law"] in (1, 2)            # "linear" is item 1, 2 a code


def test_the_fingerprint_ignores_layout_and_comments(model_description):
    a = parse(GOOD, model_description)
    b = parse("# a comment\n" + GOOD.replace("count = 2", "count   =   2"), model_description)
    c = parse(GOOD.replace("count = 2", "count = 3"), model_description)
    assert a.fingerprint == b.fingerprint != c.fingerprint


def edit(old, new):
    assert old in GOOD, old
    return GOOD.replace(old, new)


REFUSED = [
    (edit("count = 2", "count = 2\ncolour = 1"), "colour: unknown key"),
    (edit("count = 2\n", ""), "count: required key missing"),
    (edit("count = 2", "count = 0"), "count: expected an integer >= 1"),
    (edit("seed = 1", "seed = -1"), "seed: expected an integer 0 <= seed < 2^63"),
    (edit('model = "RotorAuxBearing"', 'model = "Other"'), "model: 'Other' is not the FMU's model"),
    (edit("fail = 0.01\n", ""), "run.fail: required key missing"),
    (edit("fail = 0.01", "fail = 0.01\nlength = 2"), "run.length: unknown key"),
    (edit("step = 7.5e-5", "step = 7e-5"), "run.step: run.stop / run.step"),
    (edit("stop = 0.3", "stop = -0.3"), "run.stop: must be > 0"),
    (edit('"gravity" = 9.81\n"drive', '"gravity" = "strong"\n"drive'),
     'base."gravity": gravity is a Real: expected a number'),
    (edit('"gravity" = 9.81\n"drive', '"rotor.mass" = 3.0\n"drive'), "base.\"rotor.mass\": unknown variable 'rotor.mass'"),
    (edit('"gravity" = 9.81\n"drive', '"contact.Nmax" = 3.0\n"drive'),
     'base."contact.Nmax": contact.Nmax cannot be set by the importer'),
    (edit('"race.motion" = "rotating"\n"contact', '"race.motion" = "spinning"\n"contact'),
     "base.\"race.motion\": 'spinning' is not an item of race.motion (fixed = 1, rotating = 2)"),
    (edit('"race.motion" = "rotating"\n"contact', '"race.motion" = 3\n"contact'),
     'base."race.motion": 3 is not a code of race.motion'),
    (edit('"drive.Omega" = 1285.30', '"amb.active" = 1'),
     'base."amb.active": amb.active is a Boolean: expected true or false'),
    (edit('[draw."contact.law"]\nlist = ["linear", 2]', '[draw."contact.law"]\nuniform = [1, 2]'),
     'draw."contact.law".uniform: contact.law is an Enumeration: uniform draws a Real'),
    (edit("normal = [0.015, 0.002]", "normal = [0.015, -0.002]"),
     'draw."contact.mu".normal: the standard deviation must be >= 0'),
    (edit("normal = [0.015, 0.002]", "normal = [0.015]"), 'draw."contact.mu".normal: expected two numbers'),
    (edit("normal = [0.015, 0.002]", "lognormal = [0.015, 0.002]"), 'draw."contact.mu".lognormal: unknown key'),
    (edit("normal = [0.015, 0.002]", "normal = [0.015, 0.002]\nuniform = [0, 1]"),
     'draw."contact.mu": expected exactly one of uniform, normal, list'),
    (edit('list = ["linear", 2]', "list = []"), 'draw."contact.law".list: the list is empty'),
    (edit('"gravity" = [0.0, 9.81, 1.62]', '"contact.mu" = [0.01, 0.02]'),
     'grid."contact.mu": contact.mu is both drawn and on the grid'),
    (edit('"gravity" = [0.0, 9.81, 1.62]', '"gravity" = []'), 'grid."gravity": expected a non-empty list'),
    (edit('outputs = ["contact.count", "contact.Nmax"]', 'outputs = ["contact.count", "contact.count"]'),
     "outputs: contact.count is listed twice"),
    (edit('outputs = ["contact.count", "contact.Nmax"]', 'outputs = ["contact.cnt"]'),
     "outputs: unknown variable 'contact.cnt'"),
    (edit('outputs = ["contact.count", "contact.Nmax"]', 'outputs = ["contact.mu"]'),
     "outputs: contact.mu is drawn or on the grid"),
    # The TOML pitfall of a top-level key written after a table: it belongs to that table.
    (edit('outputs = ["contact.count", "contact.Nmax"]\n', "") + 'outputs = ["contact.count"]\n',
     "grid.\"outputs\": unknown variable 'outputs' (a top-level key must come before the first [table])"),
    ("model = ", "TOML: "),
]


@pytest.mark.parametrize("text,message", REFUSED, ids=[m for _, m in REFUSED])
def test_each_refused_input_gives_its_message(model_description, text, message):
    with pytest.raises(SpecError) as info:
        parse(text, model_description)
    assert str(info.value).startswith(message), str(info.value)


def test_the_default_outputs_are_the_docs_list(model_description):
    # docs/ensembles.md, "The row": the default columns, in the doc's order, all in the FMU.
    doc = (ROOT / "docs" / "ensembles.md").read_text(encoding="utf-8")
    table = doc.split("The default `outputs`", 1)[1]
    named = [n for line in table.splitlines() if line.startswith("| `")
             for n in line.split("|")[1].replace("`", "").replace(" ", "").split(",")]
    assert tuple(named) == spec_mod.DEFAULT_OUTPUTS
    text = edit('outputs = ["contact.count", "contact.Nmax"]\n', "")
    assert [v.name for v in parse(text, model_description).outputs] == list(spec_mod.DEFAULT_OUTPUTS)
