"""core.sim.run: the step rule, the numba time loop against the generic RK4, statuses, and the derived
outputs (measuring points, slot kinematics, safety indices) against their definitions."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from core.errors import InputError
from core.params.units import G0
from core.sim.equations import model_arrays, rhs, run_inputs
from core.sim.integrate import rk4
import core.sim.run as run_module
from core.sim.run import RunSettings, initial_state, simulate, track_rails
from core.sim.track_support import TrackSupport
from core.sim.wheel_rail import OUT
from core.vehicle.compile import compile_vehicle


@pytest.fixture(scope="module")
def rough(car, table):
    """3 s at 300 km/h on German low-disturbance track (RK4, for the comparison with the generic RK4)."""
    return simulate(car, RunSettings(duration=3.0, settling_time=1.0, integrator="rk4"), table=table)


def test_automatic_step_is_a_fraction_of_the_stable_step_fitted_to_the_output_interval():
    # rigid rails: 300 km/h: the Hertz modes' limit, 1.25 ms, 4 per 5 ms interval; 50 km/h: 2.25e-5·13.9 =
    # 0.3125 ms, 16 per interval
    rigid = TrackSupport.rigid()
    rk4 = dict(integrator="rk4")
    assert RunSettings(speed=300 / 3.6, track_support=rigid, **rk4).step() == pytest.approx((1.25e-3, 4))
    assert RunSettings(speed=50 / 3.6, track_support=rigid, **rk4).step() == pytest.approx((0.3125e-3, 16))
    # flexible track: the rail-mass mode's 0.4 ms → 13 per 5 ms; 50 km/h: 0.7e-5·13.9 = 0.0972 ms → 52 per interval
    assert RunSettings(speed=300 / 3.6, **rk4).step() == pytest.approx((5e-3 / 13, 13))
    assert RunSettings(speed=50 / 3.6, **rk4).step() == pytest.approx((5e-3 / 52, 52))
    assert RunSettings(dt=3e-4, output_rate=100.0, **rk4).step() == pytest.approx((1e-2 / 34, 34))
    # Verlet (the default): half RK4's automatic step, a given dt as it is; its contact bound is RK4's
    # times 2/2.83 (the schemes' reach on the imaginary axis)
    assert RunSettings(speed=300 / 3.6, track_support=rigid).step() == pytest.approx((0.625e-3, 8))
    assert RunSettings(speed=300 / 3.6).step() == pytest.approx((0.2e-3, 25))
    assert RunSettings(dt=3e-4, output_rate=100.0).step() == pytest.approx((1e-2 / 34, 34))
    assert RunSettings().stable_step() == pytest.approx(RunSettings(**rk4).stable_step() * 2.0 / 2.83)


def test_settings_reject_a_settling_time_as_long_as_the_run():
    with pytest.raises(InputError, match="settling_time"):
        RunSettings(duration=2.0, settling_time=2.0)


def test_time_loop_matches_the_generic_rk4_on_the_same_rhs(car, table, rough):
    # second method: core.sim.integrate.rk4 on the same right-hand side and inputs, recorded at the same samples
    settings = rough.settings
    compiled = compile_vehicle(car)
    rails, s0, ds = track_rails(car, settings)
    inputs = run_inputs(compiled, settings.speed, car.wheel_rail, rails=rails, s0=s0, ds=ds,
                        layout=settings.layout.compile(), table=table, support=settings.track_support)
    h, every = settings.step()
    y = initial_state(compiled, table, rails=inputs[3][4])
    record = np.zeros((rough.t.size, y.size))
    rk4(rhs, 0.0, y, h, rough.t.size * every, every, model_arrays(compiled), inputs, record)
    n = compiled.n_dof
    assert rough.status == "ok"
    assert np.abs(rough.q).max() > 1e-3, "the track moves the vehicle"
    np.testing.assert_allclose(rough.q, record[:, :n], rtol=0, atol=1e-12)
    np.testing.assert_allclose(rough.v, record[:, n:2 * n], rtol=0, atol=1e-9)


def test_rest_on_perfect_track_stays_at_rest_and_carries_the_weight(car, table):
    result = simulate(car, RunSettings(duration=1.0, settling_time=0.5, irregular=False), table=table)
    assert result.status == "ok"
    # the spin moments' pitch part (test_sim_equations) makes the wheelsets creep a few µm along x and
    # in spin (and the car with them); the lateral and vertical motions stay below 0.1 µm
    assert np.abs(result.q).max() < 1e-4
    still = [i for i, name in enumerate(result.dof_names) if not name.endswith((".pitch", ".x"))]
    assert np.abs(result.q[:, still]).max() < 1e-7
    assert result.contact[..., OUT["P"]].sum(axis=(1, 2)) == pytest.approx(car.total_mass() * G0, rel=1e-8)
    assert np.abs(result.unloading_ratio).max() < 1e-5


def test_statuses_end_the_run_when_it_happens(car, table, monkeypatch):
    # a 10 ms step, with the contact's step bound lifted (it would split the step into 0.5 ms pieces),
    # is far beyond the Hertz modes' stable step (0.62 ms): the state overflows
    # growing without bound; it leaves the contact table's ±20 mm before it overflows, and a run never
    # goes on outside its models, so that ends it, during the settling time too
    monkeypatch.setattr(RunSettings, "stable_step", lambda self: 1.0)
    blown = simulate(car, RunSettings(speed=50 / 3.6, duration=2.0, dt=0.01, output_rate=50, settling_time=1.9,
                                      irregular=False), table=table)
    assert blown.status == "outside_contact_table" and 0.0 < blown.event_time < 1.9 and blown.t.size < 100
    assert np.all(np.abs(blown.contact[..., OUT["y_rel"]]) <= 0.02)  # every recorded sample inside it
    monkeypatch.undo()
    # with the table's range lifted the same run goes on until its state overflows: "diverged"
    monkeypatch.setattr(RunSettings, "stable_step", lambda self: 1.0)
    monkeypatch.setattr(run_module, "table_reach", lambda table: np.inf)
    overflowed = simulate(car, blown.settings, table=table)
    assert overflowed.status == "diverged" and blown.event_time < overflowed.event_time < 1.9
    assert np.all(np.isfinite(overflowed.q))  # the samples recorded before the overflow
    monkeypatch.undo()
    climbing = simulate(car, RunSettings(duration=1.0, settling_time=0.0, initial_lateral=0.005,
                                         flange_climb_limit=0.004, irregular=False), table=table)
    assert climbing.status == "flange_climb" and climbing.event_time == pytest.approx(0.005)
    assert climbing.t.size == 1


def test_safety_indices_follow_their_definitions(car, rough):
    p, q = rough.contact[..., OUT["P"]], rough.contact[..., OUT["Q"]]
    # Q/P: the rail's lateral force toward the track centre over the vertical force (left: −y, right: +y)
    np.testing.assert_allclose(rough.derailment_coefficient[:, :, 0], -q[:, :, 0] / p[:, :, 0])
    np.testing.assert_allclose(rough.derailment_coefficient[:, :, 1], q[:, :, 1] / p[:, :, 1])
    static = compile_vehicle(car).wheel_load
    np.testing.assert_allclose(rough.unloading_ratio, (static - p) / static)


def test_measuring_points_and_slot_kinematics_follow_the_rigid_body_motion(car, rough):
    names = rough.dof_names
    acc = rough.acc
    body = car.bodies_with_role("car_body")[0]
    h = rough.settings.floor_height - body.position[2]
    # mid-car floor: lateral ÿ − φ̈·h, vertical z̈ (rotation × point with the point at (0, 0, h))
    mid = rough.body_acceleration[:, 1]
    np.testing.assert_allclose(mid[:, 1], acc[:, names.index("car_body.y")] - h * acc[:, names.index("car_body.roll")])
    np.testing.assert_allclose(mid[:, 2], acc[:, names.index("car_body.z")])
    # above the leading bogie (x = +l): the yaw adds ψ̈·l laterally and the pitch −χ̈·l vertically
    lead = car.body("frame_1").position[0] - body.position[0]
    front = rough.body_acceleration[:, 0]
    np.testing.assert_allclose(front[:, 1] - mid[:, 1], lead * acc[:, names.index("car_body.yaw")], atol=1e-12)
    np.testing.assert_allclose(front[:, 2] - mid[:, 2], -lead * acc[:, names.index("car_body.pitch")], atol=1e-12)
    # a passive slot's force is its series stiffness times (displacement − damper stroke)
    compiled = compile_vehicle(car)
    rows = [rough.element_names.index(name) for name in rough.slot_names]
    force = rough.element_forces[:, rows, 1]
    strokes = rough.strokes[:, compiled.damper_axis.size:]
    k_series = compiled.slot_law[:, 3]
    np.testing.assert_allclose(force, -k_series * (rough.slot_displacement - strokes), rtol=1e-9, atol=1e-6)
    assert np.abs(rough.slot_displacement).max() > 1e-4


def test_a_decelerating_run_follows_the_prescribed_speed_and_keeps_rolling(car, table):
    # V(t) = V0 − a·t, s(t) = V0·t − a·t²/2; the wheelsets' nominal spin follows V(t)/r_c, so a vehicle at
    # rest on perfect track keeps rolling without longitudinal creep (its x stays put)
    settings = RunSettings(speed=400 / 3.6, deceleration=2.0, duration=2.0, settling_time=0.5, irregular=False)
    result = simulate(car, settings, table=table)
    assert result.status == "ok"
    np.testing.assert_allclose(result.speed, 400 / 3.6 - 2.0 * result.t)
    np.testing.assert_allclose(result.s, 400 / 3.6 * result.t - result.t**2)
    assert np.abs(result.q[:, result.dof_names.index("car_body.x")]).max() < 1e-4
    assert np.abs(result.contact[..., OUT["ksi_x1"]]).max() < 1e-7
    with pytest.raises(InputError, match="stops the vehicle"):
        RunSettings(speed=10.0, deceleration=1.0, duration=20.0)


def _hunting(car, table, dt, integrator, output_rate=200.0):
    """4 s of hard flange hunting: the car without yaw dampers at 320 km/h on perfect rigid track, its
    wheelsets started 6 mm off centre in the bogie-yawed pattern, the default lift and climb limits.
    (At 300 km/h its cycle reached the flange wall, 9.35 mm, only on the contact table whose Hertz
    semi-axis b rippled with the LMA table's points (issue 13: b up to 10.2 mm instead of 8.3 mm on the
    tread's hollow arc); on the smooth table it turns at 9.2 mm in the flange root, 3.92 Hz instead of
    4.16 Hz. At 320 km/h both tables take it onto the wall, 9.35–9.36 mm.)"""
    free = dataclasses.replace(car, elements=tuple(e for e in car.elements if "yaw" not in e.name))
    settings = RunSettings(speed=320 / 3.6, duration=4.0, dt=dt, integrator=integrator, settling_time=1.0,
                           irregular=False, initial_lateral=0.006, track_support=TrackSupport.rigid(),
                           output_rate=output_rate)
    return simulate(free, settings, table=table)


def _cycle(result):
    """(rms lateral displacement of each wheelset [m] (4,), hunting frequency [Hz]) over t > 2 s: means
    over the limit cycle's ~8 periods, not single maxima."""
    late = result.t > 2.0
    lateral = result.q[late][:, [result.dof_names.index(f"wheelset_{i}.y") for i in range(1, 5)]]
    lead = lateral[:, 0]
    crossings = np.flatnonzero(np.sign(lead[1:]) != np.sign(lead[:-1]))
    period = 2.0 * (result.t[late][crossings[-1]] - result.t[late][crossings[0]]) / (crossings.size - 1)
    return np.sqrt((lateral**2).mean(axis=0)), 1.0 / period


