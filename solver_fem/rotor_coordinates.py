"""The explicit independent coordinates of the rotor model: which they are, their rows S, the basis T.

z = [airframe (pylon pitch = shaft rotation about Y, or the modal coordinates), gamma_y, gamma_z (gimbal tilt
relative to the shaft in shaft axes, or in hub axes with the shaft held), blade 0 coordinates, blade 1, ...].
Each blade coordinate is a motion of one of its nodes relative to the hub (the hub's rigid motion taken out),
in hub axes, along that blade's own directions, the same list on every blade so the MBC applies:

    translations: axial (e_r), flap (-e_x), lag (-e_t);  rotations: pitch (-s e_r), flap (s e_t), lag (-s e_x)

(e_r, e_t, e_x the blade's own axes, coned by the precone: rotor_layout; with no precone e_x = e_X.)

- rigid single load path: the body's pitch (none with feathering locked);
- rigid dual load path: the body's pitch, flap and lag rotations and flap and lag translations (its axial
  translation follows from the outer bearing's axial constraint);
- elastic: all six of every yoke node (the root is the hub node), of every cuff node but the axial
  translation of the cuff tip (the outer bearing's axial constraint), and of every blade node (the root is
  the cuff tip).
With S these rows and G the constraint Jacobian, the increment p of all DOFs is p = T z, [G; S] T = [0; I].
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

import solver_fem.fe as fe
from solver_fem.fe.rotations import skew
from solver_fem.rotor_layout import BladeNodes, blade_axial

TRANSLATION, ROTATION = "translation", "rotation"
AXIS_NAMES = {TRANSLATION: ("axial", "flap", "lag"), ROTATION: ("pitch", "flap_rotation", "lag_rotation")}


def blade_axes(kind: str, span, lead, rotation: int) -> np.ndarray:
    """The three directions (rows, hub axes) of a blade's translation or rotation coordinates."""
    axial = blade_axial(span, lead, rotation)
    if kind == TRANSLATION:
        return np.stack([span, -axial, -lead])
    return np.stack([-rotation * span, rotation * lead, -rotation * axial])


class CoordinateOrder:
    """The order of a rotor model's coordinates: the airframe's (airframe_names), the gimbal's two tilts, then
    blade k's dofs_per_blade for k = 0 .. blade_count - 1. Shared by FeRotor and the minimal-coordinate test
    oracle (tests/solver_fem/rotor), which define those three attributes."""

    @property
    def n_airframe(self) -> int:
        return len(self.airframe_names)

    @property
    def n_coordinates(self) -> int:
        return self.n_airframe + 2 + self.blade_count * self.dofs_per_blade


@dataclass(frozen=True)
class BladeCoordinateLayout:
    """Per blade: the node, kind and axis index (into blade_axes) of each coordinate, in order."""

    nodes: np.ndarray        # (N, n) node ids
    kinds: tuple             # (n,) TRANSLATION or ROTATION
    axes: np.ndarray         # (n,) 0, 1 or 2
    names: tuple             # (n,) for reading

    @property
    def per_blade(self) -> int:
        return len(self.kinds)

    @property
    def translation(self) -> np.ndarray:
        return np.array([k == TRANSLATION for k in self.kinds], dtype=bool)

    def directions(self, spans, leads, rotation: int) -> np.ndarray:
        """(N, n, 3): each blade coordinate's direction in hub axes."""
        table = np.stack([np.stack([blade_axes(kind, spans[k], leads[k], rotation) for kind in (TRANSLATION, ROTATION)])
                          for k in range(spans.shape[0])])                      # (N, kind, axis, 3)
        return table[:, np.where(self.translation, 0, 1), self.axes]

    @classmethod
    def of(cls, blades: tuple[BladeNodes, ...], load_path: str, feathering_locked: bool) -> BladeCoordinateLayout:
        rows = [_blade_coordinates(b, load_path, feathering_locked) for b in blades]
        nodes = np.array([[node for node, _, _, _ in r] for r in rows], dtype=int).reshape(len(blades), -1)
        first = rows[0]
        return cls(nodes, tuple(k for _, k, _, _ in first), np.array([a for _, _, a, _ in first], dtype=int),
                   tuple(n for _, _, _, n in first))


