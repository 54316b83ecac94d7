"""The NASTRAN importer on a real MSC Nastran SOL 103 result (tests/data/nastran, see its README).

The fixture is a 10 in steel cantilever along the model's +X, clamped at grid 1,
with a 1 lb point mass at its tip grid 11, MAX-normalized eigenvectors. As a
wing it runs along the rotor's +Y (outboard), so rotor X (aft), Y, Z are the
model's -y, +x, +z. Its section is round: the bending modes come in pairs whose
vectors NASTRAN chose arbitrarily within the pair, so the checks use only what
does not depend on that choice (frequencies, generalized masses, the pair's
subspace through its projector).

Single precision: the OP2 stores eigenvectors and generalized masses as 32-bit
floats (relative spacing 6e-8), so quantities computed from them agree to about
1e-7; the tolerances below of 1e-6 leave a factor of ten for sums over a dozen
grids.
"""

import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest

from cases import CaseError, load_case
from cases.catalog import PAPER_DIR
from cases.nastran import airframe_from_nastran, hub_modes, model_units, parse_axes, read_op2
from cases.nastran.modes import NormalModes
from compare.cli import main

DATA = Path(__file__).resolve().parents[1] / "data" / "nastran"
OP2_FILE = DATA / "beam_modes_m1.op2"
WING_AXES = "-y,x,z"
FLOAT32 = 1e-6

needs_pynastran = pytest.mark.skipif(importlib.util.find_spec("pyNastran") is None,
                                     reason="pyNastran is not installed (the 'nastran' extra: "
                                            "pip install -e '.[test,nastran]')")


def lumped_mass_matrix(grids: np.ndarray) -> np.ndarray:
    """The diagonal of NASTRAN's lumped mass matrix of the fixture, per grid and component, from the deck's cards.

    MAT1 density 7.4851e-4 lb-s^2/in^4; PBARL/PBEAML ROD of radius 1.0 in (A = pi, J = pi/2); ten 1 in elements
    from grid 1 to 11, each lumping half its mass on each end grid (translations only; the CBEAM, element 10,
    also lumps half its polar inertia rho J L on R1 of grids 10 and 11); CONM2 at grid 11: 2.59e-3 lb-s^2/in and
    2.59e-3 lb-in-s^2 about each axis. Grid 12 carries nothing.
    """
    rho, area, polar, length = 7.4851e-4, np.pi, np.pi / 2, 1.0
    mass = {g: np.zeros(6) for g in grids}
    for element in range(1, 11):
        for g in (element, element + 1):
            mass[g][:3] += rho * area * length / 2
    for g in (10, 11):
        mass[g][3] += rho * polar * length / 2
    mass[11] += 2.59e-3
    return np.array([mass[g] for g in grids])


@pytest.fixture(scope="module")
def modes():
    if importlib.util.find_spec("pyNastran") is None:
        pytest.skip("pyNastran is not installed (the 'nastran' extra: pip install -e '.[test,nastran]')")
    return read_op2(OP2_FILE)


@pytest.fixture
def table(tmp_path, modes):
    """The fixture as a wing: its first six modes (both bending pairs, torsion, extension) at the tip grid."""
    out = tmp_path / "wing.toml"
    airframe_from_nastran(OP2_FILE, 11, out, axes=parse_axes(WING_AXES), keep=[1, 2, 3, 4, 5, 6])
    return out


# --- what the file holds -------------------------------------------------------------


@needs_pynastran
def test_frequencies_and_generalized_masses_are_those_its_readme_states(modes):
    # README: 456.66 Hz (pair), 2674.59 Hz (pair), 3554.92 Hz, 4507.49 Hz, given to 0.01 Hz
    assert modes.mode.tolist() == list(range(1, 11))
    assert modes.frequency_hz[:6] == pytest.approx([456.66, 456.66, 2674.59, 2674.59, 3554.92, 4507.49], abs=0.005)
    # README: 0.00871917, 0.00871917, 0.01714052, 0.01714052 (deck units), six figures: half a unit of the last
    assert modes.generalized_mass[:4] == pytest.approx([0.00871917, 0.00871917, 0.01714052, 0.01714052],
                                                       rel=6e-7)


