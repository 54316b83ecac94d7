"""The worked example in solver_fem/fe/README.md runs and its assertions hold (documentation cannot rot)."""

import re
from pathlib import Path

README = Path(__file__).resolve().parents[3] / "solver_fem" / "fe" / "README.md"


def test_readme_example_runs():
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)
    assert blocks, "README.md has no python example"
    for block in blocks:
        exec(compile(block, str(README), "exec"), {})