def test_steps_near_a_flange_wall_are_split_so_hard_flange_hunting_runs_at_any_base_step(car, table, monkeypatch):
    # Without yaw dampers the car hunts flange to flange at 320 km/h: the wheelsets reach the
    # LMA/CHN60 flange root, the first and third its wall (9.35 mm), where the rigid contact solution
    # jumps by 5 mm within one table step (core.sim.wheel_rail, SLOPE), and no wheel lifts (the
    # default 2 mm limit holds). The cycle knocks on the wall, so it is not repeated to round-off:
    # starts perturbed by 1e-9 relative reach an rms within 0.03 mm (0.4 %) of each other, a tenth
    # of the 4 % compared below. Reference: RK4 at 0.1 ms, where no step is split.
    fine = _hunting(car, table, 1e-4, "rk4")
    assert fine.status == "ok" and fine.steps == 40000  # no step split at 0.1 ms
    assert np.abs(fine.q[fine.t > 2.0, fine.dof_names.index("wheelset_1.y")]).max() > 9.3e-3  # on the flange
    fine_rms, fine_frequency = _cycle(fine)
    assert fine_rms.min() > 5e-3
    for dt, integrator in ((1e-3, "rk4"), (1.25e-3, "rk4"), (0.625e-3, "verlet"), (1.25e-3, "verlet")):
        coarse = _hunting(car, table, dt, integrator)
        assert coarse.status == "ok", (dt, integrator)
        assert coarse.steps > 4.0 / dt * 1.15  # splitting happened
        rms, frequency = _cycle(coarse)
        # the base steps' own error: the rms moves by 0.7 % (RK4 1 ms) to 1.0 % (RK4 1.25 ms) of the
        # reference's on the worst wheelset; 4 % bounds it, a cycle off the flange would be 30 % lower
        np.testing.assert_allclose(rms, fine_rms, rtol=0.04)
        assert frequency == pytest.approx(fine_frequency, rel=0.02)
    # without the splitting Verlet's 1.25 ms step does not survive the flange: the wheelsets are
    # thrown beyond the contact table within a second
    monkeypatch.setattr(RunSettings, "stable_step", lambda self: 1.0)
    unsplit = _hunting(car, table, 1.25e-3, "verlet")
    assert unsplit.status == "outside_contact_table" and unsplit.event_time < 2.0