def _blade_coordinates(blade: BladeNodes, load_path: str, feathering_locked: bool):
    """[(node, kind, axis, name)] of one blade."""
    def node_coordinates(node, role, skip=()):
        out = []
        for kind in (TRANSLATION, ROTATION):
            for axis, name in enumerate(AXIS_NAMES[kind]):
                if (kind, axis) not in skip:
                    out.append((int(node), kind, axis, f"{role}_{name}"))
        return out

    if not blade.elastic:
        if load_path == "single":
            return [] if feathering_locked else [(blade.body, ROTATION, 0, "pitch")]
        return [(blade.body, ROTATION, 0, "pitch"), (blade.body, ROTATION, 1, "flap_rotation"),
                (blade.body, ROTATION, 2, "lag_rotation"), (blade.body, TRANSLATION, 1, "flap_translation"),
                (blade.body, TRANSLATION, 2, "lag_translation")]
    out = []
    for j, node in enumerate(blade.yoke, start=1):
        out += node_coordinates(node, f"yoke{j}")
    for j, node in enumerate(blade.cuff):
        skip = ((TRANSLATION, 0),) if j == blade.cuff.size - 1 else ()
        out += node_coordinates(node, f"cuff{j}", skip)
    for j, node in enumerate(blade.blade, start=1):
        out += node_coordinates(node, f"blade{j}")
    return out


def lead_rows(rotor, state: fe.State, gimbal_in_hub_axes: bool = False) -> np.ndarray:
    """The airframe and gimbal rows of S, (n_airframe + 2, n_dofs): the only ones that change with time."""
    m = rotor.model
    nodes = rotor.nodes
    rows = np.zeros((rotor.n_airframe + 2, m.n_dofs))
    i = 0
    if not rotor.airframe_held:
        if rotor.airframe.kind == "rigid_pylon":
            rows[i, m.node_dofs(nodes.shaft)[4]] = 1.0
            i += 1
        elif rotor.airframe.kind == "modal":
            for scalar in rotor.airframe.modal_scalars:
                rows[i, m.scalar_dofs(scalar)] = 1.0
                i += 1
    hub_dofs, shaft_dofs = m.node_dofs(nodes.hub), m.node_dofs(nodes.shaft)
    if gimbal_in_hub_axes:
        rows[i : i + 2, hub_dofs[3:]] = np.eye(3)[1:]
    else:
        # the shaft's non-rotating orientation: its node's own in the inertial frame; a held shaft in
        # the hub frame spins with it, so its frame's turn is taken out again
        shaft_frame = m.frames[m.node_frames[nodes.shaft]].orientation(state.time_s)
        shaft_t = (shaft_frame @ state.rotations[nodes.shaft] @ shaft_frame.T).T
        rows[i : i + 2, hub_dofs[3:]] = (shaft_t @ rotor.frame_orientation(state.time_s))[1:]
        rows[i : i + 2, shaft_dofs[3:]] = -(shaft_t @ shaft_frame)[1:]
    return rows


def coordinate_rows(rotor, state: fe.State, gimbal_in_hub_axes: bool = False) -> np.ndarray:
    """S (n_coordinates, n_dofs): the independent coordinates z = S p of a configuration increment p.

    p are fe's increments (translations, spatial rotation increments, in each node's frame). With
    gimbal_in_hub_axes the gimbal rows give the tilt in the rotating hub axes (shaft held), used for the
    in-vacuo rotating modes; otherwise gamma relative to the shaft in shaft axes.
    """
    m = rotor.model
    nodes = rotor.nodes
    rows = np.zeros((rotor.n_coordinates, m.n_dofs))
    i = rotor.n_airframe + 2
    rows[:i] = lead_rows(rotor, state, gimbal_in_hub_axes)
    hub_dofs = m.node_dofs(nodes.hub)
    layout = rotor.coordinates
    if layout.per_blade == 0:
        return rows
    # every blade's coordinates at once: rows (blade, coordinate), node DOFs minus the hub's rigid motion
    axes = layout.directions(rotor.spans, rotor.leads, rotor.rotation) @ state.rotations[nodes.hub].T   # (N, n, 3)
    blade_rows = rows[i:].reshape(rotor.blade_count, layout.per_blade, m.n_dofs)
    node_dofs = m.node_dofs(layout.nodes)                                                  # (N, n, 6)
    t = layout.translation
    k = np.arange(rotor.blade_count)[:, None, None]
    c = np.arange(layout.per_blade)[None, :, None]
    arms = state.positions[layout.nodes] - state.positions[nodes.hub]
    hub_turn = np.einsum("kni,knij->knj", axes, skew(arms))
    blade_rows[k, c, np.where(t[None, :, None], node_dofs[..., :3], node_dofs[..., 3:])] += axes
    blade_rows[k, c, np.where(t[None, :, None], hub_dofs[:3], hub_dofs[3:])] -= axes
    blade_rows[k, np.flatnonzero(t)[None, :, None], hub_dofs[3:]] += hub_turn[:, t]
    return rows


