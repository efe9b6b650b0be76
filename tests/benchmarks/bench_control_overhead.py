"""Benchmark (not a test): where a controlled run's extra time goes, against the passive run of
``semirail bench`` (CRH380A, 300 km/h, German low disturbance, 20 s, rigid rails, Verlet), each the
fastest of three runs of the time loop:

    passive            the car's own dampers at the automatic step (0.625 ms)
    passive, 0.5 ms    the same at the controlled runs' step (a whole number of steps per 1 kHz sample)
    passive-low (MR)   the MR damper held at its lowest current: the Bouc–Wen damper in the rhs, no control
    SH-ADD MR          the benchmark's controlled case: controller, inverse model, coil lag, Bouc–Wen

The ratios between consecutive lines split ``controlled_overhead`` into the step, the MR damper and the
controller with its inverse model.

Run: python tests/benchmarks/bench_control_overhead.py
"""

from __future__ import annotations

import dataclasses

from core.contact import build_contact_table
from core.control import ControlSettings
from core.sim.run import Controller, RunSettings, simulate
from core.sim.track_support import TrackSupport
from core.vehicle import VehicleDescription


def main() -> None:
    car = VehicleDescription.crh380a()
    base = RunSettings(speed=300 / 3.6, duration=20.0, settling_time=2.0, track_support=TrackSupport.rigid())
    table = build_contact_table(car.wheel_rail)
    delays = dict(tau1=0.02, tau2=0.01)
    cases = (("passive", base, None),
             ("passive, 0.5 ms", dataclasses.replace(base, dt=0.0005), None),
             ("passive-low (MR)", base, Controller(ControlSettings(strategy="passive-low", damper="mr"))),
             ("SH-ADD MR", base, Controller(ControlSettings(strategy="sh-add", damper="mr", **delays))))
    times = {}
    for name, settings, controller in cases:
        simulate(car, settings, table=table, controller=controller)  # compile or load the kernels
        runs = [simulate(car, settings, table=table, controller=controller) for _ in range(3)]
        times[name] = min(r.wall_time_s for r in runs)
        print(f"{name:18s} {times[name]:.4f} s  {runs[0].steps} steps  ×{times[name] / times['passive']:.2f}  "
              f"{runs[0].status}" + (f" at {runs[0].event_time:.2f} s" if runs[0].status != "ok" else ""))
    print(f"step ×{times['passive, 0.5 ms'] / times['passive']:.2f}, MR damper "
          f"×{times['passive-low (MR)'] / times['passive, 0.5 ms']:.2f}, controller and inverse "
          f"×{times['SH-ADD MR'] / times['passive-low (MR)']:.2f}: controlled_overhead "
          f"{times['SH-ADD MR'] / times['passive']:.2f}")


if __name__ == "__main__":
    main()
