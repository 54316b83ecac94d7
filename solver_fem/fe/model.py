"""The structural model: frames, nodes, scalar coordinates, element groups, fixed DOFs, state.

Degrees of freedom. Node i owns six global DOFs 6i .. 6i+5: three
translations and three rotations, both expressed in the node's *frame*
coordinates (see Frame). Rotational DOFs are spatial rotation increments
(the node's rotation is updated multiplicatively, R <- exp(skew(d)) R), never
additive angles, so rotations of any size are handled without singularity.
Scalar coordinates (modal coordinates of a super-element, say) follow all
node DOFs: scalar j is DOF 6 * n_nodes + j.

Velocities and accelerations are vectors over the same DOFs: for a node,
(dx/dt, omega) and (d2x/dt2, d omega/dt), all relative to and expressed in
the node's frame, omega being the spatial angular velocity (skew(omega) =
dR/dt R^T).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from solver_fem.fe.rotations import exp_map

if TYPE_CHECKING:
    from solver_fem.fe.protocols import ElementGroup

DOFS_PER_NODE = 6


@dataclass(frozen=True)
class Frame:
    """A reference frame in prescribed steady rotation about a fixed axis.

    Its orientation at time t is exp(t skew(angular_velocity_rad_per_s))
    @ orientation_at_t0, about origin (both in inertial coordinates). Node
    states are stored relative to their frame, so a rotor spinning at
    constant speed is at rest in its frame and centrifugal, Coriolis and
    gyroscopic terms come out of the elements' inertial forces exactly
    (elements work with the nodes' inertial kinematics). Giving each blade its
    own frame at its azimuth makes its DOFs that blade's rotating coordinates.
    """

    angular_velocity_rad_per_s: np.ndarray = field(default_factory=lambda: np.zeros(3))
    origin: np.ndarray = field(default_factory=lambda: np.zeros(3))
    orientation_at_t0: np.ndarray = field(default_factory=lambda: np.eye(3))

    def orientation(self, time_s):
        """Frame-to-inertial rotation matrix at time_s."""
        return exp_map(time_s * np.asarray(self.angular_velocity_rad_per_s)) @ self.orientation_at_t0


@dataclass
class State:
    """Configuration, rates and constraint multipliers of a model at one time.

    positions (n_nodes, 3) and rotations (n_nodes, 3, 3) are relative to each
    node's frame; velocities and accelerations are global DOF vectors (see the
    module docstring); multipliers are the Lagrange multipliers of all
    constraint equations, in the order of Model.constraint_rows.
    """

    time_s: float
    positions: np.ndarray
    rotations: np.ndarray
    scalars: np.ndarray
    velocities: np.ndarray
    accelerations: np.ndarray
    multipliers: np.ndarray

    def copy(self) -> State:
        return State(
            self.time_s,
            self.positions.copy(),
            self.rotations.copy(),
            self.scalars.copy(),
            self.velocities.copy(),
            self.accelerations.copy(),
            self.multipliers.copy(),
        )

    def displaced(self, increment: np.ndarray) -> State:
        """New state with configuration moved by a global DOF increment vector.

        Translations and scalars add; rotations compose on the left with the
        exponential of the rotational increment (a finite-rotation update).
        """
        n_nodes = self.positions.shape[0]
        node_part = increment[: DOFS_PER_NODE * n_nodes].reshape(n_nodes, DOFS_PER_NODE)
        moved = self.copy()
        moved.positions = self.positions + node_part[:, :3]
        moved.rotations = exp_map(node_part[:, 3:]) @ self.rotations
        moved.scalars = self.scalars + increment[DOFS_PER_NODE * n_nodes :]
        return moved


class Model:
    """Nodes in frames, scalar coordinates, element groups and fixed DOFs.

    Build a model by adding frames, nodes and scalars, then element groups
    (each created with the ids it connects), then fixing DOFs. Frame 0 is the
    inertial frame.
    """

    def __init__(self):
        self.frames = [Frame()]
        self._positions = []
        self._rotations = []
        self._node_frames = []
        self.n_scalars = 0
        self.groups = []
        self._fixed = set()
        self._arrays = {}  # reference arrays, rebuilt after nodes are added

    # ----- declaration -------------------------------------------------
    def add_frame(self, angular_velocity_rad_per_s, origin=(0.0, 0.0, 0.0), orientation_at_t0=None) -> int:
        """Add a steadily rotating frame; returns its id."""
        orientation = np.eye(3) if orientation_at_t0 is None else np.asarray(orientation_at_t0, float)
        self.frames.append(
            Frame(np.asarray(angular_velocity_rad_per_s, float), np.asarray(origin, float), orientation)
        )
        return len(self.frames) - 1

    def add_nodes(self, positions, rotations=None, frame: int = 0) -> np.ndarray:
        """Add nodes at frame-relative positions (n, 3) with triads (n, 3, 3); returns ids.

        A node's triad is its reference orientation: for a beam node, the
        section axes (x along the span, y along the chord, z normal to it),
        which is how built-in twist enters.
        """
        positions = np.atleast_2d(np.asarray(positions, float))
        if rotations is None:
            rotations = np.broadcast_to(np.eye(3), (positions.shape[0], 3, 3))
        rotations = np.asarray(rotations, float).reshape(-1, 3, 3)
        if frame >= len(self.frames):
            raise ValueError(f"frame {frame} does not exist (model has {len(self.frames)} frames)")
        if rotations.shape[0] != positions.shape[0]:
            raise ValueError(f"{positions.shape[0]} positions but {rotations.shape[0]} rotations")
        orthogonality = np.abs(np.swapaxes(rotations, 1, 2) @ rotations - np.eye(3)).max(initial=0.0)
        if orthogonality > 1e-9 or np.any(np.linalg.det(rotations) < 0.0):
            raise ValueError("node triads must be proper rotation matrices (orthonormal, determinant +1)")
        first = len(self._positions)
        self._arrays.clear()
        self._positions.extend(positions)
        self._rotations.extend(rotations)
        self._node_frames.extend([frame] * positions.shape[0])
        return np.arange(first, first + positions.shape[0])

    def add_scalars(self, count: int) -> np.ndarray:
        """Add scalar generalized coordinates (e.g. modal); returns their scalar ids."""
        first = self.n_scalars
        self.n_scalars += count
        return np.arange(first, first + count)

    def add(self, group: ElementGroup) -> ElementGroup:
        """Register an element group; returns it."""
        if group.node_ids.size and (group.node_ids.min() < 0 or group.node_ids.max() >= self.n_nodes):
            raise ValueError(f"{type(group).__name__} refers to nodes outside 0..{self.n_nodes - 1}")
        if group.scalar_ids.size and group.scalar_ids.max() >= self.n_scalars:
            raise ValueError(f"{type(group).__name__} refers to scalars outside 0..{self.n_scalars - 1}")
        self.groups.append(group)
        return group

    def fix(self, node_ids, components=range(DOFS_PER_NODE)):
        """Hold node DOF components (0-2 translation, 3-5 rotation) at their initial values."""
        for node in np.atleast_1d(node_ids):
            for component in components:
                self._fixed.add(DOFS_PER_NODE * int(node) + int(component))

    # ----- queries -----------------------------------------------------
    @property
    def n_nodes(self):
        return len(self._positions)

    @property
    def n_dofs(self):
        return DOFS_PER_NODE * self.n_nodes + self.n_scalars

    def _array(self, name, build):
        if name not in self._arrays:
            self._arrays[name] = build()
            self._arrays[name].flags.writeable = False
        return self._arrays[name]

    @property
    def node_frames(self):
        return self._array("frames", lambda: np.asarray(self._node_frames, dtype=int))

    @property
    def reference_positions(self):
        """Reference node positions (n_nodes, 3), frame-relative (read-only)."""
        return self._array("positions", lambda: np.asarray(self._positions, float).reshape(-1, 3))

    @property
    def reference_rotations(self):
        """Reference node triads (n_nodes, 3, 3), frame-relative (read-only)."""
        return self._array("rotations", lambda: np.asarray(self._rotations, float).reshape(-1, 3, 3))

    def group_cache(self, group, name, build):
        """build() (an array or a tuple of arrays, read-only), kept per group until nodes are added: the index
        arrays and difference steps every evaluation asks of every group."""
        key = (name, id(group))
        entry = self._arrays.get(key)
        if entry is None or entry[0] is not group:
            value = build()
            for array in value if isinstance(value, tuple) else (value,):
                array.flags.writeable = False
            entry = self._arrays[key] = (group, value)
        return entry[1]

    def frame_constants(self):
        """(angular velocities, orientations at t = 0, origins) of all frames, stacked (read-only)."""
        key = ("frames", len(self.frames))
        if key not in self._arrays:
            self._arrays[key] = tuple(np.stack([np.asarray(getattr(f, name), float) for f in self.frames])
                                      for name in ("angular_velocity_rad_per_s", "orientation_at_t0", "origin"))
            for array in self._arrays[key]:
                array.flags.writeable = False
        return self._arrays[key]

    def node_dofs(self, node_ids) -> np.ndarray:
        """Global DOF indices (n, 6) of nodes."""
        return DOFS_PER_NODE * np.asarray(node_ids)[..., None] + np.arange(DOFS_PER_NODE)

    def scalar_dofs(self, scalar_ids):
        """Global DOF indices of scalar coordinates."""
        return DOFS_PER_NODE * self.n_nodes + np.asarray(scalar_ids, dtype=int)

    @property
    def free_dofs(self):
        """Indices of the DOFs not fixed, ascending."""
        mask = np.ones(self.n_dofs, dtype=bool)
        mask[sorted(self._fixed)] = False
        return np.flatnonzero(mask)

    @property
    def constraint_rows(self):
        """(group, first_row, n_rows) for every group that carries constraint equations."""
        rows, first = [], 0
        for group in self.groups:
            count = getattr(group, "constraints_per_element", 0) * group.node_ids.shape[0]
            if count:
                rows.append((group, first, count))
                first += count
        return rows

    @property
    def n_constraints(self):
        return sum(count for _, _, count in self.constraint_rows)

    def initial_state(self, time_s: float = 0.0) -> State:
        """The reference configuration at rest, multipliers zero."""
        return State(
            time_s,
            self.reference_positions.copy(),
            self.reference_rotations.copy(),
            np.zeros(self.n_scalars),
            np.zeros(self.n_dofs),
            np.zeros(self.n_dofs),
            np.zeros(self.n_constraints),
        )
