"""The vehicle's equations of motion on track frames moving at speed V along the layout: one numba
right-hand side.

Frames: every rigid body has its own track frame, the one at its own distance s_b = s + x_b along
the layout (x forward along the track tangent, y to the left in the track plane, z up normal to it;
small angles roll φ, pitch χ, yaw ψ about x, y, z); its DOFs are measured in that frame. The frame
of body b, seen from the vehicle's reference frame at s (x = 0), is displaced laterally by
Y_b = x_b²·(2κ_0 + κ_b)/6, yawed by Ψ_b = x_b·(κ_0 + κ_b)/2 (exact for a curvature linear in s)
and rolled by ρ_b = −(φ_b − φ_0) (the track plane is rolled by −φ, φ the cant angle). A suspension
element sees its ends in the reference frame: the end on body b moves by u + (r × p) + (0, Y_b, 0)
with r = (ρ_b, 0, Ψ_b) the frame's rotation, and its force is turned back into b's frame
(F_b = F − r × F). The frames' own rates in transitions are neglected in the element velocities.

State layout (core.vehicle.compile): y = [q (n), v (n), strokes (n_internal)], followed, when the
track is flexible (core.sim.track_support), by the rail masses' displacements and rates (``rail_base``).
Each body's equation is m·q̈ = Q with a diagonal mass matrix (small angles; the gyroscopic terms
of the spinning wheelsets are the only velocity coupling): Q = weight and inertia of the curving
frame + suspension forces + wheel–rail forces. In body b's frame (curvature κ_b, cant angle φ_b)
the weight and the centripetal acceleration V²κ of the frame give, per unit mass, a lateral
−(V²κ·cos φ − g·sin φ) (the unbalanced lateral acceleration) and a vertical −(g·cos φ + V²κ·sin φ).
A point p of a node moves by u = q[t] + q[r] × p (linearised rotation); an element's force F
acts at its points, adding F to the translation rows and p × F to the rotation rows.

Wheelset spin: spin rate Ω = V/r_c about +y, angular momentum J_y·Ω along the rotated axle
(−ψ, 1, φ); with the frame's yaw rate Vκ, Euler's equations give J_x·φ̈ = M_x + J_y·Ω·(ψ̇ + Vκ)
and J_z·ψ̈ = M_z − J_y·Ω·φ̇.

Wheel–rail contact: core.sim.wheel_rail (the contact table of core.contact, Hertz normal
contact at up to two points per wheel, the creep law of the vehicle's ContactSetup).
"""

from __future__ import annotations

import math
from collections import namedtuple

import numpy as np
from numba import njit

from core.contact.creep import LAWS, law_params
from core.contact.geometry import ContactTable, build_contact_table
from core.damper.held import N_HELD, held_force, held_force_and_rate
from core.params.units import G0
from core.sim.track_support import TrackSupport, n_rail_states
from core.sim.wheel_rail import N_SIDE_COLUMNS, OUT_COLUMNS, rest_forces, side_table, static_sink, wheel_contact
from core.track.layout import RAIL_SPAN, layout_lookup
from core.vehicle.compile import CompiledVehicle

# The kernels here and in the modules they call (wheel–rail, creep, lookups, layout, the time loop)
# compile with error_model="numpy": a division by zero gives inf or NaN, which the time loop reports
# as "diverged", instead of Python's ZeroDivisionError check on every division of the hot path.


VehicleModel = namedtuple("VehicleModel", (
    "mass", "gravity", "node_t", "node_r",
    "spring_nodes", "spring_points", "spring_k", "spring_c", "spring_f0",
    "damper_nodes", "damper_points", "damper_axis", "damper_law", "damper_state",
    "bushing_nodes", "bushing_points", "bushing_k", "bushing_c", "bushing_f0",
    "stop_nodes", "stop_points", "stop_axis", "stop_gap", "stop_table", "stop_count",
    "arb_nodes", "arb_k", "arb_c",
    "slot_nodes", "slot_points", "slot_axis", "slot_law", "slot_state", "slot_kind",
    "wheelset_dof", "wheelset_spin_inertia", "node_body", "body_x"))
"""The compiled vehicle as the kernels read it (the arrays of CompiledVehicle, node_body the rigid body
of each node); constant during a run."""