@needs_pynastran
def test_the_files_generalized_masses_are_those_of_its_own_vectors_and_the_decks_masses(modes):
    """phi^T M phi of the file's MAX-normalized vectors with the deck's lumped masses is the LAMA table's value:
    the reader pairs each vector with its own generalized mass, and the mass matrix used below is NASTRAN's."""
    from pyNastran.op2.op2 import read_op2 as pynastran_read

    weight = next(iter(pynastran_read(str(OP2_FILE), debug=None).grid_point_weight.values()))
    mass = lumped_mass_matrix(modes.grid)
    assert mass[:, 0].sum() == pytest.approx(weight.mass[0], rel=FLOAT32)   # the OP2's own grid point weight
    assert np.einsum("kgc,gc,kgc->k", modes.vectors, mass, modes.vectors) == pytest.approx(modes.generalized_mass,
                                                                                           rel=FLOAT32)
    assert np.abs(modes.vectors).max(axis=(1, 2)) == pytest.approx(1.0)    # MAX normalization: not unit mass


@needs_pynastran
def test_renormalized_modes_have_unit_generalized_mass(modes, table):
    """Each table mode is the file's vector times one factor s (translations and rotations alike, in inches: the
    deck is in-lbf-s); s^2 phi^T M phi, with the deck's mass matrix, is then the mode's generalized mass: 1."""
    written = load_modes(table)
    hub = modes.hub(11)[:6] @ np.kron(np.eye(2), parse_axes(WING_AXES)).T
    mass = lumped_mass_matrix(modes.grid)
    for i, mode in enumerate(written):
        shape = np.array(shape_of(mode))
        s_translation = np.linalg.norm(shape[:3]) / np.linalg.norm(hub[i, :3])
        s_rotation = np.linalg.norm(shape[3:]) / np.linalg.norm(hub[i, 3:])
        assert s_rotation == pytest.approx(s_translation, rel=FLOAT32)
        assert shape == pytest.approx(s_translation * hub[i], abs=FLOAT32 * np.abs(shape).max())
        generalized_mass = s_translation**2 * np.einsum("gc,gc,gc->", modes.vectors[i], mass, modes.vectors[i])
        assert generalized_mass == pytest.approx(1.0, rel=FLOAT32)


@needs_pynastran
def test_each_bending_pair_spans_bending_across_the_span_whatever_basis_nastran_chose(table):
    """The projector P = sum over the pair of shape shape^T is basis-independent. A round section bends alike in
    X and Z: no span (Y) translation or twist (theta_y), equal X and Z blocks, and the right-hand rule ties
    slope to deflection with opposite signs: theta_x = +dz/dy, theta_z = -dx/dy."""
    written = load_modes(table)
    for pair in ((0, 1), (2, 3)):
        shapes = np.array([shape_of(written[i]) for i in pair])
        assert written[pair[0]].frequency_hz == written[pair[1]].frequency_hz
        p = shapes.T @ shapes
        x, y, z, tx, ty, tz = range(6)
        scale = p[z, z]
        assert abs(p[y, y]) < FLOAT32 * scale and abs(p[ty, ty]) < FLOAT32 * p[tx, tx]
        assert p[x, x] == pytest.approx(p[z, z], rel=FLOAT32)
        assert p[tx, tx] == pytest.approx(p[tz, tz], rel=FLOAT32)
        assert abs(p[x, z]) < FLOAT32 * scale
        assert p[z, tx] == pytest.approx(-p[x, tz], rel=FLOAT32)
        assert abs(p[z, tx]) > 0.1 * np.sqrt(p[z, z] * p[tx, tx])    # the coupling is there to have a sign
    torsion, extension = written[4], written[5]
    assert abs(torsion.theta_y_rad) > 1e3 * max(abs(v) for v in shape_of(torsion) if v != torsion.theta_y_rad)
    assert abs(extension.y_in) > 1e3 * max(abs(v) for v in shape_of(extension) if v != extension.y_in)


# --- the written table -------------------------------------------------------------


@needs_pynastran
def test_the_written_table_is_a_valid_airframe_for_the_case_loader(table, write):
    case = write("wing_case.toml", f"""
        extends = "{PAPER_DIR / 'fig06_rigid_rotor_wing.toml'}"
        [case]
        title = "Fig. 6 rotor on the NASTRAN fixture"
        [airframe.modal]
        modes_file = "{table}"
        lumped_rotor_weight_lb = 1.0
        """)
    sub = load_case(case).subcases[0]
    loaded = sub.model.airframe.modal.modes
    assert [m.name for m in loaded] == [f"mode_{n}" for n in range(1, 7)]
    assert loaded == load_modes(table)
    text = table.read_text()
    assert "generalized_mass_lb_in_s2 = 1.0" in text and "X = -y, Y = +x, Z = +z" in text


