"""``semirail bench``: the engine against SciPy's solve_ivp on the same passive case; ``--study``: the
study engine's throughput.

    semirail bench [--quick]
    semirail bench --study [--quick] [--workers N]

The case: the CRH380A-type car at 300 km/h on German low-disturbance track, 20 s (2 s with
``--quick``), on rigid rails — the configuration of the ride studies (ride index vs speed, the
delay sweeps): their ride index is that of the flexible track within 0.2 %, at a quarter of the cost.
Timed, compilation excluded, one core; each engine timing is the fastest of ENGINE_REPEATS (5) runs,
interleaved, so that a shared machine's slow moments neither hit one case alone nor enter a ratio:

- the engine: its fixed-step time loop compiled into one numba call, with its default scheme
  (velocity Verlet, core.sim.run); ``engine_rk4_s`` the same with RK4;
- ``scipy_s``: a plain SciPy implementation of the same model — ``solve_ivp`` (RK45 at its default
  tolerances) calling the same right-hand side source run by the Python interpreter
  (core.sim.reference.interpreted_rhs), as one would write it without a compiler;
- ``scipy_numba_rhs_s``: ``solve_ivp`` calling the engine's compiled right-hand side, which isolates
  what the fixed-step loop gains over SciPy's adaptive Python-level integrator;
- ``engine_flexible_s``: the engine on the flexible track (the default of single runs and curves);
- ``engine_controlled_s``: the same case controlled (SH-ADD with adaptive α, the MR damper through its
  inverse model, τ1 = 20 ms, τ2 = 10 ms, the controller at 1 kHz), and ``controlled_overhead`` =
  engine_controlled_s / engine_s: what the controller costs — its 20 000 samples (sensors, strategy,
  inverse model, the damper's laws at each new current) and the Bouc–Wen damper in the right-hand
  side — at the passive run's step (the controller samples between steps, core.sim.run).

Prints one JSON object with ``engine_s``, ``scipy_s``, ``speedup`` (scipy_s / engine_s) and
``realtime_factor`` (simulated seconds per wall-clock second of the engine), the other timings, and
the largest difference of the engine's and the references' leading-wheelset lateral displacement.

``--study``: a delay map of the paper's kind at 300 km/h — SH and SH-ADD × τ1 = 0:200:10 ms at τ2 = 0,
20 s rigid, the MR damper (42 cases and the passive reference) — on ``--workers`` local threads (one
per core by default) in a scratch project of the default car. First one case alone (compiling the
kernels outside the timing) and three cases alone (their mean is ``single_case_s``), then the study. Prints ``cases``, ``wall_s``, ``cases_per_s``,
``single_case_s``, ``parallel_efficiency`` (single_case_s × cases / (wall_s × workers)),
``expand_s`` (the cases' inputs and keys) and ``projected_paper_study_s`` (the paper's 2649 cases at
this rate). ``--quick``: τ1 = 0, 10 ms and 19 s runs (5 cases), a smoke test of the command.
"""

from __future__ import annotations

import dataclasses
import os
import platform
import sys

import numpy as np

from app.commands._common import CliError, print_json
from core.contact import build_contact_table
from core.sim.reference import solve_reference
from core.control import ControlSettings
from core.sim.run import Controller, RunSettings, simulate
from core.sim.track_support import TrackSupport
from core.vehicle import VehicleDescription

FULL_DURATION = 20.0   # [s] the benchmark case
QUICK_DURATION = 2.0   # [s] a smoke run of the same case
BENCH_CONTROL = ControlSettings(strategy="sh-add", damper="mr", tau1=0.02, tau2=0.01)
"""The controlled case of the issue's benchmark."""
ENGINE_REPEATS = 5
"""Each engine case is timed as the fastest of this many interleaved runs (the first loads the kernels)."""


def register(subparsers) -> None:
    """Add ``bench``."""
    bench = subparsers.add_parser("bench", help="engine vs SciPy solve_ivp on the same passive run",
                                  description=__doc__.split("\n\n")[0])
    bench.add_argument("--quick", action="store_true", help=f"{QUICK_DURATION:g} s instead of {FULL_DURATION:g} s "
                                                            "(with --study: 5 cases instead of 43)")
    bench.add_argument("--study", action="store_true", help="the study engine's throughput on a 43-case delay map")
    bench.add_argument("--workers", type=int, metavar="N", help="with --study: parallel cases (default: one per core)")
    bench.set_defaults(func=run_bench)


PAPER_STUDY_CASES = 2649
"""The paper's delay study: 3 speeds × 2 strategies × 21 × 21 delays, and a reference per speed."""