RunInputs = namedtuple("RunInputs", ("speed", "slot_command", "track", "contact", "work", "slot_held"))
"""What ``rhs`` reads besides the vehicle (``run_inputs``): the run's constants (speed V0 [m/s], track,
contact) and its changing data: slot_command (n_slots,) the command held at each slot (a force for a
"force" slot), slot_held (n_slots, N_HELD) an MR slot's coefficients at its held current
(core.damper.held.held_coefficients), both written by the controller between steps; work the
right-hand side's scratch and outputs."""


def model_arrays(m: CompiledVehicle) -> VehicleModel:
    """The compiled model as the named tuple ``rhs`` reads."""
    node_body = (m.node_t[:, 0] // 6).astype(np.int64)
    return VehicleModel(m.mass, m.gravity, m.node_t, m.node_r,
            m.spring_nodes, m.spring_points, m.spring_k, m.spring_c, m.spring_f0,
            m.damper_nodes, m.damper_points, m.damper_axis, m.damper_law, m.damper_state,
            m.bushing_nodes, m.bushing_points, m.bushing_k, m.bushing_c, m.bushing_f0,
            m.stop_nodes, m.stop_points, m.stop_axis, m.stop_gap, m.stop_table, m.stop_count,
            m.arb_nodes, m.arb_k, m.arb_c,
            m.slot_nodes, m.slot_points, m.slot_axis, m.slot_law, m.slot_state, m.slot_kind,
            m.wheelset_dof, m.wheelset_spin_inertia, node_body, m.body_x)


ELEMENT_KINDS = ("SpringDamper", "SeriesDamper", "Bushing", "BumpStop", "AntiRollBar", "LateralDamperSlot")
"""The order of the element kinds in the element-force work array."""


def element_order(m: CompiledVehicle) -> tuple[str, ...]:
    """Names of the elements in the rows of the element-force array (kinds in ELEMENT_KINDS order)."""
    return tuple(name for kind in ELEMENT_KINDS for name in m.element_names[kind])


def contact_inputs(m: CompiledVehicle, setup, speed: float, table: ContactTable | None = None,
                   support: TrackSupport | None = None) -> tuple:
    """The contact member of ``run_inputs``: (sides, scalars, sink, law params, rails).

    scalars = [y0, dy, z_t(0), 1/r_c (the spin Ω per unit speed), G, ν, μ, law number];
    sink (n_wheelsets, 2) [m]; rails = (support, rest): support = ``TrackSupport.as_array()`` plus
    the index of the first rail state (``rail_base``), rest (n_wheelsets, 2, 2) the rail masses'
    static deflections [z_r0, y_r0] [m] (core.sim.track_support; zeros for rigid rails).
    ``table``: a prebuilt ContactTable of ``setup`` (built here if None); ``support``: the track's
    support (None: rigid rails).
    """
    table = build_contact_table(setup) if table is None else table
    sides = side_table(table)
    i0 = int(round(-table.y0 / table.dy))
    r_c = 0.5 * (sides[i0, 0, 2] + sides[i0, 1, 2])
    law = LAWS[setup.creep_law]
    settings = setup.polach if setup.creep_law == "polach" else setup.fastsim
    params = law_params(setup.creep_law, settings if law.settings is not None else None).copy()
    scalars = np.array([table.y0, table.dy, sides[i0, 0, 0], 1.0 / r_c, setup.shear_modulus, setup.poisson,
                        setup.friction, float(law.number)])
    sink = static_sink(sides, table.y0, table.dy, m.wheel_load, 1.0 / r_c, law.number, params, scalars[4],
                       scalars[6])
    support = TrackSupport.rigid() if support is None else support
    rest = np.zeros(sink.shape + (2,))
    if support.enabled:
        forces = rest_forces(sides, table.y0, table.dy, sink, 1.0 / r_c, law.number, params, scalars[4], scalars[6])
        rest[..., 0] = -forces[..., 0] / support.vertical_stiffness
        rest[..., 1] = -forces[..., 1] / support.lateral_stiffness
    rails = (np.append(support.as_array(), float(rail_base(m))), rest)
    return sides, scalars, sink, params, rails


def rail_base(m: CompiledVehicle) -> int:
    """Index of the first rail state in the state vector: after q, v and the internal states.

    Rail states (core.sim.track_support, when the support is enabled): for wheel i = 2·w + j
    (wheelset w, side j: 0 left, 1 right) its z_r at rail_base + 2i and y_r at rail_base + 2i + 1,
    their rates at rail_base + 4·n_wheelsets + 2i (+ 1).
    """
    return 2 * m.n_dof + m.n_internal


def state_size(m: CompiledVehicle, support: TrackSupport | None) -> int:
    """Length of the state vector: the vehicle's 2·n_dof + n_internal plus the rail states."""
    return m.n_state + n_rail_states(support, m.wheelset_dof.size)


def run_inputs(m: CompiledVehicle, speed: float, setup, rails: np.ndarray | None = None, s0: float = 0.0,
               ds: float = 1.0, s_start: float = 0.0, layout: tuple | None = None,
               table: ContactTable | None = None, acceleration: float = 0.0,
               support: TrackSupport | None = None) -> tuple:
    """The inputs of ``rhs`` (RunInputs): (V, slot commands, track, contact, work, slot held coefficients).

    speed V0 [m/s] at t = 0 and ``acceleration`` a [m/s²]: the frames move at V(t) = V0 + a·t (a
    prescribed speed; the longitudinal inertia of a speed change is left out); slot commands (n_slots,)
    and held coefficients (n_slots, N_HELD), read for the slots of kind "force" and "mr" (the caller
    writes them; core.vehicle.compile.SLOT_DEVICES);
    rails: (4, M) irregularity [m] rows z_left, z_right, y_left, y_right at s = s0 + i·ds (None:
    perfect track); s_start: track position [m] of the vehicle's reference (x = 0) at t = 0;
    layout: ``TrackLayout.compile()`` (None: straight); table: a prebuilt ContactTable; support: the
    rails' support (None: rigid rails; with one the state carries the rail states, ``rail_base``).
    track = (rails, [s0, ds, s_start, a], s_breaks, curvature, cant); contact: ``contact_inputs``;
    work = (generalized forces (n_dof,), contact output (n_wheelsets, 2, len(OUT_COLUMNS)) — see
    core.sim.wheel_rail.OUT_COLUMNS —, a contact row (N_SIDE_COLUMNS,), node frames (n_nodes, 3)
    [Y, ρ, Ψ], body track (n_bodies, 3) [κ, φ, sin φ], element forces (n_elements, 6): force [N] and moment
    [N m] of each element on its end b, in the order of ``element_order(m)``, node motions and
    loads (3, n_nodes, 6), each slot's hysteresis relaxation rate |∂ż/∂z| (n_slots,) [1/s]).
    """
    rails = np.zeros((4, 2)) if rails is None else np.ascontiguousarray(rails, dtype=np.float64)
    if layout is None:
        layout = (np.array([0.0, 1.0]), np.zeros(2), np.zeros(2))
    place = np.array([s0, ds, s_start, acceleration], dtype=np.float64)
    track = (rails, place, *[np.asarray(a, dtype=np.float64) for a in layout])
    n_ws, nb = m.wheelset_dof.size, m.body_x.size
    n_elements = len(element_order(m))
    work = (np.zeros(m.n_dof), np.zeros((n_ws, 2, len(OUT_COLUMNS))), np.zeros(N_SIDE_COLUMNS),
            np.zeros((m.node_t.shape[0], 3)), np.zeros((nb, 3)), np.zeros((n_elements, 6)),
            np.zeros((3, m.node_t.shape[0], 6)), np.zeros(m.slot_state.size))
    return RunInputs(float(speed), np.zeros(m.slot_state.size), track, contact_inputs(m, setup, speed, table, support),
                     work, np.zeros((m.slot_state.size, N_HELD)))


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _gather(q, v, node_t, node_r, frame, nodes):
    """Each node's motion, once per call: nodes[0] = displacement (x, y, z, φ, χ, ψ) seen from the
    reference frame (its own DOFs plus its frame's offset Y and rotations ρ, Ψ), nodes[1] = the
    velocities (the frames' rates neglected); nodes[2] (the node loads) is zeroed."""
    u, w, load = nodes[0], nodes[1], nodes[2]
    for node in range(node_t.shape[0]):
        for k in range(3):
            u[node, k] = q[node_t[node, k]]
            u[node, 3 + k] = q[node_r[node, k]]
            w[node, k] = v[node_t[node, k]]
            w[node, 3 + k] = v[node_r[node, k]]
        u[node, 1] += frame[node, 0]
        u[node, 3] += frame[node, 1]
        u[node, 5] += frame[node, 2]
        for k in range(6):
            load[node, k] = 0.0


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _scatter(f, node_t, node_r, frame, load):
    """Add each node's load (force, moment about its origin; reference frame) to the generalized forces.

    The force is turned into the node's own track frame, F − r × F with r = (ρ, 0, Ψ); the moment
    is taken with the unturned force (the difference is the frame angles, ≈ κ·x_b ≤ a few 1e-3, times
    the moment).
    """
    for node in range(node_t.shape[0]):
        roll, yaw = frame[node, 1], frame[node, 2]
        fx, fy, fz = load[node, 0], load[node, 1], load[node, 2]
        f[node_t[node, 0]] += fx + yaw * fy
        f[node_t[node, 1]] += fy - yaw * fx + roll * fz
        f[node_t[node, 2]] += fz - roll * fy
        f[node_r[node, 0]] += load[node, 3]
        f[node_r[node, 1]] += load[node, 4]
        f[node_r[node, 2]] += load[node, 5]


@njit(cache=True, nogil=True, error_model="numpy")
def _end(u, node, p0, p1, p2):
    """Displacement (or velocity) of point p of ``node`` from its motion row: u[t] + u[r] × p."""
    a, b, c = u[node, 3], u[node, 4], u[node, 5]
    return u[node, 0] + b * p2 - c * p1, u[node, 1] + c * p0 - a * p2, u[node, 2] + a * p1 - b * p0


@njit(cache=True, nogil=True, error_model="numpy")
def _relative(nodes, ends, points, i):
    """Displacement and velocity of end b relative to end a of element i: (d (3), ḋ (3)), reference frame."""
    u, w = nodes[0], nodes[1]
    na, nb = ends[i, 0], ends[i, 1]
    pa0, pa1, pa2 = points[i, 0, 0], points[i, 0, 1], points[i, 0, 2]
    pb0, pb1, pb2 = points[i, 1, 0], points[i, 1, 1], points[i, 1, 2]
    ua, ub = _end(u, na, pa0, pa1, pa2), _end(u, nb, pb0, pb1, pb2)
    va, vb = _end(w, na, pa0, pa1, pa2), _end(w, nb, pb0, pb1, pb2)
    return (ub[0] - ua[0], ub[1] - ua[1], ub[2] - ua[2]), (vb[0] - va[0], vb[1] - va[1], vb[2] - va[2])


@njit(cache=True, nogil=True, error_model="numpy")
def _push(load, node, p0, p1, p2, fx, fy, fz):
    """Add force (fx, fy, fz) at point p of ``node`` to the node's load: F and p × F."""
    load[node, 0] += fx
    load[node, 1] += fy
    load[node, 2] += fz
    load[node, 3] += p1 * fz - p2 * fy
    load[node, 4] += p2 * fx - p0 * fz
    load[node, 5] += p0 * fy - p1 * fx


@njit(cache=True, nogil=True, error_model="numpy")
def _apply_pair(load, ends, points, i, fx, fy, fz):
    """Force (fx, fy, fz) on end b of element i and its opposite on end a."""
    _push(load, ends[i, 1], points[i, 1, 0], points[i, 1, 1], points[i, 1, 2], fx, fy, fz)
    _push(load, ends[i, 0], points[i, 0, 0], points[i, 0, 1], points[i, 0, 2], -fx, -fy, -fz)


@njit(cache=True, nogil=True, error_model="numpy")
def _apply_axis(load, ends, points, i, axis, force):
    """Force ``force`` along axis 0/1/2 on end b of element i, opposite on end a."""
    _apply_pair(load, ends, points, i, force if axis == 0 else 0.0, force if axis == 1 else 0.0,
                force if axis == 2 else 0.0)


@njit(cache=True, nogil=True, error_model="numpy")
def stroke_rate(force, law):
    """Damper stroke velocity [m/s] at which the bilinear law [c_low, c_high, v_knee, k] gives ``force`` [N]."""
    knee = law[0] * law[2]
    if abs(force) <= knee:
        return force / law[0]
    magnitude = law[2] + (abs(force) - knee) / law[1]
    return magnitude if force > 0.0 else -magnitude


@njit(cache=True, nogil=True, error_model="numpy")
def _table_force(table, count, e):
    """Bump-stop force [N] at deflection e > 0 beyond the gap (linear, last slope beyond the table)."""
    k = 1
    while k < count - 1 and table[k, 0] < e:
        k += 1
    d0, f0, d1, f1 = table[k - 1, 0], table[k - 1, 1], table[k, 0], table[k, 1]
    return f0 + (f1 - f0) * (e - d0) / (d1 - d0)


@njit(cache=True, nogil=True, error_model="numpy")
def _rail_cell(s, s0, ds, n):
    """Sample i and weight w of track position s between samples i and i + 1; i = −1 before the first
    sample and n − 1 after the last (the ends are held)."""
    x = (s - s0) / ds
    if x <= 0.0:
        return -1, 0.0
    if x >= n - 1:
        return n - 1, 0.0
    i = int(x)
    return i, x - i


@njit(cache=True, nogil=True, error_model="numpy")
def _hermite(rails, row, i, w, ds):
    """Row ``row``'s Catmull–Rom value and slope d/ds in cell (i, w) of ``_rail_cell``."""
    n = rails.shape[1]
    if i < 0:
        return rails[row, 0], 0.0
    if i >= n - 1:
        return rails[row, n - 1], 0.0
    p1, p2 = rails[row, i], rails[row, i + 1]
    p0 = rails[row, i - 1] if i > 0 else 2.0 * p1 - p2
    p3 = rails[row, i + 2] if i + 2 < n else 2.0 * p2 - p1
    # Hermite form with the tangents m1 = (p2 − p0)/2, m2 = (p3 − p1)/2 (per sample)
    m1, m2 = 0.5 * (p2 - p0), 0.5 * (p3 - p1)
    d = p2 - p1
    c2 = 3.0 * d - 2.0 * m1 - m2
    c3 = -2.0 * d + m1 + m2
    value = p1 + w * (m1 + w * (c2 + w * c3))
    slope = (m1 + w * (2.0 * c2 + 3.0 * w * c3)) / ds
    return value, slope


@njit(cache=True, nogil=True, error_model="numpy")
def rail_at(rails, row, s, s0, ds):
    """Rail irregularity ``row`` [m] at track position s [m] and its slope d/ds [-], clamped at the ends.

    Catmull–Rom cubic between the samples (value and slope continuous): a linear interpolation's slope
    jumps at every sample and would shake the wheels on their Hertz stiffness at V/ds (333 Hz at
    300 km/h and 0.25 m), far above the irregularity's band.
    """
    i, w = _rail_cell(s, s0, ds, rails.shape[1])
    return _hermite(rails, row, i, w, ds)


@njit(cache=True, nogil=True, error_model="numpy")
def _linear_force(k, c, f0, d, dv):
    """Force components of a linear spring-damper with preload, per axis: −k·d − c·ḋ + f0 [N]."""
    return (-k[0] * d[0] - c[0] * dv[0] + f0[0],
            -k[1] * d[1] - c[1] * dv[1] + f0[1],
            -k[2] * d[2] - c[2] * dv[2] + f0[2])


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _suspension(y, out, m, slot_command, slot_held, nodes, forces, relaxation):
    """Suspension loads into the node loads nodes[2], the rates of the elements' internal states (series
    dampers' strokes, MR slots' hysteresis z) into out, each MR slot's |∂ż/∂z| [1/s] into relaxation
    (n_slots,; 0 for the other slots).

    forces (n_elements, 6): each element's force [N] and moment [N m] on its end b (reference frame),
    elements in the order springs, series dampers, bushings, bump stops, anti-roll bars, slots.
    """
    (mass, gravity, node_t, node_r,
     sp_nodes, sp_points, sp_k, sp_c, sp_f0,
     dm_nodes, dm_points, dm_axis, dm_law, dm_state,
     bu_nodes, bu_points, bu_k, bu_c, bu_f0,
     st_nodes, st_points, st_axis, st_gap, st_table, st_count,
     arb_nodes, arb_k, arb_c,
     sl_nodes, sl_points, sl_axis, sl_law, sl_state, sl_kind,
     ws_dof, ws_spin, node_body, body_x) = m
    u, w, load = nodes[0], nodes[1], nodes[2]
    e = 0  # row in forces
    for i in range(sp_k.shape[0]):
        d, dv = _relative(nodes, sp_nodes, sp_points, i)
        fx, fy, fz = _linear_force(sp_k[i], sp_c[i], sp_f0[i], d, dv)
        _apply_pair(load, sp_nodes, sp_points, i, fx, fy, fz)
        forces[e, 0], forces[e, 1], forces[e, 2] = fx, fy, fz
        e += 1
    for i in range(dm_axis.shape[0]):
        d, _ = _relative(nodes, dm_nodes, dm_points, i)
        tension = dm_law[i, 3] * (d[dm_axis[i]] - y[dm_state[i]])
        out[dm_state[i]] = stroke_rate(tension, dm_law[i])
        _apply_axis(load, dm_nodes, dm_points, i, dm_axis[i], -tension)
        forces[e, dm_axis[i]] = -tension
        e += 1
    for i in range(bu_k.shape[0]):
        d, dv = _relative(nodes, bu_nodes, bu_points, i)
        fx, fy, fz = _linear_force(bu_k[i], bu_c[i], bu_f0[i], d, dv)
        _apply_pair(load, bu_nodes, bu_points, i, fx, fy, fz)
        forces[e, 0], forces[e, 1], forces[e, 2] = fx, fy, fz
        na, nb = bu_nodes[i, 0], bu_nodes[i, 1]
        for k in range(3):
            # relative rotation, the frames' relative roll and yaw included (they twist the bushing too)
            torque = -bu_k[i, 3 + k] * (u[nb, 3 + k] - u[na, 3 + k]) - bu_c[i, 3 + k] * (w[nb, 3 + k] - w[na, 3 + k]) \
                + bu_f0[i, 3 + k]
            load[nb, 3 + k] += torque
            load[na, 3 + k] -= torque
            forces[e, 3 + k] = torque
        e += 1
    for i in range(st_gap.shape[0]):
        d, _ = _relative(nodes, st_nodes, st_points, i)
        x = d[st_axis[i]]
        excess = abs(x) - st_gap[i]
        force = 0.0
        if excess > 0.0:
            force = _table_force(st_table[i], st_count[i], excess)
            force = -force if x > 0.0 else force
            _apply_axis(load, st_nodes, st_points, i, st_axis[i], force)
        forces[e, st_axis[i]] = force
        e += 1
    for i in range(arb_k.shape[0]):
        na, nb = arb_nodes[i, 0], arb_nodes[i, 1]
        torque = -arb_k[i] * (u[nb, 3] - u[na, 3]) - arb_c[i] * (w[nb, 3] - w[na, 3])
        load[nb, 3] += torque
        load[na, 3] -= torque
        forces[e, 3] = torque
        e += 1
    for i in range(sl_axis.shape[0]):
        kind = sl_kind[i]  # core.vehicle.compile.SLOT_DEVICES
        if kind == 0:  # the car's own damper, with its series stiffness
            d, _ = _relative(nodes, sl_nodes, sl_points, i)
            tension = sl_law[i, 3] * (d[sl_axis[i]] - y[sl_state[i]])
            out[sl_state[i]] = stroke_rate(tension, sl_law[i])
            force = -tension
            relaxation[i] = 0.0
        elif kind == 1:  # an ideal actuator: the held damper force (positive resisting extension)
            out[sl_state[i]] = 0.0
            force = -slot_command[i]
            relaxation[i] = 0.0
        else:  # an MR damper at its held current: Bouc–Wen on the slot's motion, z its state
            d, dv = _relative(nodes, sl_nodes, sl_points, i)
            damper_force, out[sl_state[i]], relaxation[i] = held_force_and_rate(
                d[sl_axis[i]], dv[sl_axis[i]], y[sl_state[i]], slot_held, i)
            force = -damper_force
        _apply_axis(load, sl_nodes, sl_points, i, sl_axis[i], force)
        forces[e, sl_axis[i]] = force
        e += 1


@njit(cache=True, nogil=True, error_model="numpy")
def _cant_angle(cant):
    """Cant angle φ [rad] of a cant height [m] over the rail span, and its sine (no trigonometry on
    level track, where the run spends most of its calls)."""
    if cant == 0.0:
        return 0.0, 0.0
    sine = cant / RAIL_SPAN
    return math.asin(sine), sine


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _frames(s, body_x, node_body, track, frame, body_track):
    """Each body's curvature, cant angle and its sine at its own s into body_track (n_bodies, 3)
    [κ, φ, sin φ], and each node's frame [Y, ρ, Ψ] (module docstring)."""
    s_breaks, curvature, cant = track[2], track[3], track[4]
    k0, c0 = layout_lookup(s, s_breaks, curvature, cant)
    phi0 = _cant_angle(c0)[0]
    for b in range(body_x.shape[0]):
        x = body_x[b]
        kb, cb = layout_lookup(s + x, s_breaks, curvature, cant)
        body_track[b, 0] = kb
        body_track[b, 1], body_track[b, 2] = _cant_angle(cb)
    for node in range(node_body.shape[0]):
        b = node_body[node]
        x = body_x[b]
        frame[node, 0] = x * x * (2.0 * k0 + body_track[b, 0]) / 6.0
        frame[node, 1] = -(body_track[b, 1] - phi0)
        frame[node, 2] = x * (k0 + body_track[b, 0]) / 2.0


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _weight(f, mass, gravity, speed, body_track):
    """Weight and the curving frame's inertia per body (module docstring) into f."""
    for b in range(body_track.shape[0]):
        kappa, sin_p = body_track[b, 0], body_track[b, 2]
        centripetal = speed * speed * kappa
        cos_p = math.sqrt(1.0 - sin_p * sin_p)
        f[6 * b + 1] += mass[6 * b + 1] * (G0 * sin_p - centripetal * cos_p)
        f[6 * b + 2] += gravity[6 * b + 2] * (cos_p + centripetal * sin_p / G0)


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _contact(s, y, out, q, v, f, ws_dof, ws_spin, body_x, speed, track, contact, work):
    """Wheel–rail forces and the wheelset gyroscopic moments into f; wheel data into the contact output;
    with a flexible track the rail masses' rates and accelerations into out (core.sim.track_support)."""
    rails, place = track[0], track[1]
    s0, ds = place[0], place[1]
    sides, scalars, sink, law_params, rail_data = contact
    support, rest = rail_data
    y0, dy, z_rest, omega = scalars[0], scalars[1], scalars[2], speed * scalars[3]
    G, mu, law = scalars[4], scalars[6], int(scalars[7])
    flexible = support[0] > 0.0
    base = int(support[7])
    rates = base + 4 * ws_dof.shape[0]
    contact_out, row, body_track = work[1], work[2], work[4]
    for w in range(ws_dof.shape[0]):
        k = ws_dof[w]
        b = k // 6
        s_w = s + body_x[b]
        kappa = body_track[b, 0]
        cell, weight = _rail_cell(s_w, s0, ds, rails.shape[1])  # one search for the four rows
        for j in range(2):
            z_rail, z_slope = _hermite(rails, j, cell, weight, ds)
            y_rail, y_slope = _hermite(rails, 2 + j, cell, weight, ds)
            vz_rail, vy_rail = speed * z_slope, speed * y_slope
            i = 2 * (2 * w + j)
            if flexible:  # the rail mass's motion from its rest deflection adds to the irregularity
                z_rail += y[base + i] - rest[w, j, 0]
                y_rail += y[base + i + 1] - rest[w, j, 1]
                vz_rail += y[rates + i]
                vy_rail += y[rates + i + 1]
            wheel_contact(f, k, j, q, v, speed, omega, kappa, y_rail, vy_rail, z_rail, vz_rail,
                          sink[w, j], sides, y0, dy, z_rest, row, law, law_params, G, mu, contact_out[w, j])
            if flexible:  # the wheel pushes the rail with −(P, Q)
                p, lateral = contact_out[w, j, 0], contact_out[w, j, 1]
                out[base + i] = y[rates + i]
                out[base + i + 1] = y[rates + i + 1]
                out[rates + i] = (-support[2] * y[base + i] - support[3] * y[rates + i] - p) / support[1]
                out[rates + i + 1] = (-support[5] * y[base + i + 1] - support[6] * y[rates + i + 1]
                                      - lateral) / support[4]
        f[k + 3] += ws_spin[w] * omega * (v[k + 5] + speed * kappa)
        f[k + 5] -= ws_spin[w] * omega * v[k + 3]


@njit(cache=True, nogil=True, error_model="numpy")
def travel(t, speed0, place):
    """(s [m], V [m/s]) of the vehicle's reference at time t: V = V0 + a·t, s = s_start + V0·t + a·t²/2.

    place = [s0, ds, s_start, a] (``run_inputs``' track[1]).
    """
    a = place[3]
    return place[2] + t * (speed0 + 0.5 * a * t), speed0 + a * t


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def rhs_inlined(t, y, out, m, inputs):
    """dy/dt of the vehicle at time t [s] into ``out`` (same shape as y); no allocation.

    y: state (``state_size``: 2·n_dof + n_internal, then the rail states of a flexible track);
    m: ``model_arrays(compiled)``; inputs: ``run_inputs(...)``.
    """
    mass, gravity, ws_dof, ws_spin, node_body, body_x = m[0], m[1], m[34], m[35], m[36], m[37]
    speed0, slot_command, track, contact, work, slot_held = inputs
    n = mass.shape[0]
    f, frame, body_track = work[0], work[3], work[4]
    q = y[:n]
    v = y[n:2 * n]
    s, speed = travel(t, speed0, track[1])
    _frames(s, body_x, node_body, track, frame, body_track)
    for i in range(n):
        f[i] = 0.0
    _weight(f, mass, gravity, speed, body_track)
    node_t, node_r, nodes = m[2], m[3], work[6]
    _gather(q, v, node_t, node_r, frame, nodes)
    _suspension(y, out, m, slot_command, slot_held, nodes, work[5], work[7])
    _scatter(f, node_t, node_r, frame, nodes[2])
    _contact(s, y, out, q, v, f, ws_dof, ws_spin, body_x, speed, track, contact, work)
    for i in range(n):
        out[i] = v[i]
        out[n + i] = f[i] / mass[i]


@njit(cache=True, nogil=True, error_model="numpy")
def rhs(t, y, out, m, inputs):
    """``rhs_inlined`` as a kernel of its own, for callers that are not hot loops (SciPy, linearisation,
    the output samples): dy/dt of the vehicle at time t [s] into ``out``."""
    rhs_inlined(t, y, out, m, inputs)


SLOT_SENSORS = ("v_body", "v_frame", "a_body", "x", "v", "force")
"""What a slot's sensors read (``slot_sensors``): the lateral velocity [m/s] of the car body and of the
frame at the slot's attachment points and the car body's lateral acceleration there [m/s²] (each in its
body's track frame), the slot's displacement x [m] and velocity v [m/s] along its axis (end b minus end
a, as its damper sees them: extension positive) and its damper force [N] (positive resisting extension)."""
N_SLOT_SENSORS = len(SLOT_SENSORS)


@njit(cache=True, nogil=True, error_model="numpy")
def slot_sensors(y, dy, m, inputs, body_end, out):
    """The sensors of every slot at state y with derivative dy (SLOT_SENSORS), into out (n_slots,
    N_SLOT_SENSORS).

    Velocities from the state itself, the acceleration from dy (the integrator's own estimate at the end
    of its step), displacements with the node frames of the last rhs evaluation (the same kinematics as
    the forces; on straight track the frames are zero). body_end (n_slots,) int: 1 where end b is on
    the car body.
    """
    # Every index read once into a scalar and the slot's axis by a branch (a tuple indexed at run
    # time, or slices of y, made this four times slower: 480 ns against 110 ns for the four slots).
    n = m.mass.shape[0]
    frame = inputs.work[3]
    node_t, node_r = m.node_t, m.node_r
    for i in range(m.slot_axis.shape[0]):
        axis = m.slot_axis[i]
        relative = 0.0
        rate = 0.0
        for end in range(2):
            node = m.slot_nodes[i, end]
            p0, p1, p2 = m.slot_points[i, end, 0], m.slot_points[i, end, 1], m.slot_points[i, end, 2]
            t0, t1, t2 = node_t[node, 0], node_t[node, 1], node_t[node, 2]
            r0, r1, r2 = node_r[node, 0], node_r[node, 1], node_r[node, 2]
            rx, ry, rz = y[r0] + frame[node, 1], y[r1], y[r2] + frame[node, 2]
            wx, wy, wz = y[n + r0], y[n + r1], y[n + r2]
            if axis == 0:
                shift, speed = y[t0] + ry * p2 - rz * p1, y[n + t0] + wy * p2 - wz * p1
            elif axis == 1:
                shift, speed = y[t1] + frame[node, 0] + rz * p0 - rx * p2, y[n + t1] + wz * p0 - wx * p2
            else:
                shift, speed = y[t2] + rx * p1 - ry * p0, y[n + t2] + wx * p1 - wy * p0
            sign = 1.0 if end == 1 else -1.0
            relative += sign * shift
            rate += sign * speed
            lateral = y[n + t1] + wz * p0 - wx * p2  # the point's lateral velocity
            if end == body_end[i]:
                out[i, 0] = lateral
                out[i, 2] = dy[n + t1] + dy[n + r2] * p0 - dy[n + r0] * p2  # its acceleration: ÿ + ψ̈·p_x − φ̈·p_z
            else:
                out[i, 1] = lateral
        out[i, 3], out[i, 4] = relative, rate
        kind = m.slot_kind[i]
        if kind == 0:
            out[i, 5] = m.slot_law[i, 3] * (relative - y[m.slot_state[i]])
        elif kind == 1:
            out[i, 5] = inputs.slot_command[i]
        else:
            out[i, 5] = held_force(relative, rate, y[m.slot_state[i]], inputs.slot_held, i)
