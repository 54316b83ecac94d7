"""The beam's closed-form strain Jacobian and inertia tangents against complex steps of what they differentiate.

A general state: a twisted beam in a frame that spins about a tilted axis through an offset origin, nodes moved
and turned far from the reference (0.3 rad), random rates and rate derivatives, centre-of-mass offsets and
section inertias. Both sides are exact to rounding, so they must agree to rounding: measured 1.8e-15 of the
largest entry for B and 1e-15 for the inertia tangents; 1e-12 leaves room for other BLAS orderings and would
still catch any missing or wrong term (each is O(1) of the largest entry somewhere).
"""

import numpy as np

from solver_fem.fe.assembly import _element_steps, _term_in_frame
from solver_fem.fe.beam import BeamElements, BeamSection, beam_nodes, element_connectivity
from solver_fem.fe.differentiation import batched_jacobian, configuration_jacobian
from solver_fem.fe.kinematics import FrameBlock
from solver_fem.fe.model import Model
from solver_fem.fe.rotations import exp_map

RELATIVE_TOLERANCE = 1e-12


def _moved_beam():
    rng = np.random.default_rng(3)
    model = Model()
    frame = model.add_frame([3.0, -1.0, 7.0], origin=[0.2, 0.1, 0.0],
                            orientation_at_t0=exp_map(np.array([0.3, 0.2, 0.1])))
    nodes = beam_nodes(model, [0, 0, 0], [3, 0.5, 0.2], 4, twist_rad=lambda f: 0.7 * f, frame=frame)
    section = BeamSection(1e3, 2.0, 3.0, 4.0, 1.3, flap_inertia_per_length=0.1, chord_inertia_per_length=0.3,
                          center_of_mass_offset_chord=0.05, center_of_mass_offset_flap=-0.02)
    beam = model.add(BeamElements(model, element_connectivity(nodes), section))
    state = model.initial_state(0.37)
    state.positions += 0.05 * rng.standard_normal(state.positions.shape)
    state.rotations = exp_map(0.3 * rng.standard_normal((model.n_nodes, 3))) @ state.rotations
    state.velocities = rng.standard_normal(state.velocities.shape)
    state.accelerations = rng.standard_normal(state.accelerations.shape)
    return model, beam, state


def test_closed_form_strain_jacobian_equals_the_complex_step_of_the_strain():
    model, beam, state = _moved_beam()
    elements = np.arange(beam.node_ids.shape[0])
    kinematics = FrameBlock.gather(model, state, beam).to_inertial(elements, with_rates=False)
    args = (kinematics.positions, kinematics.rotations, elements, 0.0)
    complex_step = configuration_jacobian(beam._strain, *args)
    closed_form = beam._strain_jacobian(*args)
    assert np.abs(closed_form - complex_step).max() <= RELATIVE_TOLERANCE * np.abs(complex_step).max()



def test_transposed_strain_jacobian_product_equals_b_transpose_times_the_stress():
    """The residual's B^T sigma, taken term by term without forming B, against the formed B (the same terms,
    summed in another order: rounding only), for a stress with every component present."""
    model, beam, state = _moved_beam()
    elements = np.arange(beam.node_ids.shape[0])
    kinematics = FrameBlock.gather(model, state, beam).to_inertial(elements, with_rates=False)
    args = (kinematics.positions, kinematics.rotations, elements, 0.0)
    strain, b = beam._strain_and_jacobian(*args)
    strain_too, transposed = beam._strain_and_transposed_jacobian(*args)
    stress = np.random.default_rng(8).standard_normal(strain.shape)
    expected = np.einsum("bsi,bs->bi", b, stress)
    assert np.array_equal(strain_too, strain)
    assert np.abs(transposed(stress) - expected).max() <= RELATIVE_TOLERANCE * np.abs(expected).max()
    # the element's force goes this way
    assert beam._elastic.strain_and_transposed_jacobian is not None


def test_geometric_stiffness_by_complex_step_of_the_transposed_product_equals_that_of_the_formed_b():
    """The elastic tangent's geometric part, a complex step of B^T sigma, taken through the transposed product
    or through the formed B: the same derivative, to rounding."""
    model, beam, state = _moved_beam()
    elements = np.arange(beam.node_ids.shape[0])
    kinematics = FrameBlock.gather(model, state, beam).to_inertial(elements, with_rates=False)
    elastic = beam._elastic
    through_product = elastic.tangent(kinematics, elements)
    transposed, elastic.strain_and_transposed_jacobian = elastic.strain_and_transposed_jacobian, None
    try:
        through_b = elastic.tangent(kinematics, elements)
    finally:
        elastic.strain_and_transposed_jacobian = transposed
    assert np.abs(through_product - through_b).max() <= RELATIVE_TOLERANCE * np.abs(through_b).max()

def test_closed_form_inertia_tangents_equal_complex_steps_of_the_inertial_forces():
    model, beam, state = _moved_beam()
    block = FrameBlock.gather(model, state, beam)
    elements = np.arange(beam.node_ids.shape[0])
    term = beam.terms[1]
    exact = term.frame_tangents(block.to_inertial(elements, with_rates=True), elements)
    evaluate_term = _term_in_frame(block, term)
    for k, kind in enumerate(("stiffness", "damping", "mass")):
        def perturbed(delta, element_index, k=k):
            arguments = [None, None, None]
            arguments[k] = delta
            return evaluate_term(*arguments, element_index)

        numerical = batched_jacobian(perturbed, elements.size, 18, _element_steps(model, beam), True)
        assert np.abs(exact[kind] - numerical).max() <= RELATIVE_TOLERANCE * np.abs(numerical).max(), kind


def test_closed_form_connector_and_spring_jacobians_equal_complex_steps_of_their_strains():
    from solver_fem.fe.axial_spring import AxialSprings
    from solver_fem.fe.connectors import Connectors

    rng = np.random.default_rng(2)
    model = Model()
    model.add_nodes(rng.standard_normal((4, 3)), exp_map(rng.standard_normal((4, 3))))
    groups = [Connectors(model, [[0, 1], [2, 3]], [np.inf, 1, 2, 3, np.inf, 4], axes=exp_map(rng.standard_normal(3)),
                         offset_a=rng.standard_normal((2, 3)), offset_b=rng.standard_normal((2, 3)),
                         drive_rate_rad_per_s=rate) for rate in (0.0, 2.3)]
    groups.append(AxialSprings(model, [[0, 1], [2, 3]], 3.0, offset_a=rng.standard_normal((2, 3)),
                               offset_b=rng.standard_normal((2, 3))))
    for group in groups:
        positions = model.reference_positions[group.node_ids] + 0.1 * rng.standard_normal((2, 2, 3))
        rotations = exp_map(0.4 * rng.standard_normal((2, 2, 3))) @ model.reference_rotations[group.node_ids]
        args = (positions, rotations, np.arange(2), 0.77)
        energy = group._elastic
        complex_step = configuration_jacobian(energy.strain, *args)
        closed_form = energy.closed_form_jacobian(*args)
        assert np.abs(closed_form - complex_step).max() <= RELATIVE_TOLERANCE * np.abs(complex_step).max()