@needs_pynastran
def test_names_given_replace_the_generated_ones(tmp_path, modes):
    out = tmp_path / "named.toml"
    written = airframe_from_nastran(OP2_FILE, 11, out, axes=parse_axes(WING_AXES), keep=[5, 1],
                                    names=["wing_torsion", "wing_beam"])
    assert [(m.name, round(m.frequency_hz, 2)) for m in written] == [("wing_torsion", 3554.92),
                                                                    ("wing_beam", 456.66)]


# --- units ---------------------------------------------------------------------------


def metric_result(result: NormalModes, mass_unit_kg: float, length_unit_m: float) -> NormalModes:
    """What NASTRAN writes for the same model in other units (it cannot run here, so the deck is scaled).

    Same eigenvalues; each vector the same physical shape, re-scaled by MAX normalization in the new units
    (its largest component 1, a rotation once translations shrink to metres); the generalized mass of that
    vector in mass x length^2 of the new units. Exact constants, independent of cases.nastran.units: 1 in =
    0.0254 m, 1 lbf = 0.45359237 kg x 9.80665 m/s^2, so 1 lbf-s^2/in = 4.4482216152605 / 0.0254 kg.
    """
    kg_per_slinch = 0.45359237 * 9.80665 / 0.0254
    length = np.array([0.0254 / length_unit_m] * 3 + [1.0] * 3)
    vectors = result.vectors * length
    rescale = 1.0 / np.abs(vectors).max(axis=(1, 2))
    vectors = vectors * rescale[:, None, None]
    mass = result.generalized_mass * rescale**2 * kg_per_slinch / mass_unit_kg * (0.0254 / length_unit_m) ** 2
    return NormalModes(path=result.path, mode=result.mode, frequency_hz=result.frequency_hz,
                       generalized_mass=mass, grid=result.grid, vectors=vectors)


@needs_pynastran
@pytest.mark.parametrize("length, unit, mass_kg, length_m", [
    ("m", {"mass": "kg"}, 1.0, 1.0),
    ("mm", {"force": "N"}, 1000.0, 1e-3),        # N-mm-s decks: mass in tonnes
    ("ft", {"mass": "slug"}, 0.45359237 * 9.80665 / 0.3048, 0.3048),
])
def test_a_deck_in_other_units_gives_the_same_table(modes, length, unit, mass_kg, length_m):
    """Only floating-point rounding separates the tables (1e-12); a wrong factor anywhere shows at its own size."""
    axes = parse_axes(WING_AXES)
    inch = hub_modes(modes, 11, model_units("in", force="lbf"), axes)
    other = hub_modes(metric_result(modes, mass_kg, length_m), 11, model_units(length, **unit), axes)
    for a, b in zip(inch, other):
        assert a.frequency_hz == b.frequency_hz
        assert shape_of(b) == pytest.approx(shape_of(a), rel=1e-12, abs=1e-12 * max(map(abs, shape_of(a))))


def test_unit_factors_are_the_exact_definitions():
    assert model_units("m", mass="kg").lb_s2_per_in_per_mass == pytest.approx(0.0254 / 4.4482216152605, rel=1e-14)
    assert model_units("mm", force="N").lb_s2_per_in_per_mass == \
        pytest.approx(model_units("m", mass="t").lb_s2_per_in_per_mass, rel=1e-14)
    assert model_units("in", mass="lbm").lb_s2_per_in_per_mass == pytest.approx(0.0254 / 9.80665, rel=1e-14)
    assert model_units().mass == "lbf-s^2/in" and model_units().in_per_length == 1.0


def test_unit_and_axes_mistakes_name_the_option():
    with pytest.raises(CaseError, match="'mass'.*not both"):
        model_units("m", mass="kg", force="N")
    with pytest.raises(CaseError, match="'length'.*furlong"):
        model_units("furlong")
    with pytest.raises(CaseError, match="'axes'.*right-handed"):
        parse_axes("y,x,z")
    with pytest.raises(CaseError, match="'axes'.*three signed axes"):
        parse_axes("-y,x")


# --- the command and its errors --------------------------------------------------------


@needs_pynastran
def test_command_writes_the_table_and_prints_it(tmp_path, capsys):
    out = tmp_path / "wing.toml"
    assert main(["airframe-from-nastran", str(OP2_FILE), "--grid", "11", "--out", str(out),
                 f"--axes={WING_AXES}", "--modes", "1-4"]) == 0
    printed = capsys.readouterr().out
    assert "mode_1" in printed and "456.66" in printed and f"wrote {out}" in printed
    assert [m.name for m in load_modes(out)] == ["mode_1", "mode_2", "mode_3", "mode_4"]


