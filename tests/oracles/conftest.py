"""Oracle tests: make the oracle modules in this folder importable."""

import os
import sys
from pathlib import Path

# The oracle's matrices have a few hundred rows: on the two shared cores a
# multithreaded BLAS makes each eigen-solution several times slower (measured
# 0.5 s against 0.1 s). Effective only when numpy is not imported yet, i.e.
# when this folder's tests run on their own.
if "numpy" not in sys.modules:
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

sys.path.insert(0, str(Path(__file__).resolve().parent))
