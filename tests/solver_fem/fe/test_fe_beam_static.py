"""Static cantilever checks: small-load tip deflection and rotation, tip-moment circle, elastica."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from solver_fem.fe.loads import NodalLoads
from solver_fem.fe.rotations import log_map
from solver_fem.fe.static import solve_static


@pytest.mark.parametrize("n_elements", [1, 2, 4, 8])
def test_tip_load_deflection_and_rotation(cantilever, n_elements):
    # Beam theory (any strength-of-materials text): w = P L^3 / 3EI + P L / GA,
    # theta = P L^2 / 2EI. The quadratic element with reduced integration
    # reproduces the cubic deflection exactly at any mesh (no discretization
    # error), so the only error is the geometric nonlinearity, relative
    # (w/L)^2 ~ 1e-12 at this load: tolerance 1e-9.
    length, ei, ga, load = 2.0, 3.0, 5e4, 1e-6
    model, nodes = cantilever(n_elements, length, flap_bending_stiffness=ei, axial_stiffness=ga)
    model.add(NodalLoads([nodes[-1]], forces=[[0.0, 0.0, load]]))
    state = solve_static(model)
    deflection = load * length**3 / (3 * ei) + load * length / ga
    rotation = -load * length**2 / (2 * ei)  # tip turns about -y when it rises in +z
    assert state.positions[-1, 2] == pytest.approx(deflection, rel=1e-9)
    assert log_map(state.rotations[-1])[1] == pytest.approx(rotation, rel=1e-9)


def test_tip_moment_rolls_the_beam_into_a_full_circle(cantilever):
    # M = 2 pi EI / L bends the beam into a circle of radius L / 2 pi: the tip
    # returns to the root, turned by 2 pi (Simo and Vu-Quoc 1986, roll-up
    # test). Measured: the tip closes to 4e-16 L at any mesh, so 1e-9 L is
    # the Newton tolerance with margin; interior nodes sit off the circle by a
    # discretization error that must fall at the element's fourth-order rate.
    length, ei = 1.0, 1.0
    radius = length / (2.0 * np.pi)
    off_circle = []
    for n_elements in (4, 8):
        model, nodes = cantilever(n_elements, length, axial_stiffness=1e4, flap_bending_stiffness=ei)
        model.add(NodalLoads([nodes[-1]], moments=[[0.0, -2.0 * np.pi * ei / length, 0.0]]))
        state = solve_static(model, load_steps=2)  # half a turn per load step
        np.testing.assert_allclose(state.positions[-1], [0.0, 0.0, 0.0], atol=1e-9 * length)
        np.testing.assert_allclose(state.rotations[-1], np.eye(3), atol=1e-9)
        # The accumulated rotation (sum of small node-to-node relative
        # rotations) is 2 pi, not 0: the beam really went round once.
        relative = log_map(np.swapaxes(state.rotations[:-1], 1, 2) @ state.rotations[1:])
        assert -relative[:, 1].sum() == pytest.approx(2.0 * np.pi, rel=1e-10)
        distance = np.linalg.norm(state.positions - np.array([0.0, 0.0, radius]), axis=1)
        off_circle.append(np.abs(distance - radius).max())
    # Measured 8.1e-4 and 5.2e-5 of L (rate 3.96).
    assert off_circle[1] < 1e-4 * length
    assert np.log2(off_circle[0] / off_circle[1]) > 3.5


def _elastica(load_parameter):
    """Inextensible elastica under a dead tip load normal to the beam, by shooting.

    theta'' = -alpha cos(theta), theta(0) = 0, theta'(1) = 0 (s / L, alpha =
    P L^2 / EI): returns (horizontal shortening, vertical deflection, tip
    angle) over L, to ~1e-10.
    """
    def rhs(s, y):
        return [y[1], -load_parameter * np.cos(y[0]), np.cos(y[0]), np.sin(y[0])]

    def tip_curvature(root_curvature):
        return solve_ivp(rhs, [0, 1], [0, root_curvature, 0, 0], rtol=1e-12, atol=1e-12).y[1, -1]

    root = brentq(tip_curvature, 0.0, load_parameter * (1 + 1e-9))
    theta, _, x, z = solve_ivp(rhs, [0, 1], [0, root, 0, 0], rtol=1e-12, atol=1e-12).y[:, -1]
    return 1.0 - x, z, theta


# Bisshopp and Drucker (1945), "Large deflection of cantilever beams",
# Quart. Appl. Math. 3, 272-275: closed form in elliptic integrals; the
# five-digit values below (horizontal shortening / L, vertical deflection / L,
# tip rotation in rad, for P L^2 / EI = alpha) are its solution as tabulated
# by Mattiasson (1981), Int. J. Numer. Meth. Engng 17, 145-153, Table 1.
PUBLISHED_ELASTICA = {1: (0.05643, 0.30172, 0.46135), 2: (0.16064, 0.49346, 0.78175),
                      5: (0.38763, 0.71379, 1.21537)}


@pytest.mark.parametrize("alpha", sorted(PUBLISHED_ELASTICA))
def test_published_elastica_values_are_the_elastica(alpha):
    # The shooting solution used below as the exact reference agrees with the
    # published five-digit values to their rounding (half a unit: 5e-6).
    np.testing.assert_allclose(_elastica(alpha), PUBLISHED_ELASTICA[alpha], atol=5e-6)


@pytest.mark.parametrize("alpha", [1, 2, 5, 10])
def test_large_tip_load_matches_elastica(cantilever, alpha):
    # 8 quadratic elements; EA = GA = 1e6 EI / L^2 adds extensibility of
    # relative order alpha / 1e6. Measured errors at 8 elements: at most
    # 1.7e-5 L (displacements) and 1.7e-5 rad (angle), at alpha = 10; they
    # fall with the mesh (4 elements: 2.4e-4 L there). Bound 1e-4.
    model, nodes = cantilever(8, 1.0, axial_stiffness=1e6)
    model.add(NodalLoads([nodes[-1]], forces=[[0.0, 0.0, float(alpha)]]))
    state = solve_static(model)  # one load step: the rotation trust region suffices
    shortening, deflection, angle = _elastica(alpha)
    tip = state.positions[-1]
    assert 1.0 - tip[0] == pytest.approx(shortening, abs=1e-4)
    assert tip[2] == pytest.approx(deflection, abs=1e-4)
    assert -log_map(state.rotations[-1])[1] == pytest.approx(angle, abs=1e-4)


def test_follower_tip_moment_bends_like_the_dead_one_in_the_plane(cantilever):
    # A tip moment about the tip triad's own y axis stays normal to the plane
    # of bending, so as a follower it bends the beam exactly as the dead
    # moment does: half the roll-up, a half circle whose tip sits at 2 L / pi
    # above the root, turned by pi. Follower and dead loads give the same
    # state to the Newton tolerance (1e-9); against the exact half circle
    # the 4-element tip is off by the discretization error (measured
    # 5.7e-5 L; only the full circle closes exactly, by symmetry): bound 1e-4 L.
    length, ei = 1.0, 1.0
    tips = []
    for follower in (True, False):
        model, nodes = cantilever(4, length, axial_stiffness=1e4, flap_bending_stiffness=ei)
        model.add(NodalLoads([nodes[-1]], moments=[[0.0, -np.pi * ei / length, 0.0]], follower=follower))
        state = solve_static(model)
        tips.append(state.positions[-1])
        np.testing.assert_allclose(state.positions[-1], [0.0, 0.0, 2.0 * length / np.pi], atol=1e-4 * length)
        relative = log_map(np.swapaxes(state.rotations[:-1], 1, 2) @ state.rotations[1:])
        assert -relative[:, 1].sum() == pytest.approx(np.pi, rel=1e-10)
    np.testing.assert_allclose(tips[0], tips[1], atol=1e-9 * length)


def test_section_resultants_of_a_tip_loaded_cantilever(cantilever):
    # Statics: a tip load P along z gives flap shear P and flap moment
    # -P (L - s) about the chord axis y at every section (sign: the section
    # moment that bends the tip up is negative about y), no other resultant.
    # Exact for the element (linear moment): the moment to 1e-9 relative;
    # the shear is GA times a strain of P/GA ~ 1e-12 formed from unit-size
    # terms, so rounding limits it (measured 2.6e-8): 1e-6.
    length, load = 2.0, 1e-5
    model, nodes = cantilever(3, length)
    model.add(NodalLoads([nodes[-1]], forces=[[0.0, 0.0, load]]))
    state = solve_static(model)
    beam = model.groups[0]
    resultants = beam.section_resultants(model, state)
    arc = beam.stiffness_point_positions() + (np.arange(3) * length / 3)[:, None]
    np.testing.assert_allclose(resultants[..., 2], load, rtol=1e-6)
    np.testing.assert_allclose(resultants[..., 4], -load * (length - arc), rtol=1e-9)
    # The axial force is EA (1e7) times an extension formed from unit-size
    # terms: a few ulps give 1e-8 (measured 1.1e-8), bound 1e-7; the rest
    # vanish by symmetry to rounding.
    assert np.abs(resultants[..., 0]).max() < 1e-7
    assert np.abs(resultants[..., [1, 3, 5]]).max() < 1e-6 * load


def test_point_loads_along_elements(cantilever):
    # BeamPointLoads distributes a load at xi with the shape functions. At an
    # element end it is a nodal load, so it must reproduce NodalLoads exactly
    # (dead and follower; follower at 0.3 L deflection so the triads turn).
    # Inside an element it approximates a point load there: the tip
    # deflection P a^2 (3 L - a) / 6 EI (a = 0.37 L) is approached as the
    # mesh is refined (the kink of the exact deflection under the load is
    # inside an element; measured 1.6e-2 at 2 elements, 2.0e-5 at 16).
    from solver_fem.fe.beam import BeamPointLoads

    for follower, load in ((False, 1e-6), (True, 0.6)):
        tips = []
        for use_point_load in (True, False):
            model, nodes = cantilever(3, 1.0, axial_stiffness=1e6)
            beam = model.groups[0]
            if use_point_load:
                model.add(BeamPointLoads(beam, [2], [1.0], forces=[[0.0, 0.0, load]], follower=follower))
            else:
                model.add(NodalLoads([nodes[-1]], forces=[[0.0, 0.0, load]], follower=follower))
            tips.append(solve_static(model).positions[-1])
        np.testing.assert_allclose(tips[0], tips[1], rtol=1e-12, atol=1e-15)

    a, load = 0.37, 1e-6
    exact = load * a**2 * (3.0 - a) / 6.0
    errors = []
    for n_elements in (2, 16):
        model, _ = cantilever(n_elements, 1.0)
        element = int(a * n_elements)
        model.add(BeamPointLoads(model.groups[0], [element], [2.0 * (a * n_elements - element) - 1.0],
                                 forces=[[0.0, 0.0, load]]))
        errors.append(abs(solve_static(model).positions[-1, 2] / exact - 1.0))
    assert errors[1] < 5e-5 and errors[0] / errors[1] > 100.0


def test_tapered_cantilever_with_stiffness_given_at_the_stiffness_points():
    # A flexure whose EI falls linearly from EI_0 at the root to EI_1 at the tip (the Table 4 yoke), given to
    # the element at its stiffness points. Tip load P: w = P int_0^L (L - s)^2 / EI(s) ds (unit-load method,
    # shear made negligible with a large GA), computed here by adaptive quadrature. The 2-point sampling of
    # EI is a discretization error; measured 1.7e-3, 2.5e-4, 2.5e-5 at 2, 4, 8 elements (rate 2.7, 3.3,
    # then 3.7 and 3.8 at 16 and 32: fourth order approached), so 5e-5 at 8 elements and a rate above 3
    # from 4 to 8 are tested (a stiffness read at the element's centre instead gives second order).
    from scipy.integrate import quad

    from solver_fem.fe.beam import (
        BeamElements,
        BeamSection,
        beam_nodes,
        element_connectivity,
        stiffness_point_fractions,
    )
    from solver_fem.fe.model import Model

    length, root, tip, load = 7.5, 36000.0, 5040.0, 1e-3

    def stiffness(s):
        return root + (tip - root) * s / length

    exact = load * quad(lambda s: (length - s) ** 2 / stiffness(s), 0.0, length, epsabs=0, epsrel=1e-13)[0]
    errors = []
    for n_elements in (2, 4, 8):
        model = Model()
        nodes = beam_nodes(model, [0.0, 0.0, 0.0], [length, 0.0, 0.0], n_elements)
        starts = np.arange(n_elements) * length / n_elements
        stations = starts[:, None] + stiffness_point_fractions()[None, :] * length / n_elements
        section = BeamSection(axial_stiffness=1e12, torsion_stiffness=1e6, flap_bending_stiffness=stiffness(stations),
                              chord_bending_stiffness=1e6, mass_per_length=1.0)
        model.add(BeamElements(model, element_connectivity(nodes), section))
        model.fix(nodes[0])
        model.add(NodalLoads([nodes[-1]], forces=[[0.0, 0.0, load]]))
        errors.append(abs(solve_static(model).positions[-1, 2] / exact - 1.0))
    assert errors[-1] < 5e-5
    assert np.log2(errors[1] / errors[2]) > 3.0


def test_section_triads_at_nodes_turn_the_sections():
    # Section triads turned 90 deg about the span at every element node (the nodes' own triads unchanged)
    # exchange the roles of the flap and chord stiffnesses: a tip load along z then bends the beam as the
    # untouched beam with the two stiffnesses exchanged does (to the Newton tolerance; exact otherwise).
    from solver_fem.fe.beam import BeamElements, BeamSection, beam_nodes, element_connectivity
    from solver_fem.fe.model import Model
    from solver_fem.fe.rotations import rotation_about_axis

    def tip_deflection(flap, chord, turned):
        model = Model()
        nodes = beam_nodes(model, [0.0, 0.0, 0.0], [2.0, 0.0, 0.0], 2)
        connectivity = element_connectivity(nodes)
        triads = None
        if turned:
            quarter_turn = rotation_about_axis([1.0, 0, 0], np.pi / 2)
            triads = np.broadcast_to(model.reference_rotations[connectivity] @ quarter_turn, (2, 3, 3, 3))
        section = BeamSection(axial_stiffness=1e6, torsion_stiffness=1.0, flap_bending_stiffness=flap,
                              chord_bending_stiffness=chord, mass_per_length=1.0)
        model.add(BeamElements(model, connectivity, section, section_triads=triads))
        model.fix(nodes[0])
        model.add(NodalLoads([nodes[-1]], forces=[[0.0, 0.0, 1e-6]]))
        return solve_static(model).positions[-1]

    turned = tip_deflection(3.0, 7.0, True)
    exchanged = tip_deflection(7.0, 3.0, False)
    assert turned == pytest.approx(exchanged, rel=1e-9, abs=1e-15)
    assert turned[2] == pytest.approx(1e-6 * (8.0 / (3 * 7.0) + 2.0 / 1e6), rel=1e-9)   # PL^3/3EI + PL/GA, EI = 7
