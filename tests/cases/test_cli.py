"""The case commands of the CLI: cases, show (with provenance) and validate (clear errors, non-zero exit)."""

import json
import subprocess
import sys

from compare.cli import main

from .conftest import MINIMAL


def test_cases_json_lists_every_paper_case_with_sweeps_expanded(capsys):
    assert main(["cases", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    ids = {r["id"] for r in rows}
    assert "fig03_single_load_path" in ids and "fig19_density_expanded_range" in ids
    fig3 = next(r for r in rows if r["id"] == "fig03_single_load_path")
    assert [s["id"] for s in fig3["subcases"]][1] == "fig03_single_load_path[delta3_deg=-15]"


def test_show_fig16_sets_delta3_in_its_own_file_and_inherits_the_rest(capsys):
    assert main(["show", "fig16_delta3"]) == 0
    lines = capsys.readouterr().out.splitlines()
    delta3 = next(line for line in lines if line.startswith("rotor.pitch_link.delta3_deg"))
    assert "fig16_delta3.toml" in delta3
    others = [line for line in lines if " <- " in line and not line.startswith(("rotor.pitch_link.delta3_deg",
                                                                                 "reference"))]
    assert others and all("fig16_delta3.toml" not in line for line in others)


def test_validate_bad_case_exits_non_zero_with_one_paragraph_and_no_traceback(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(MINIMAL + "\n[rotor.pitch_link]\nstiffness_lb_per_in = -5\n")
    run = subprocess.run([sys.executable, "-m", "compare.cli", "validate", str(bad)], capture_output=True, text=True)
    assert run.returncode != 0
    assert "Traceback" not in run.stderr
    assert str(bad) in run.stderr and "rotor.pitch_link.stiffness_lb_per_in" in run.stderr
    assert len(run.stderr.strip().splitlines()) == 1


def test_validate_accepts_every_paper_case(capsys):
    from cases import paper_case_paths
    assert main(["validate", *map(str, paper_case_paths())]) == 0


BROKEN = {
    "unknown key": (MINIMAL + "\n[rotor]\nchrod_in = 6\n", "rotor.chrod_in"),
    "wrong type": (MINIMAL + '\n[rotor]\nblade_count = "three"\n', "rotor.blade_count"),
    "negative stiffness": (MINIMAL + "\n[rotor]\ngimbal_spring_in_lb_per_rad = -25\n",
                           "rotor.gimbal_spring_in_lb_per_rad"),
    "extends cycle": ('extends = "broken.toml"\n' + MINIMAL, "extends"),
}


def test_each_kind_of_broken_case_gets_a_clear_one_line_error(tmp_path):
    for kind, (text, key) in BROKEN.items():
        bad = tmp_path / "broken.toml"
        bad.write_text(text)
        run = subprocess.run([sys.executable, "-m", "compare.cli", "validate", str(bad)],
                             capture_output=True, text=True)
        assert run.returncode != 0, kind
        assert "Traceback" not in run.stderr, kind
        assert len(run.stderr.strip().splitlines()) == 1, kind
        assert "broken.toml" in run.stderr and f"key '{key}'" in run.stderr, (kind, run.stderr)
