"""The README's user-case example works from any directory (examples are tests, STYLE.md)."""

import re
from pathlib import Path

from cases import load_case

README = Path(__file__).resolve().parents[2] / "README.md"


def test_the_readme_user_case_loads_from_a_directory_outside_the_package(tmp_path, monkeypatch):
    blocks = re.findall(r"```toml\n(.*?)```", README.read_text(), flags=re.S)
    [example] = [b for b in blocks if 'extends = "paper:' in b]
    folder = tmp_path / "somewhere" / "else"
    folder.mkdir(parents=True)
    (folder / "stiff_pylon.toml").write_text(example)
    monkeypatch.chdir(tmp_path)
    case = load_case(Path("somewhere/else/stiff_pylon.toml"))
    assert case.id == "stiff_pylon" and [s.id for s in case.subcases] == [
        "stiff_pylon[delta3_deg=-15.0]", "stiff_pylon[delta3_deg=-30.0]"]
    pylon = case.subcases[0].model.airframe.rigid_pylon
    assert (pylon.pitch_spring_in_lb_per_rad, pylon.pitch_damper_in_lb_s_per_rad) == (126000.0, 80.0)
    assert case.chain[0].name == "fig03_single_load_path.toml"   # the paper chain below fig05 came along