class ConstraintSystem:
    """[G; S] over the free DOFs at a state, factorized: T = [G; S]^-1 [0; I] and solves with the same matrix.

    Rows in order: the constraints (the driven shaft joints' first), then the coordinates (airframe, gimbal,
    blades). `at` makes the system of a state that differs only in time from this one's: only the driven
    joints' rows of G and the gimbal rows of S change then, the rest is kept."""

    def __init__(self, rotor, state: fe.State, constraint_jacobian=None, gimbal_in_hub_axes: bool = False,
                 factorize: bool = True, _parts=None):
        m = rotor.model
        self.rotor, self.gimbal_in_hub_axes = rotor, gimbal_in_hub_axes
        self.free = m.free_dofs
        self.n_dofs = m.n_dofs
        if _parts is None:
            if constraint_jacobian is None:
                constraint_jacobian = fe.evaluate(m, state, tangents=False).constraint_jacobian
            g = sp.csr_matrix(constraint_jacobian)[:, self.free]
            s = coordinate_rows(rotor, state, gimbal_in_hub_axes)[:, self.free]
            lead = rotor.n_airframe + 2
            _parts = (g, sp.csr_matrix(s[:lead]), sp.csr_matrix(s[lead:]))
        self._parts = _parts
        g, s_lead, s_blades = _parts
        if g.shape[0] + s_lead.shape[0] + s_blades.shape[0] != self.free.size:
            raise ValueError(f"{g.shape[0]} constraints + {s_lead.shape[0] + s_blades.shape[0]} coordinates != "
                             f"{self.free.size} free DOFs")
        self.n_constraints = g.shape[0]
        # stacked as CSR (scipy joins CSR blocks directly; a CSC result goes through COO, 4x slower), then CSC
        self.matrix = sp.vstack([g, s_lead, s_blades], format="csr").tocsc()
        self._lu = spla.splu(self.matrix) if factorize else None

    def at(self, state: fe.State, drive_rows, factorize: bool = True) -> ConstraintSystem:
        """The system at a state that differs from this one's only in time; drive_rows: the driven joints'
        rows of G there (sparse, over all DOFs)."""
        g, _, s_blades = self._parts
        n_drive = drive_rows.shape[0]
        g = sp.vstack([sp.csr_matrix(drive_rows)[:, self.free], g[n_drive:]], format="csr")
        s_lead = sp.csr_matrix(lead_rows(self.rotor, state, self.gimbal_in_hub_axes)[:, self.free])
        return ConstraintSystem(self.rotor, state, factorize=factorize, gimbal_in_hub_axes=self.gimbal_in_hub_axes,
                                _parts=(g, s_lead, s_blades))

    def solve(self, rhs) -> np.ndarray:
        """x over all DOFs (zero on the fixed ones) with [G; S] x_free = rhs (rows: constraints, coordinates)."""
        out = np.zeros((self.n_dofs,) + rhs.shape[1:])
        out[self.free] = self._lu.solve(rhs)
        return out

    def basis(self, columns=None) -> np.ndarray:
        """T (n_dofs, n_coordinates), or only the given columns of it."""
        n_coordinates = self.matrix.shape[0] - self.n_constraints
        columns = np.arange(n_coordinates) if columns is None else np.asarray(columns)
        rhs = np.zeros((self.free.size, columns.size))
        rhs[self.n_constraints + columns, np.arange(columns.size)] = 1.0
        return self.solve(rhs)


def independent_basis(rotor, state: fe.State, constraint_jacobian=None, gimbal_in_hub_axes: bool = False,
                      columns=None):
    """T (n_dofs, n_coordinates) with G T = 0 and S T = I: the increment p = T z of coordinates z (only the
    given columns of T, if columns are given)."""
    return ConstraintSystem(rotor, state, constraint_jacobian, gimbal_in_hub_axes).basis(columns)
