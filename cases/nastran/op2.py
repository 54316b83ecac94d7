"""Read the real normal modes of a NASTRAN SOL 103 OP2 file with pyNastran (imported only here, when called).

The eigenvectors come from the OUGV1 table (DISPLACEMENT output of a modes
run), the frequencies and generalized masses from the real eigenvalue table
LAMA of the same run; both must be in the file.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import CaseError
from .modes import NormalModes

INSTALL_HINT = "reading NASTRAN results needs pyNastran, the 'nastran' extra: pip install 'whirlpair[nastran]'"

NORMAL_MODES = 2
"""NASTRAN's analysis code of real eigenvalue (normal modes) results."""

ANALYSES = {1: "static", 5: "frequency response", 6: "transient", 7: "pre-buckling", 8: "buckling",
            9: "complex eigenvalue", 10: "nonlinear static", 11: "geometric nonlinear static"}

GRID_POINT = 1
"""pyNastran's node type of a GRID (6 components); scalar and extra points have one."""

FREQUENCY_AGREEMENT = 1e-5
"""Relative agreement asked of the eigenvector headers' frequencies and the LAMA table's: both are stored in
single precision (6e-8), so a larger difference means the two tables belong to different runs."""


def read_op2(path: str | Path) -> NormalModes:
    """The real normal modes of one OP2 file (one eigenvector subcase)."""
    path = Path(path)
    if not path.is_file():
        raise CaseError(path, None, "NASTRAN result not found")
    try:
        from cpylog import SimpleLogger
        from pyNastran.op2.op2 import OP2
    except ImportError:
        raise ImportError(INSTALL_HINT) from None
    model = OP2(debug=None, log=SimpleLogger(level="error"))
    try:
        model.read_op2(str(path), build_dataframe=False)
    except Exception as exc:  # pyNastran signals a bad file with many exception types
        raise CaseError(path, None, f"not readable as a NASTRAN OP2 result ({type(exc).__name__}: {exc})") from None
    return normal_modes(model, path)


def normal_modes(model, path: Path) -> NormalModes:
    """Check that a pyNastran OP2 model holds one real normal-modes solution and take its arrays."""
    vectors = list(model.eigenvectors.values())
    if not vectors:
        others = sorted({ANALYSES.get(r.analysis_code, f"analysis code {r.analysis_code}")
                         for r in model.displacements.values()})
        if others:
            raise CaseError(path, None, f"not a SOL 103 normal-modes result: it holds {' and '.join(others)} "
                            "displacements and no eigenvectors")
        raise CaseError(path, None, "no eigenvectors in this result: request them in the SOL 103 case control "
                        "(DISPLACEMENT(PLOT) = ALL, or a set that holds the hub grid)")
    if len(vectors) > 1:
        raise CaseError(path, None, f"eigenvectors of {len(vectors)} subcases {sorted(model.eigenvectors)}; "
                        "expected one normal-modes subcase")
    vector = vectors[0]
    if vector.is_complex or vector.analysis_code != NORMAL_MODES:
        kind = "complex" if vector.is_complex else ANALYSES.get(vector.analysis_code,
                                                               f"analysis code {vector.analysis_code}")
        raise CaseError(path, None, f"not a SOL 103 normal-modes result: its eigenvectors are {kind}")
    lama = _eigenvalue_table(model, vector.title, path)
    mode = np.asarray(vector.modes, dtype=int)
    rows = [int(np.flatnonzero(lama.mode == m)[0]) if np.any(lama.mode == m) else -1 for m in mode]
    if -1 in rows:
        raise CaseError(path, None, f"modes {[int(m) for m, r in zip(mode, rows) if r < 0]} have eigenvectors but "
                        "no row in the eigenvalue table (LAMA)")
    frequency = np.asarray(lama.cycles, dtype=float)[rows]
    if not np.allclose(np.asarray(vector.mode_cycles, dtype=float), frequency, rtol=FREQUENCY_AGREEMENT, atol=0.0):
        raise CaseError(path, None, "the eigenvectors' frequencies differ from the eigenvalue table's (LAMA): "
                        "the two tables are not of the same run")
    grids = vector.node_gridtype[:, 1] == GRID_POINT
    return NormalModes(path=path, mode=mode, frequency_hz=frequency,
                       generalized_mass=np.asarray(lama.generalized_mass, dtype=float)[rows],
                       grid=np.asarray(vector.node_gridtype[grids, 0], dtype=int),
                       vectors=np.asarray(vector.data[:, grids, :], dtype=float))


def _eigenvalue_table(model, title: str, path: Path):
    """The real eigenvalue table (LAMA) of the eigenvectors' run: the one with their title, or the only one."""
    from pyNastran.op2.tables.lama_eigenvalues.lama_objects import RealEigenvalues

    real = {t: v for t, v in model.eigenvalues.items() if isinstance(v, RealEigenvalues)}
    if title in real:
        return real[title]
    if len(real) == 1:
        return next(iter(real.values()))
    if not real:
        raise CaseError(path, None, "no real eigenvalue table (LAMA) in this result: the generalized masses that "
                        "renormalize the modes are missing")
    raise CaseError(path, None, f"{len(real)} real eigenvalue tables {sorted(real)} and none titled {title!r} "
                    "like the eigenvectors")