def test_what_is_recorded_does_not_change_the_path(car, table):
    # The same 1.25 ms Verlet steps recorded at 200 Hz and at 800 Hz: the derivative Verlet carries
    # and the substeps come from the scheme's own evaluations, and the step times from the step count,
    # so the states at the common sample times are the same bit for bit (on any one machine).
    slow = _hunting(car, table, 1.25e-3, "verlet", output_rate=200.0)
    fast = _hunting(car, table, 1.25e-3, "verlet", output_rate=800.0)
    assert slow.status == fast.status == "ok" and slow.steps == fast.steps
    np.testing.assert_array_equal(fast.q[3::4], slow.q)
    np.testing.assert_array_equal(fast.v[3::4], slow.v)


def test_a_slot_force_schedule_acts_and_both_schemes_follow_its_jumps(car, table):
    # The slots given an open-loop damper force per output interval (slot device "force"). The
    # schedule jumps at every sample (2 kN on, off); Verlet's stored derivative must take each new force
    # at once, or it lags RK4 by ~8 µm here instead of ~7 nm. Second method: RK4 on the same schedule.
    schedule = np.zeros((400, 4))
    schedule[::2] = 2000.0
    lateral = {}
    for integrator in ("verlet", "rk4"):
        settings = RunSettings(duration=2.0, settling_time=1.0, irregular=False, integrator=integrator,
                               track_support=TrackSupport.rigid())
        result = simulate(car, settings, slot_forces=schedule, table=table)
        assert result.status == "ok"
        rows = [result.element_names.index(name) for name in result.slot_names]
        # the damper force (positive resisting extension) pushes end b back: −F along the slot's axis
        np.testing.assert_array_equal(result.element_forces[:, rows, 1], -schedule[:, :])
        lateral[integrator] = result.q[:, result.dof_names.index("car_body.y")]
    assert np.abs(lateral["rk4"]).max() > 5e-3  # the slots push the car body against the air springs
    np.testing.assert_allclose(lateral["verlet"], lateral["rk4"], rtol=0, atol=1e-7)


