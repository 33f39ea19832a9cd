"""The documents cite tests by `path::function`: every cited test must exist.

docs/fmi-conformance.md names, for each FMI 2.0 rule, the tests that prove it, and
docs/model.md names the tests of each check row. A renamed or deleted test must not leave a
citation that proves nothing.
"""

import re
from pathlib import Path

import pytest

from rotor_tools.paths import ROOT

CITATION = re.compile(r"`([\w./-]+)::(\w+)`")
DOCUMENTS = ["docs/fmi-conformance.md", "docs/model.md", "docs/actuator.md"]


def citations():
    for doc in DOCUMENTS:
        for path, name in CITATION.findall((ROOT / doc).read_text(encoding="utf-8")):
            yield doc, path, name


def sources(path: str):
    target = ROOT / path
    if target.is_dir():
        return [p for p in target.rglob("*") if p.suffix in (".rs", ".py")]
    return [target] if target.is_file() else []


def test_the_documents_cite_tests():
    # Guards the check below against a citation format change that would make it vacuous.
    assert len(list(citations())) > 50


@pytest.mark.parametrize("doc,path,name", list(citations()))
def test_every_cited_test_exists(doc, path, name):
    files = sources(path)
    assert files, f"{doc} cites {path}::{name}, but {path} does not exist"
    definition = re.compile(rf"^\s*(?:pub\s+)?(?:async\s+)?(?:fn|def|const|static|struct|enum)\s+{name}\b", re.M)
    assert any(
        definition.search(f.read_text(encoding="utf-8")) for f in files
    ), f"{doc} cites {path}::{name}, but no fn, def, const, static, struct or enum {name} is there"