def run_bench(args) -> int:
    """Time the engine and both references on the case and print the comparison."""
    if args.study:
        return run_study_bench(args)
    if args.workers is not None:
        raise CliError("--workers goes with --study")
    duration = QUICK_DURATION if args.quick else FULL_DURATION
    vehicle = VehicleDescription.crh380a()
    settings = RunSettings(speed=300 / 3.6, duration=duration, settling_time=min(2.0, duration / 2),
                           track_support=TrackSupport.rigid())
    table = build_contact_table(vehicle.wheel_rail)
    cases = {"engine": dict(settings=settings),
             "rk4": dict(settings=dataclasses.replace(settings, integrator="rk4")),
             "flexible": dict(settings=RunSettings(speed=settings.speed, duration=duration,
                                                   settling_time=settings.settling_time)),
             "controlled": dict(settings=settings, controller=Controller(BENCH_CONTROL))}
    best = {}
    for _ in range(ENGINE_REPEATS):  # interleaved: a shared machine's slow moments hit every case alike
        for name, case in cases.items():
            run = simulate(vehicle, case["settings"], table=table, controller=case.get("controller"))
            if name not in best or run.wall_time_s < best[name].wall_time_s:
                best[name] = run
    engine, engine_rk4, flexible, controlled = best["engine"], best["rk4"], best["flexible"], best["controlled"]
    dof = engine.dof_names.index("wheelset_1.y")

    def difference(t_ref, y_ref):
        n = min(t_ref.size, engine.t.size)
        return float(np.max(np.abs(y_ref[:n, dof] - engine.q[:n, dof]))) if n else float("nan")

    print(f"bench: engine {engine.wall_time_s:.2f} s; SciPy with the compiled right-hand side …",
          file=sys.stderr, flush=True)
    t_numba, y_numba, scipy_numba_s = solve_reference(vehicle, settings, rtol=1e-3, atol=1e-6, table=table)
    print(f"bench: {scipy_numba_s:.1f} s; SciPy with the interpreted right-hand side (about "
          f"{6.5 * duration:.0f} s) …", file=sys.stderr, flush=True)
    t_plain, y_plain, scipy_s = solve_reference(vehicle, settings, rtol=1e-3, atol=1e-6, table=table,
                                                kernel="python")
    print_json({"case": f"CRH380A, 300 km/h, German low disturbance, {duration:g} s, rigid rails",
                "engine_s": engine.wall_time_s, "scipy_s": scipy_s,
                "speedup": scipy_s / engine.wall_time_s, "realtime_factor": engine.realtime_factor,
                "engine_integrator": settings.integrator, "engine_step_s": settings.step()[0],
                "engine_steps": engine.steps, "engine_rk4_s": engine_rk4.wall_time_s,
                "scipy_method": "RK45, rtol 1e-3, atol 1e-6 (solve_ivp's defaults)",
                "scipy_numba_rhs_s": scipy_numba_s, "speedup_over_scipy_numba_rhs": scipy_numba_s / engine.wall_time_s,
                "engine_flexible_s": flexible.wall_time_s, "realtime_factor_flexible": flexible.realtime_factor,
                "engine_controlled_s": controlled.wall_time_s, "engine_repeats": ENGINE_REPEATS,
                "controlled_overhead": controlled.wall_time_s / engine.wall_time_s,
                "controlled_case": "SH-ADD (adaptive alpha), MR damper with inverse model, tau1 20 ms, tau2 10 ms, 1 kHz",
                "controlled_step_s": settings.step(BENCH_CONTROL.rate)[0], "controlled_status": controlled.status,
                "max_difference_wheelset_y_m": difference(t_plain, y_plain),
                "max_difference_wheelset_y_numba_rhs_m": difference(t_numba, y_numba),
                "status": engine.status,
                "machine": f"{platform.machine()}, {os.cpu_count()} cores, {platform.python_version()}"})
    return 0


def run_study_bench(args) -> int:
    """Time the study engine on a small delay map and print its throughput."""
    import tempfile
    import time
    from pathlib import Path

    from app.commands.study import study_run
    from core.project import new_project, save_project
    from core.studies import sweep
    from core.studies.batch import default_workers

    workers = default_workers() if args.workers is None else args.workers
    if workers < 1:
        raise CliError(f"--workers must be at least 1, got {workers}")
    project = new_project()
    duration, settling, tau1 = (19.0, 1.0, (0.0, 0.01)) if args.quick else (20.0, 2.0, tuple(i * 0.01 for i in range(21)))
    study = sweep.delay_map("bench", [300 / 3.6], ["sh", "sh-add"], tau1, [0.0], [project.irregularity.seed],
                            run=study_run(project, duration, settling, rigid=True), control=ControlSettings(),
                            reference="passive")
    start = time.process_time()
    cases = sweep.case_inputs(study, project.vehicle, project.damper.model)
    expand_s = time.process_time() - start
    table = build_contact_table(project.vehicle.wheel_rail)
    sweep.run_case(cases[-1], table)  # compiles (or loads) the kernels outside the timing
    alone = [cases[1], cases[len(cases) // 2], cases[-1]]  # controlled cases at small, middle, large τ1
    start = time.perf_counter()
    status = [sweep.run_case(case, table)[0] for case in alone]
    single = (time.perf_counter() - start) / len(alone)
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "bench.h5"
        save_project(project, path)
        print(f"bench: one case {single:.2f} s; {len(cases)} cases on {workers} workers …", file=sys.stderr, flush=True)
        report = sweep.run_study(study, path, project.vehicle, damper=project.damper.model, workers=workers)
    rate = report["run"] / report["wall_s"]
    print_json({"case": f"delay map, 300 km/h, SH and SH-ADD, tau1 {len(tau1)} values at tau2 = 0, {duration:g} s, "
                        f"rigid rails, MR damper", "cases": report["run"], "failed": report["failed"],
                "workers": workers, "wall_s": report["wall_s"], "cases_per_s": rate, "single_case_s": single,
                "single_case_status": sorted(set(status)), "parallel_efficiency": single * report["run"] / (report["wall_s"] * workers),
                "expand_s": expand_s, "projected_paper_study_s": PAPER_STUDY_CASES / rate,
                "machine": f"{platform.machine()}, {os.cpu_count()} cores, {platform.python_version()}"})
    return 0