def test_a_step_is_split_by_the_fastest_hysteresis_relaxation_and_a_runaway_stops_the_loop():
    # the rule of core.sim.run._substeps, by hand: pieces = ceil(max(h·√(1 + slope)/bound, h·λ/bound_λ))
    from core.sim.run import MAX_SUBSTEPS, _RELAXATION_BOUND, _substeps
    from core.sim.wheel_rail import OUT_COLUMNS

    contact = np.zeros((4, 2, len(OUT_COLUMNS)))
    relaxation = np.zeros(4)
    h, bound = 5e-4, 1.5e-3
    assert _substeps(contact, relaxation, h, bound, _RELAXATION_BOUND[1]) == 1
    relaxation[2] = 0.25 * 8.5e3       # a stroke of 0.25 m/s at 2.5 A: h·λ = 1.06 > Verlet's 0.8
    assert _substeps(contact, relaxation, h, bound, _RELAXATION_BOUND[1]) == 2
    assert _substeps(contact, relaxation, h, bound, _RELAXATION_BOUND[0]) == 1   # RK4: 2.23
    relaxation[1] = 40.0 / h           # both rules: the stricter one wins
    contact[0, 1, OUT_COLUMNS.index("slope")] = 3.0
    assert _substeps(contact, relaxation, h, bound, _RELAXATION_BOUND[1]) == 50
    relaxation[1] = 1e9                # a runaway, or NaN: beyond the limit, the loop ends as "diverged"
    assert _substeps(contact, relaxation, h, bound, _RELAXATION_BOUND[1]) == MAX_SUBSTEPS + 1
    relaxation[1] = np.nan
    assert _substeps(contact, relaxation, h, bound, _RELAXATION_BOUND[1]) == MAX_SUBSTEPS + 1