def static_op2(path: Path) -> Path:
    """A static (SOL 101 kind) displacement result, written by pyNastran from the fixture's first mode shape."""
    from cpylog import SimpleLogger
    from pyNastran.op2.op2 import OP2
    from pyNastran.op2.tables.oug.oug_displacements import RealDisplacementArray

    vector = read_pynastran(OP2_FILE).eigenvectors[1]
    static = OP2(debug=None, log=SimpleLogger(level="error"))
    static.set_mode("msc")
    static.displacements[1] = RealDisplacementArray.add_static_case(
        "OUGV1", vector.node_gridtype, vector.data[:1].copy(), isubcase=1, is_sort1=True)
    static.write_op2(str(path))
    return path


def modes_op2_without_vectors(path: Path) -> Path:
    """The fixture's run rewritten by pyNastran without its eigenvectors (its modal forces and stresses kept)."""
    model = read_pynastran(OP2_FILE)
    model.eigenvectors.clear()
    model.write_op2(str(path))
    return path


def read_pynastran(path: Path):
    from cpylog import SimpleLogger
    from pyNastran.op2.op2 import OP2

    model = OP2(debug=None, log=SimpleLogger(level="error"))
    model.read_op2(str(path), build_dataframe=False)
    return model


@needs_pynastran
@pytest.mark.parametrize("make, argv, expected", [
    (lambda d: OP2_FILE, ["--grid", "99"], "{file}, option --grid: grid 99 has no eigenvector in this result "
                                           "(the eigenvectors cover grids 1, 2, 3"),
    (lambda d: d / "missing.op2", ["--grid", "11"], "{file}: NASTRAN result not found"),
    (lambda d: DATA / "beam_modes.dat", ["--grid", "11"], "{file}: not readable as a NASTRAN OP2 result"),
    (lambda d: static_op2(d / "static.op2"), ["--grid", "11"], "{file}: not a SOL 103 normal-modes result: it "
                                                               "holds static displacements and no eigenvectors"),
    (lambda d: modes_op2_without_vectors(d / "forces.op2"), ["--grid", "11"], "{file}: no eigenvectors in this "
                                                                              "result"),
    (lambda d: OP2_FILE, ["--grid", "11", "--modes", "3-12"], "{file}, option --modes: expected distinct mode "
                                                              "numbers of this result (1-10)"),
    (lambda d: OP2_FILE, ["--grid", "11", "--modes", "1-2", "--names", "a"], "option --names: expected 2 distinct"),
    (lambda d: OP2_FILE, ["--grid", "11", "--axes=x,x,z"], "option --axes: the rotor axes must be three "
                                                           "orthonormal"),
    (lambda d: OP2_FILE, ["--grid", "11", "--length", "m"], "option --mass: the mass unit must be given"),
])
def test_bad_input_is_one_line_naming_the_file_and_the_option_with_exit_2(tmp_path, capsys, make, argv, expected):
    result = make(tmp_path)
    out = tmp_path / "never.toml"
    assert main(["airframe-from-nastran", str(result), "--out", str(out), *argv]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1
    assert err.startswith("error: " + expected.format(file=result))
    assert not out.exists()


def test_a_usage_mistake_is_argparses_exit_2(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["airframe-from-nastran", str(OP2_FILE), "--grid", "11", "--out", "x.toml", "--length", "furlong"])
    assert stop.value.code == 2 and "--length" in capsys.readouterr().err


def test_without_pynastran_the_command_says_which_extra_to_install(monkeypatch, tmp_path, capsys):
    for name in ("pyNastran", "pyNastran.op2", "pyNastran.op2.op2", "cpylog"):
        monkeypatch.setitem(sys.modules, name, None)     # import of any of them now raises ImportError
    assert main(["airframe-from-nastran", str(OP2_FILE), "--grid", "11", "--out", str(tmp_path / "w.toml")]) == 1
    assert "pip install 'whirlpair[nastran]'" in capsys.readouterr().err


# --- helpers ------------------------------------------------------------------------------


def load_modes(path: Path):
    from cases.airframe_table import read_modes

    return read_modes(path)


def shape_of(mode) -> list[float]:
    return [mode.x_in, mode.y_in, mode.z_in, mode.theta_x_rad, mode.theta_y_rad, mode.theta_z_rad]
