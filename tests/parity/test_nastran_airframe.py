"""The NASTRAN fixture imported as the airframe of the Fig. 6 rotor, run in both solvers.

The fixture (tests/data/nastran) is a 10 in steel cantilever with its lowest
modes at 456.66 Hz, 37 times the rotor speed: as a wing under the Fig. 6 rotor
(rigid blades, dual load path) it is nearly a fixed shaft, and the rotor's
whirl-band roots, the gimbal roots below 2/rev where the paper's whirl flutter
lives, must barely move from those on a fixed shaft (``airframe.model =
"fixed"``). The paper's own Table 3 wing (3.43 Hz) moves the lowest of them by
far more, so the bound below tells a stiff airframe from a real one. Its tip
grid 11 carries a CONM2 of 2.59e-3 lb-s^2/in, a 1.0 lb weight: that is the
lumped mass the case removes (``remove_lumped_mass``) before adding the rotor.

solver_fem refuses a fixed shaft, so its roots on the imported airframe are
checked against solver_modal's on the same airframe (the parity tolerances)
and against solver_modal's fixed-shaft roots. Measured: solver_modal 0.5 s per
case at two airspeeds; solver_fem 18 s at one (150 kt).
"""

import importlib.util
from pathlib import Path

import numpy as np
import pytest

import solver_fem
import solver_modal
from cases import load_case
from cases.catalog import PAPER_DIR
from compare.tolerances import Tolerances

pytestmark = pytest.mark.skipif(importlib.util.find_spec("pyNastran") is None,
                                reason="pyNastran is not installed (the 'nastran' extra: "
                                       "pip install -e '.[test,nastran]')")

OP2_FILE = Path(__file__).resolve().parents[1] / "data" / "nastran" / "beam_modes_m1.op2"
KEPT = [1, 2, 3, 4, 5, 6]          # both bending pairs, torsion and extension: everything below 5 kHz
WHIRL_BAND_HZ = 2 * 742.0 / 60.0    # 2/rev at the Table 1 rotor speed
BARELY = 0.01
"""Largest relative move |d lambda| / |lambda| of a whirl-band root on the stiff airframe. Measured: at most
8e-4 (the 1.1-1.6 Hz root; the 23 Hz root 1e-4); the Table 3 wing moves the lowest root by 6 % at 60 kt and 31 %
at 150 kt, so 1 % sits a decade above the one and well below the other."""


def roots(eigen, speed_kt: float) -> np.ndarray:
    rows = eigen[eigen["speed_kt"] == speed_kt]
    return rows["real_per_s"].to_numpy() + 1j * rows["imag_rad_per_s"].to_numpy()


def moves(reference: np.ndarray, other: np.ndarray) -> np.ndarray:
    """For each reference root in the whirl band, how far the nearest root of ``other`` lies, relative."""
    band = reference[reference.imag / (2 * np.pi) < WHIRL_BAND_HZ]
    assert band.size == 2, f"expected the two gimbal roots below 2/rev, found {band}"
    return np.array([np.min(np.abs(other - r)) / abs(r) for r in band])


@pytest.fixture(scope="module")
def subcases(tmp_path_factory):
    from cases.nastran import airframe_from_nastran, parse_axes

    folder = tmp_path_factory.mktemp("nastran_airframe")
    airframe_from_nastran(OP2_FILE, 11, folder / "wing.toml", axes=parse_axes("-y,x,z"), keep=KEPT)
    fig06 = PAPER_DIR / "fig06_rigid_rotor_wing.toml"
    texts = {
        "stiff": f'extends = "{fig06}"\n[case]\ntitle = "Fig. 6 rotor on the NASTRAN cantilever"\n'
                 '[operating]\nspeeds_kt = [60, 150]\n'
                 '[airframe.modal]\nmodes_file = "wing.toml"\nlumped_rotor_weight_lb = 1.0\n'
                 'rotor_mass_accounting = "remove_lumped_mass"\n',
        "stiff_150": 'extends = "stiff.toml"\n[case]\ntitle = "the same at 150 kt"\n[operating]\nspeeds_kt = [150]\n',
        "fixed": 'extends = "stiff.toml"\n[case]\ntitle = "the same rotor on a fixed shaft"\n'
                 '[airframe]\nmodel = "fixed"\n',
        "table3": f'extends = "{fig06}"\n[case]\ntitle = "Fig. 6 on Table 3"\n[operating]\nspeeds_kt = [60, 150]\n',
    }
    for name, text in texts.items():
        (folder / f"{name}.toml").write_text(text)
    return {name: load_case(folder / f"{name}.toml").subcases[0] for name in texts}


@pytest.fixture(scope="module")
def modal(subcases):
    return {name: solver_modal.analyze(subcases[name]).eigen for name in ("stiff", "fixed", "table3")}


@pytest.fixture(scope="module")
def fem(subcases):
    return solver_fem.analyze(subcases["stiff_150"]).eigen


def test_the_imported_table_is_the_airframe_of_the_case(subcases):
    modes = subcases["stiff"].model.airframe.modal.modes
    assert [m.name for m in modes] == [f"mode_{n}" for n in KEPT]
    assert modes[0].frequency_hz == pytest.approx(456.66, abs=0.005)


@pytest.mark.parametrize("speed_kt", [60.0, 150.0])
def test_modal_solver_each_airframe_mode_adds_a_root_and_the_whirl_band_barely_moves(modal, speed_kt):
    fixed, stiff = roots(modal["fixed"], speed_kt), roots(modal["stiff"], speed_kt)
    assert stiff.size == fixed.size + len(KEPT)
    moved = moves(fixed, stiff)
    assert np.all(moved < BARELY), f"whirl-band roots moved by {moved} on the stiff airframe"
    assert np.all(moved > 1e-6), "the airframe left the rotor untouched: its modes did not couple"
    assert moves(fixed, roots(modal["table3"], speed_kt))[0] > 5 * BARELY      # a real wing is not 'barely'


def test_fe_solver_runs_on_the_imported_airframe_and_agrees_with_the_modal_solver(modal, fem):
    tol = Tolerances()
    modal_stiff, fe = roots(modal["stiff"], 150.0), roots(fem, 150.0)
    assert fe.size == roots(modal["fixed"], 150.0).size + len(KEPT)
    assert np.all(moves(roots(modal["fixed"], 150.0), fe) < BARELY)
    for root in fe:
        other = modal_stiff[np.argmin(np.abs(modal_stiff - root))]
        f_fe, f_modal = root.imag / (2 * np.pi), other.imag / (2 * np.pi)
        assert abs(f_fe - f_modal) <= max(tol.frequency_fraction * f_modal, tol.frequency_hz), (f_fe, f_modal)
        assert abs(-root.real / abs(root) + other.real / abs(other)) <= tol.damping_ratio, (root, other)
