"""The controller in the vehicle's time loop (core.sim.run with core.control): the sensors against the
recorded kinematics, an ideal damper with c_min = c_max against the same linear damper in the car's own
slots, the MR loop by both schemes against a fine-step reference, determinism, and the delays' effect."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from core.control import ControlSettings
from core.control.controller import CONTROL_SIGNALS
from core.sim.run import Controller, RunSettings, simulate
from core.sim.track_support import TrackSupport
from core.vehicle.elements import BilinearDamper


def _settings(**changes):
    base = dict(speed=250 / 3.6, duration=4.0, settling_time=1.0, track_support=TrackSupport.rigid())
    return RunSettings(**(base | changes))


def _controlled(car, table, settings=None, **control):
    return simulate(car, settings or _settings(), table=table, controller=Controller(ControlSettings(**control)))


def _column(result, name):
    return result.control_signals[:, :, CONTROL_SIGNALS.index(name)]


def test_undelayed_sensors_read_the_recorded_kinematics(car, table):
    # second computation: the slot kinematics post-processed from the recorded states
    # (core.sim.run._slot_kinematics) at the output samples, where a controller sample falls too
    result = _controlled(car, table, strategy="sh", damper="ideal")
    assert result.status == "ok"
    np.testing.assert_allclose(_column(result, "v_body_seen"), result.slot_body_velocity, rtol=0, atol=1e-12)
    np.testing.assert_allclose(_column(result, "v_frame_seen"), result.slot_frame_velocity, rtol=0, atol=1e-12)
    assert np.abs(result.slot_body_velocity).max() > 1e-3


def test_an_ideal_damper_with_equal_coefficients_is_the_linear_damper(car, table):
    # c_min = c_max = 40 kN s/m, undelayed, as an ideal actuator sampled at 10 kHz, against the car's own
    # slots holding a linear 40 kN s/m damper on a series stiffness of 1e8 N/m (its corner k/c at
    # 400 Hz, far above the car's motions); the controller's zero-order hold shifts the force by half
    # a sample (0.05 ms): together they move the car body's lateral motion by well under 1 % of its rms
    c = 4e4
    linear = dataclasses.replace(car, elements=tuple(
        dataclasses.replace(e, device=BilinearDamper(c_low=c, c_high=c, v_knee=1.0, k_series=1e8))
        if e.name in {s.name for s in car.slots()} else e for e in car.elements))
    settings = _settings(dt=1e-4)
    own = simulate(linear, settings, table=table)
    ideal = simulate(car, settings, table=table, controller=Controller(ControlSettings(
        strategy="sh", damper="ideal", c_min=c, c_max=c, rate=10000.0)))
    y_own = own.q[:, own.dof_names.index("car_body.y")]
    y_ideal = ideal.q[:, ideal.dof_names.index("car_body.y")]
    assert own.status == ideal.status == "ok"
    assert np.sqrt(np.mean((y_ideal - y_own) ** 2)) < 1e-2 * np.sqrt(np.mean(y_own ** 2))
    rows = [own.element_names.index(name) for name in own.slot_names]
    f_own, f_ideal = own.element_forces[:, rows, 1], ideal.element_forces[:, rows, 1]
    assert np.sqrt(np.mean((f_ideal - f_own) ** 2)) < 0.03 * np.sqrt(np.mean(f_own ** 2))  # measured 1.8 %


def test_the_mr_loop_by_both_schemes_matches_a_fine_step_reference(car, table):
    # SH-ADD through the inverse model on the MR damper, Verlet and RK4 at their automatic steps,
    # against RK4 at 0.05 ms (the controller's samples and the hysteresis z integrated with the bodies).
    # A switching controller makes nearby trajectories part (its decisions flip where a signal crosses
    # zero), so the check is on means over the run: the rms of the car body's floor acceleration and of
    # the damper forces (measured: Verlet within 0.6 % and 1.4 %, RK4 0.4 % and 0.2 %); held at a constant current the same loop
    # converges pointwise at second order with either scheme (test below).
    def statistics(result):
        rows = [result.element_names.index(name) for name in result.slot_names]
        late = result.t > 1.0
        return (np.sqrt(np.mean(result.body_acceleration[late, 0, 1] ** 2)),
                np.sqrt(np.mean(result.element_forces[late][:, rows, 1] ** 2)))

    reference = _controlled(car, table, _settings(dt=5e-5, integrator="rk4"), strategy="sh-add")
    fine_acceleration, fine_force = statistics(reference)
    assert fine_force > 300.0  # the damper works (hundreds of newtons rms)
    for integrator in ("verlet", "rk4"):
        result = _controlled(car, table, _settings(integrator=integrator), strategy="sh-add")
        assert result.status == "ok"
        acceleration, force = statistics(result)
        assert acceleration == pytest.approx(fine_acceleration, rel=0.02), integrator
        assert force == pytest.approx(fine_force, rel=0.02), integrator
    current = _column(reference, "applied")
    assert 0.0 <= current.min() and current.max() <= 2.5  # the damper's current range
    # the shipped inverse was trained on motions that cover the car's at 250 km/h; SH-ADD's c_max = 1e5
    # N s/m asks for forces beyond its training (and the damper's reach) part of the time
    assert reference.model_flags["inverse_motion_outside_training"] == 0.0
    assert 0.0 < reference.model_flags["desired_force_outside_training"] < 0.5
    assert 0.2 < np.mean(_column(reference, "rule")) < 0.8  # both of SH-ADD's rules act


def test_the_mr_damper_at_a_held_current_converges_at_second_order(car, table):
    # passive-low: the MR damper held at 0 A, its hysteresis z a state of the run; Verlet's error
    # against RK4 at 0.025 ms falls by 4 when its step halves (measured 2e-4 at 0.1 ms, 5.6e-5 at 0.05 ms)
    def forces(dt, integrator):
        result = _controlled(car, table, _settings(dt=dt, integrator=integrator), strategy="passive-low")
        rows = [result.element_names.index(name) for name in result.slot_names]
        return result.element_forces[:, rows, 1]

    fine = forces(2.5e-5, "rk4")
    error = [np.sqrt(np.mean((forces(dt, "verlet") - fine) ** 2)) / np.sqrt(np.mean(fine ** 2)) for dt in (1e-4, 5e-5)]
    assert error[0] < 1e-3
    assert 3.0 < error[0] / error[1] < 5.0


def test_a_controlled_run_is_deterministic_for_a_seed(car, table):
    first = _controlled(car, table, strategy="sh-add", tau1=0.02, tau2=0.01)
    again = _controlled(car, table, strategy="sh-add", tau1=0.02, tau2=0.01)
    np.testing.assert_array_equal(first.q, again.q)
    np.testing.assert_array_equal(first.control_signals, again.control_signals)


def test_the_delays_hold_the_command_back_by_whole_samples(car, table):
    # τ2 = 30 ms with the ideal realisation: what acts at the slots is the command of 30 samples before,
    # seen at the 200 Hz output as the command 6 output samples back
    result = _controlled(car, table, strategy="sh", damper="ideal", tau2=0.03)
    np.testing.assert_array_equal(_column(result, "applied")[6:], _column(result, "command")[:-6])
    rows = [result.element_names.index(name) for name in result.slot_names]
    np.testing.assert_array_equal(result.element_forces[:, rows, 1], -_column(result, "applied"))


def test_the_two_delays_are_one_loop_delay_for_an_ideal_damper(car, table):
    # The ideal damper's force is the strategy's decision itself: 20 ms of collection delay or 20 ms of
    # execution delay hold the same loop back by the same 20 samples, bit for bit. (The MR damper's own
    # loop reads the damper where it is, so there τ1 delays the decision and τ2 the current; with the
    # paper's c_max the demand is mostly beyond the damper's reach and the two act almost alike.)
    ideal = [_controlled(car, table, strategy="sh", damper="ideal", tau1=t1, tau2=t2) for t1, t2 in ((0.02, 0), (0, 0.02))]
    np.testing.assert_array_equal(ideal[0].q, ideal[1].q)


def test_a_long_delay_that_drives_fast_strokes_at_full_current_stays_stable_by_substeps():
    # The example project at 300 km/h, SH-ADD with τ2 = 190 ms: near t = 17.85 s two dampers stroke at
    # 0.25 m/s as their current rises to 2.5 A, where the hysteresis relaxes at 0.25 × 8.5e3 ≈ 2.1e3
    # 1/s (core.damper.held); Verlet at 0.5 ms (h·|λ| ≈ 1.06, beyond its limit of 1 for a first-order
    # state, core.sim.run._RELAXATION_BOUND) diverged there before steps were split by that rate.
    # Reference: RK4 at 0.25 ms (h·|λ| ≈ 0.5, inside its limit of 2.785) runs the same case; the
    # switching controller parts nearby paths, so the two are compared by the rms of the car body's
    # floor acceleration and of the damper forces over the run (as in the test of both schemes above;
    # measured within 0.9 % and 0.4 %; RK4 at 0.1 ms agrees with RK4 at 0.25 ms to 1e-5).
    from core.project import load_project
    from core.paths import EXAMPLE_PROJECT
    from core.track import TrackLayout

    project = load_project(EXAMPLE_PROJECT)
    settings = RunSettings(speed=300 / 3.6, duration=18.5, irregularity=project.irregularity,
                           layout=TrackLayout.straight(20000.0), track_support=TrackSupport.rigid())
    control = Controller(ControlSettings(strategy="sh-add", tau2=0.19))

    def statistics(result):
        rows = [result.element_names.index(name) for name in result.slot_names]
        late = result.t > settings.settling_time
        return np.array([np.sqrt(np.mean(result.body_acceleration[late, 1, 1] ** 2)),
                         np.sqrt(np.mean(result.element_forces[late][:, rows, 1] ** 2))])

    verlet = simulate(project.vehicle, settings, controller=control)
    assert verlet.status == "ok"
    h, _ = settings.step(control.settings.rate)
    assert verlet.steps > round(settings.duration / h)  # some steps were split
    reference = simulate(project.vehicle, dataclasses.replace(settings, integrator="rk4", dt=2.5e-4),
                         controller=control)
    assert reference.status == "ok"
    np.testing.assert_allclose(statistics(verlet), statistics(reference), rtol=0.03)


def test_a_held_current_needs_no_inverse_model_at_any_controller_rate(car, table):
    # passive-low/high hold the MR damper's current: no inverse model is asked for, so a rate with no
    # shipped inverse (400 Hz) runs; the same rate under a switching strategy says what to do
    from core.errors import InputError

    assert not ControlSettings(strategy="passive-high", rate=400.0).needs_inverse
    assert ControlSettings(strategy="sh", rate=400.0).needs_inverse
    assert not ControlSettings(strategy="sh", damper="ideal").needs_inverse
    held = _controlled(car, table, _settings(duration=2.0), strategy="passive-high", rate=400.0)
    assert held.status == "ok" and np.all(_column(held, "applied") == 2.5)
    with pytest.raises(InputError, match="no inverse model is shipped for a controller at 400 Hz"):
        _controlled(car, table, _settings(duration=2.0), strategy="sh", rate=400.0)


def test_the_controller_samples_fall_where_its_clock_puts_them():
    # 8 steps of 0.625 ms per 5 ms output interval, 5 samples of 1 ms: sample j at j·8/5 steps, so in
    # steps 2, 4, 5, 7, 8 (1-based) at 0.6, 0.2, 0.8, 0.4 and 1 of the step; a step that divides the
    # interval puts every sample at a step's end
    from core.sim.run import control_schedule

    sample, place = control_schedule(8, 5)
    np.testing.assert_array_equal(sample, [0, 1, 0, 2, 3, 0, 4, 5])
    np.testing.assert_allclose(place, [0, 0.6, 0, 0.2, 0.8, 0, 0.4, 1.0], rtol=0, atol=1e-15)
    sample, place = control_schedule(10, 5)
    np.testing.assert_array_equal(sample, [0, 1, 0, 2, 0, 3, 0, 4, 0, 5])
    assert np.all(place[1::2] == 1.0)
    with pytest.raises(ValueError):
        control_schedule(4, 5)
    # no step is longer than the controller's interval, so a step never holds two samples
    assert RunSettings(dt=2e-3).step(1000.0) == (pytest.approx(1e-3), 5)
    assert _settings().step(1000.0) == (pytest.approx(6.25e-4), 8)


def test_a_sample_inside_a_step_reads_the_hermite_interpolant():
    # closed form: a DOF's position and velocity cubics in time (its position's rate the velocity, a
    # state; its velocity's the acceleration, from the derivative) and a first-order state z a cubic
    # with its derivative: the Hermite interpolant is each cubic itself; the derivative, interpolated
    # linearly, is exact where it is linear (the position's rate is the velocity, here quadratic: not
    # checked there)
    from core.sim.run import _state_between

    n, h, t0, w = 1, 0.01, 0.2, 0.37
    def state(t): return np.array([1 + 2 * t - 3 * t ** 2 + 5 * t ** 3, 2 - 6 * t + 15 * t ** 2 + 0 * t ** 3,
                                   0.3 - t + 4 * t ** 3, 9.0])
    def rate(t): return np.array([2 - 6 * t + 15 * t ** 2, -6 + 30 * t, -1 + 12 * t ** 2, 0.0])
    y_at, d_at = np.zeros(4), np.zeros(4)
    _state_between(state(t0), rate(t0), state(t0 + h), rate(t0 + h), w, h, n, np.array([0, 1, 2]), y_at, d_at)
    np.testing.assert_allclose(y_at[:3], state(t0 + w * h)[:3], rtol=0, atol=1e-14)
    assert d_at[1] == pytest.approx(rate(t0 + w * h)[1], abs=1e-13)  # the acceleration, linear in t
    assert y_at[3] == 0.0 and d_at[3] == 0.0  # a state not asked for is left alone
    _state_between(state(t0), rate(t0), state(t0 + h), rate(t0 + h), 1.0, h, n, np.array([0, 1, 2]), y_at, d_at)
    np.testing.assert_array_equal(y_at[:3], state(t0 + h)[:3])  # at the step's end: its end exactly


def test_mid_step_samples_agree_with_samples_at_step_ends(car, table):
    # second computation of the same loop: at the automatic step (0.625 ms) the 1 kHz samples fall
    # inside steps (interpolated sensors, commands from the step's end: 0–0.625 ms of latency); at
    # 0.5 ms every sample is a step's end. SH-ADD on the MR damper, τ1 = 20, τ2 = 10 ms: the rms floor
    # acceleration and damper force agree as a switching loop's runs can (measured 0.02 % and 0.1 %)
    def statistics(result):
        rows = [result.element_names.index(name) for name in result.slot_names]
        late = result.t > 1.0
        return np.array([np.sqrt(np.mean(result.body_acceleration[late, 0, 1] ** 2)),
                         np.sqrt(np.mean(result.element_forces[late][:, rows, 1] ** 2))])

    inside = _controlled(car, table, strategy="sh-add", tau1=0.02, tau2=0.01)
    at_ends = _controlled(car, table, _settings(dt=5e-4), strategy="sh-add", tau1=0.02, tau2=0.01)
    assert inside.status == at_ends.status == "ok"
    np.testing.assert_allclose(statistics(inside), statistics(at_ends), rtol=0.02)


def test_the_sensed_states_are_all_the_sensors_read(car, table):
    # the sensors on a state where only ``sensed_states`` were filled in read what they read on the
    # whole state (the rest poisoned with NaN): a sample inside a step interpolates just those
    from core.sim.equations import N_SLOT_SENSORS, rhs, slot_sensors
    from core.sim.run import prepare_run, sensed_states

    run = prepare_run(car, _settings(), table, "mr")
    y = run.y0 + np.random.default_rng(3).normal(scale=1e-4, size=run.y0.size)
    dy = np.zeros_like(y)
    rhs(0.0, y, dy, run.model, run.inputs)
    which = sensed_states(run.model)
    y_part, dy_part = np.full_like(y, np.nan), np.full_like(dy, np.nan)
    y_part[which], dy_part[which] = y[which], dy[which]
    body_end = run.compiled.slot_body_end.astype(np.int64)
    whole, part = np.zeros((4, N_SLOT_SENSORS)), np.zeros((4, N_SLOT_SENSORS))
    slot_sensors(y, dy, run.model, run.inputs, body_end, whole)
    slot_sensors(y_part, dy_part, run.model, run.inputs, body_end, part)
    np.testing.assert_array_equal(part, whole)
