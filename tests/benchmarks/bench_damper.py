"""Benchmarks of core.damper (not run by the test command): python tests/benchmarks/bench_damper.py

Prints: the step kernel's cost per call (vehicle step 5 ms, typical and large velocities), the loop
simulator's cost per sample, the fit time and NRMSE on a synthetic record, the inverse kernel's
cost per call, the inverse model's training time and errors (train_inverse_for defaults) with the
tracking metrics of the sky-hook demand (core.damper.tracking defaults), and the time to read a
10^6-row rig CSV.
"""

import tempfile
import time
from pathlib import Path

import numpy as np
from numba import njit

from core.damper.bouc_wen import BoucWenDamper, bouc_wen_step, compile_damper, simulate_loop
from core.damper.identify import fit_bouc_wen
from core.damper.inverse import (InverseModel, compile_inverse, inverse_current, inverse_currents_into, n_weights, scratch,
                                 train_inverse_for)
from core.damper.rig import read_rig_record
from core.damper.synthetic import synthetic_record
from core.damper.tracking import skyhook_demand, track_force


@njit(cache=True)
def _steps(v, currents, dt, params):
    z = 0.0
    for k in range(v.size):
        z = bouc_wen_step(0.0, v[k], z, currents[k], dt, params)
    return z


@njit(cache=True)
def _inverse_calls(x, net):
    acc = 0.0
    for k in range(x.size):
        acc += inverse_current(x[k], x[k], 1e3 * x[k], 1.0, net)
    return acc


@njit(cache=True)
def _inverse_slot_calls(x, net, slots):
    """The controller's use: the four slots of a sample at once, into preallocated scratch."""
    inputs = np.empty((4, slots))
    work, out = scratch(net, slots), np.empty(slots)
    acc = 0.0
    for k in range(x.size):
        for i in range(slots):
            inputs[0, i], inputs[1, i], inputs[2, i], inputs[3, i] = x[k], x[k] * (i + 1), 1e3 * x[k], 1.0
        inverse_currents_into(inputs, net, work, out)
        acc += out[0]
    return acc


def _per_call(fn, *args, count):
    fn(*args)
    start = time.perf_counter()
    fn(*args)
    return (time.perf_counter() - start) / count


def main():
    rng = np.random.default_rng(0)
    params = compile_damper(BoucWenDamper.paper())
    n = 1_000_000
    currents = rng.uniform(0.0, 2.5, n)
    for label, rms_v in (("0.05 m/s", 0.05), ("0.5 m/s", 0.5)):
        cost = _per_call(_steps, rng.normal(0.0, rms_v, n), currents, 5e-3, params, count=n)
        print(f"bouc_wen_step, dt 5 ms, rms velocity {label}: {cost * 1e9:.0f} ns/call")
    rec = synthetic_record(BoucWenDamper.paper(), duration=20.0, fs=1000.0, noise=0.0, seed=1)
    start = time.perf_counter()
    simulate_loop(BoucWenDamper.paper(), rec.t, rec.x, rec.v, rec.control)
    print(f"simulate_loop: {(time.perf_counter() - start) / rec.n_samples * 1e9:.0f} ns/sample")
    for form in ("linear", "table"):
        noisy = synthetic_record(BoucWenDamper.paper(), duration=20.0, fs=1000.0, noise=0.02, seed=1)
        result = fit_bouc_wen(noisy, law_form=form, table_nodes=4)
        print(f"fit ({form}) of the paper damper, 20 s at 1 kHz, 2 % noise: {result.elapsed_s:.1f} s, "
              f"NRMSE fit {result.nrmse_fit:.4f}, validation {result.nrmse_validation:.4f}, "
              f"{result.n_evaluations} evaluations")
    model = InverseModel(weights=tuple(rng.normal(0, 1, n_weights((4, 4, 16, 1)))))
    cost = _per_call(_inverse_calls, rng.normal(0, 0.01, n), compile_inverse(model), count=n)
    print(f"inverse_current: {cost * 1e9:.0f} ns/call")
    cost = _per_call(_inverse_slot_calls, rng.normal(0, 0.01, n), compile_inverse(model), 4, count=n)
    print(f"inverse_currents_into, four slots at once (a controller sample): {cost * 1e9:.0f} ns/call")
    trained = train_inverse_for(BoucWenDamper.paper())
    print(f"train_inverse_for (defaults): {trained.elapsed_s:.1f} s, rms validation {trained.rms_validation:.3f} A "
          f"({trained.relative_validation:.1%})")
    for clip in ("state", "envelope", "none"):
        metrics = track_force(BoucWenDamper.paper(), trained.model, *skyhook_demand(), clip=clip).metrics()
        print("track_force, sky-hook demand: " + ", ".join(f"{k} {v:.3f}" if isinstance(v, float) else f"{k} {v}"
                                                          for k, v in metrics.items()))
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "big.csv"
        t = np.arange(1_000_000) * 1e-3
        data = np.column_stack([t, 5 * np.sin(t), 2 * np.cos(t), np.full_like(t, 1.5)])
        np.savetxt(path, data, delimiter=";", fmt="%.6f", header="t;x;F;I", comments="")
        start = time.perf_counter()
        read_rig_record(path, time="t", displacement="x", force="F", control="I", length_unit="mm",
                        force_unit="kN", control_kind="current")
        print(f"read_rig_record, 10^6 rows, derived velocity: {time.perf_counter() - start:.2f} s")


if __name__ == "__main__":
    main()
