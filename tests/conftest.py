"""Every test can import the shared helpers of tests/helpers (the test tree is not a package)."""

import sys
from pathlib import Path

sys.path.append(str(Path(__file__).resolve().parent / "helpers"))
