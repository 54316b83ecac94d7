"""`whirlpair cases` calls a case ready only when every solver runs it, and otherwise says which solvers can."""

import json

import pytest

from compare.cli import _case_row, main
from compare.scope import refusals
from compare.solvers import solver_modules


def _two_bladed(tmp_path):
    path = tmp_path / "two_blades.toml"
    path.write_text('extends = "paper:fig03_single_load_path"\n[case]\ntitle = "two blades"\n'
                    "[rotor]\nblade_count = 2\n")
    return path


def test_a_case_one_solver_refuses_is_listed_with_the_solvers_that_run_it(tmp_path):
    row = _case_row(_two_bladed(tmp_path), "paper")
    assert row["status"] == "runs in modal only" and row["solvers"] == ["modal"]
    assert all(set(sub["refused"]) == {"fem"} and "2 blades" in sub["refused"]["fem"] for sub in row["subcases"])


def test_every_packaged_case_names_its_solvers(capsys):
    assert main(["cases", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    installed = set(solver_modules())
    assert {"modal", "fem"} <= installed
    for row in rows:
        assert (row["status"] == "ready") == (set(row["solvers"]) == installed), row["id"]


def test_refusals_name_the_feature(tmp_path):
    from cases import load_case

    (first, *_) = load_case(_two_bladed(tmp_path)).subcases
    assert refusals(first)["modal"] is None and "N >= 3" in refusals(first)["fem"]


def test_version(capsys):
    with pytest.raises(SystemExit) as exit_:
        main(["--version"])
    assert exit_.value.code == 0 and capsys.readouterr().out.startswith("whirlpair ")
