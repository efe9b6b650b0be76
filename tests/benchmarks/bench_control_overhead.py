"""Benchmark (not a test): where a controlled run's extra time goes, against the passive run of
``semirail bench`` (CRH380A, 300 km/h, German low disturbance, 20 s, rigid rails, Verlet), each the
fastest of three runs of the time loop:

    passive            the car's own dampers at the automatic step (0.625 ms)
    passive-low (MR)   the MR damper held at its lowest current: the Bouc–Wen damper in the rhs and the
                       controller's 1 kHz samples without the inverse model (more steps: at 0 A the
                       hysteresis relaxes fast enough to split some, core.sim.run)
    SH-ADD MR          the benchmark's controlled case: controller, inverse model, coil lag, Bouc–Wen
    SH-ADD MR 400 Hz   the same controller sampling at 400 Hz (the inverse model's I(k−1) one sample
                       back is then off its training; only the cost is of interest here)

From the two SH-ADD lines: the cost of one controller sample (four slots) and the part of the
overhead that does not scale with the sampling rate.

Run: python tests/benchmarks/bench_control_overhead.py
"""

from __future__ import annotations

import dataclasses

from core.contact import build_contact_table
from core.control import ControlSettings
from core.control.defaults import default_inverse
from core.sim.run import Controller, RunSettings, simulate
from core.sim.track_support import TrackSupport
from core.vehicle import VehicleDescription


def main() -> None:
    car = VehicleDescription.crh380a()
    base = RunSettings(speed=300 / 3.6, duration=20.0, settling_time=2.0, track_support=TrackSupport.rigid())
    table = build_contact_table(car.wheel_rail)
    delays = dict(tau1=0.02, tau2=0.01)
    slow = dataclasses.replace(default_inverse(1000.0), sample_rate=400.0)
    cases = (("passive", None),
             ("passive-low (MR)", Controller(ControlSettings(strategy="passive-low", damper="mr"))),
             ("SH-ADD MR", Controller(ControlSettings(strategy="sh-add", damper="mr", **delays))),
             ("SH-ADD MR 400 Hz", Controller(ControlSettings(strategy="sh-add", damper="mr", rate=400.0, **delays),
                                             inverse=slow)))
    times, steps = {name: [] for name, _ in cases}, {}
    for name, controller in cases:
        simulate(car, base, table=table, controller=controller)  # compile or load the kernels
    for _ in range(7):  # interleaved, the fastest of seven each: a shared machine's noise hits all alike
        for name, controller in cases:
            run = simulate(car, base, table=table, controller=controller)
            times[name].append(run.wall_time_s)
            steps[name] = (run.steps, run.status)
    best = {name: min(t) for name, t in times.items()}
    for name, _ in cases:
        print(f"{name:18s} {best[name]:.4f} s  {steps[name][0]} steps  ×{best[name] / best['passive']:.2f}  "
              f"{steps[name][1]}")
    per_sample = (best["SH-ADD MR"] - best["SH-ADD MR 400 Hz"]) / (base.duration * (1000.0 - 400.0))
    fixed = best["SH-ADD MR"] - base.duration * 1000.0 * per_sample
    print(f"one controller sample {per_sample * 1e6:.2f} µs; without the samples ×{fixed / best['passive']:.2f}; "
          f"controlled_overhead {best['SH-ADD MR'] / best['passive']:.2f}")


if __name__ == "__main__":
    main()
