"""``semirail study``: sweeps of controlled runs, stored case by case in an HDF5 file, resumable.

    semirail study delay-map [--project P.h5] [--speeds 250,300,350] [--strategies sh,sh-add]
                   [--tau1 0:200:10] [--tau2 0:200:10] [--seeds N|LIST] [common options] --out STUDY.h5
    semirail study speed-sweep [--speeds 200:450:25]
                   [--strategies passive,passive-low,passive-high,sh,add,sh-add] [--seeds N|LIST] … --out STUDY.h5
    semirail study seeds --seeds N|LIST [--speed 300] [--strategy sh-add] [common options] --out STUDY.h5
    semirail study sweep --param control.c_max=2e4:1e5:2e4 [--param2 PATH=VALUES] [--speed 300]
                   [--strategy sh-add] [--seeds N|LIST] [common options] --out STUDY.h5
    semirail study summary STUDY.h5                 (also: study show)
    semirail study export STUDY.h5 --csv DIR
    semirail study report STUDY.h5 --out REPORT.pdf
    common options: [--duration 20] [--settling 2] [--rails rigid|flexible] [--damper mr|ideal]
                    [--reference passive|passive-low|passive-high] [--workers N] [--processes]
                    [--scheduler ADDRESS|local] [--resume] [--name NAME]

Where a study is stored. ``--out STUDY.h5`` writes a study file: a project file holding the inputs
(vehicle, track, damper, inverse model: those of ``--project``, or a new project's defaults) and the
study's cases. The file must not exist yet, unless ``--resume`` is given: then the study it holds
continues on the file's own inputs, and only the missing cases run. Instead of ``--out``,
``--project P.h5 --name NAME`` appends the study to that project's results area; given again, the
same command resumes it. Either way every finished case is on disk at once, so an interrupted study
(Ctrl+C, a crash, kill -9) loses at most the cases in flight. ``summary``, ``export`` and ``report``
read a study file (or ``--project P.h5 --name NAME``); ``--name`` picks one of several studies.

Speeds in km/h, delays in ms, lists as "a,b,c" or "start:stop:step" (stop included). ``--seeds N``
(a single whole number) runs N irregularity seeds from the project's seed on; a list names them
("3,4,9", "1:10": the stop included, step 1). A progress bar with cases done, failed and the ETA goes
to stderr; the JSON to stdout.
"""

from __future__ import annotations

import dataclasses
import sys
from pathlib import Path

import numpy as np

from app.commands._common import CliError, existing_file, output_file, print_json
from core.control import REALISATIONS, REFERENCES, STRATEGIES, ControlSettings
from core.errors import InputError
from core.project import load_project
from core.sim.track_support import TrackSupport
from core.studies import delay_map as maps
from core.studies import sweep

KMH = 1 / 3.6


def register(subparsers) -> None:
    """Add ``study`` and its subcommands."""
    study = subparsers.add_parser("study", help="sweeps of controlled runs (delay maps, speed sweeps, seeds, "
                                                "parameters), stored in the project and resumable",
                                  description=__doc__.split("\n\n")[0])
    sub = study.add_subparsers(dest="study_command", metavar="KIND")

    p = sub.add_parser("delay-map", help="tau1 x tau2 x speeds x strategies (the paper's Sec. 5)")
    _common(p)
    p.add_argument("--speeds", default="250,300,350", metavar="KMH_LIST", help="speeds [km/h] (default 250,300,350)")
    p.add_argument("--strategies", default="sh,sh-add", metavar="LIST", help="strategies (default sh,sh-add)")
    p.add_argument("--tau1", default="0:200:10", metavar="MS_LIST", help="collection delays [ms] (default 0:200:10)")
    p.add_argument("--tau2", default="0:200:10", metavar="MS_LIST", help="execution delays [ms] (default 0:200:10)")
    _seeds_option(p)
    p.set_defaults(func=run_delay_map)

    p = sub.add_parser("speed-sweep", help="W against speed for several strategies (Fig. 19)")
    _common(p)
    p.add_argument("--speeds", default="200:450:25", metavar="KMH_LIST", help="speeds [km/h] (default 200:450:25)")
    p.add_argument("--strategies", default="passive,passive-low,passive-high,sh,add,sh-add", metavar="LIST",
                   help="strategies (default: all but ground-hook)")
    _seeds_option(p)
    p.set_defaults(func=run_speed_sweep)

    p = sub.add_parser("seeds", help="one case on several irregularity seeds")
    _common(p)
    _one_case_options(p)
    _seeds_option(p, required=True)
    p.set_defaults(func=run_seeds)

    p = sub.add_parser("sweep", help="one or two numeric parameters of the controller, run or vehicle")
    _common(p)
    _one_case_options(p)
    p.add_argument("--param", required=True, metavar="PATH=VALUES",
                   help="e.g. control.c_max=2e4:1e5:2e4 or vehicle.lateral_damper_1.device.c_low=1e4,2e4 (SI)")
    p.add_argument("--param2", metavar="PATH=VALUES", help="a second parameter (a two-parameter sweep)")
    _seeds_option(p)
    p.set_defaults(func=run_parameter_sweep)

    p = sub.add_parser("summary", aliases=["show"],
                       help="a stored study's results (JSON): cases done; per strategy and speed of a delay map R, "
                            "the boundary, the effective area, the permissible delays, the improvements")
    _stored_study_options(p)
    p.set_defaults(func=run_summary)

    p = sub.add_parser("export", help="a stored delay map's matrices and boundary curves as CSV files")
    _stored_study_options(p)
    p.add_argument("--csv", required=True, metavar="DIR", help="folder for the CSV files (made if missing; its "
                                                               "parent must exist)")
    p.set_defaults(func=run_export)

    p = sub.add_parser("report", help="a stored study's report: one PDF with its definition, summary and views")
    _stored_study_options(p)
    p.add_argument("--out", required=True, metavar="REPORT.pdf", help="the PDF to write")
    p.set_defaults(func=run_report)


def _stored_study_options(p) -> None:
    p.add_argument("study_file", nargs="?", metavar="STUDY.h5", help="the study file (or --project)")
    p.add_argument("--project", metavar="P.h5", help="a project file holding the study (instead of STUDY.h5)")
    p.add_argument("--name", help="which study of the file (needed when it holds several)")


def _common(p) -> None:
    p.add_argument("--out", metavar="STUDY.h5", help="the study file to write: the inputs and every case (must "
                                                     "not exist, unless --resume)")
    p.add_argument("--resume", action="store_true", help="continue the study in the existing --out file: only the "
                                                         "missing cases run, on the file's own inputs")
    p.add_argument("--project", metavar="P.h5", help="the inputs: vehicle, track, damper (default: a new project's "
                                                     "defaults); without --out, the study is appended to this file")
    p.add_argument("--name", help="the study's name (letters, digits, '_', '.', '-'; default: its kind); "
                                  "required with --project and no --out")
    p.add_argument("--duration", type=float, default=20.0, metavar="S", help="simulated time per case (default 20 s)")
    p.add_argument("--settling", type=float, default=2.0, metavar="S", help="settling time (default 2 s)")
    p.add_argument("--rails", choices=("rigid", "flexible"), default="rigid",
                   help="rigid (default: the ride studies' configuration) or flexible")
    p.add_argument("--damper", choices=REALISATIONS, default="mr", help="mr (default) or ideal")
    p.add_argument("--reference", choices=REFERENCES, default="passive", help="what improvements are measured "
                                                                             "against (default passive)")
    p.add_argument("--workers", type=int, metavar="N", help="parallel cases (default: one per core)")
    p.add_argument("--processes", action="store_true",
                   help="run the cases on worker processes instead of threads (no sharing of Python's "
                        "interpreter between cases; the same stored results)")
    p.add_argument("--scheduler", metavar="ADDRESS|local",
                   help="run on a Dask cluster at ADDRESS (or 'local': a LocalCluster here); needs semirail[dask]")


def _seeds_option(p, required: bool = False) -> None:
    p.add_argument("--seeds", default=None if required else "1", required=required, metavar="N|LIST",
                   help="N irregularity seeds from the project's seed on, or a list (3,4,9 or 1:10)"
                        + ("" if required else " (default 1: the project's seed)"))


def _one_case_options(p) -> None:
    p.add_argument("--speed", type=float, default=300.0, metavar="KMH", help="speed [km/h] (default 300)")
    p.add_argument("--strategy", choices=STRATEGIES, default="sh-add", help="strategy (default sh-add)")
    p.add_argument("--tau1", type=float, default=0.0, metavar="MS", help="collection delay [ms] (default 0)")
    p.add_argument("--tau2", type=float, default=0.0, metavar="MS", help="execution delay [ms] (default 0)")


def parse_values(option: str, text: str, scale: float = 1.0) -> tuple[float, ...]:
    """Numbers from "a,b,c" or "start:stop:step" (stop included), times ``scale``; CliError naming the
    option otherwise."""
    try:
        if ":" in text:
            start, stop, step = (float(p) for p in text.split(":"))
            return grid_values(start, stop, step, scale)
        values = [float(p) for p in text.split(",") if p.strip()]
    except ValueError:
        raise CliError(f"{option}: expected numbers as 'a,b,c' or 'start:stop:step', got {text!r}") from None
    if not values:
        raise CliError(f"{option}: no values in {text!r}")
    return tuple(round(v * scale, 12) for v in values)


def grid_values(start: float, stop: float, step: float, scale: float = 1.0) -> tuple[float, ...]:
    """start, start + step, … up to stop (included), times ``scale``, rounded to 12 decimals: a grid typed
    in the GUI and the same one on the command line give the same values and so the same case keys.
    ValueError for a step that is not positive or a stop before the start."""
    if not step > 0 or stop < start:
        raise ValueError(f"grid {start:g}:{stop:g}:{step:g}: the step must be positive and the stop not "
                         f"before the start")
    count = int(np.floor((stop - start) / step + 1e-9)) + 1
    return tuple(round((start + i * step) * scale, 12) for i in range(count))


def _names(option: str, text: str, allowed) -> tuple[str, ...]:
    names = tuple(n.strip() for n in text.split(",") if n.strip())
    bad = [n for n in names if n not in allowed]
    if bad or not names:
        raise CliError(f"{option}: {', '.join(bad) or 'nothing'} not in {', '.join(allowed)}")
    return names


def _base(args, project) -> dict:
    """The base run and controller of every case, from the project and the options."""
    if not args.duration > args.settling + 18.0 - 1e-9:
        raise CliError(f"--duration ({args.duration:g} s) must leave one 18 s ride-index section after --settling "
                       f"({args.settling:g} s)")
    try:
        run = study_run(project, args.duration, args.settling, rigid=args.rails == "rigid")
        control = ControlSettings(damper=args.damper)
    except InputError as exc:
        raise CliError(str(exc)) from None
    return {"run": run, "control": control, "reference": args.reference}


def study_run(project, duration: float, settling: float, rigid: bool):
    """The base RunSettings of a study's cases: ``duration`` and ``settling`` [s], the project's
    irregularity on a straight track long enough for the fastest case, rigid rails or the flexible track
    (the same for the GUI's studies, so either can resume a study the other began)."""
    from core.sim.run import RunSettings
    from core.track import TrackLayout

    return RunSettings(duration=duration, settling_time=settling, irregularity=project.irregularity,
                       layout=TrackLayout.straight(max(20000.0, 130.0 * duration + 1000.0)),
                       track_support=TrackSupport.rigid() if rigid else TrackSupport())


def _seeds(text: str, first_seed: int) -> tuple[int, ...]:
    """--seeds: N (a single whole number) seeds from ``first_seed`` on, or a list ("3,4,9"; "1:10" and
    "1:10:2" with the stop included)."""
    text = text.strip()
    if text.isdigit():
        if int(text) < 1:
            raise CliError("--seeds: at least one seed (N ≥ 1), got 0")
        return tuple(range(first_seed, first_seed + int(text)))
    values = parse_values("--seeds", text + ":1" if text.count(":") == 1 else text)
    if any(v != int(v) or v < 0 for v in values):
        raise CliError(f"--seeds: seeds are whole numbers ≥ 0, got {text!r}")
    return tuple(int(v) for v in values)


@dataclasses.dataclass
class _Target:
    """Where a study's cases go: ``path`` (a study file or the project), the study's ``name``, the
    inputs ``project``, and whether the study file is new (written once the study is known to be good)."""

    path: Path
    name: str
    project: object
    new_file: bool = False


def _target(args, kind: str) -> _Target:
    from core.project import new_project

    if args.out is None:
        if args.resume and args.project is None:
            raise CliError("--resume: give the study file to continue as --out STUDY.h5")
        if args.project is None or args.name is None:
            raise CliError("give --out STUDY.h5 (a study file), or --project P.h5 with --name NAME (the study "
                           "appended to that project)")
        return _Target(Path(args.project), args.name, load_project(existing_file("--project", args.project)))
    out = Path(args.out)
    name = args.name or kind
    if out.exists():
        if not args.resume:
            raise CliError(f"--out: {out} exists; --resume continues the study it holds, or choose another file")
        return _Target(out, name, load_project(existing_file("--out", args.out)))
    if args.resume:
        raise CliError(f"--resume: {out} does not exist (nothing to resume); leave out --resume to start the study")
    output_file("--out", args.out)
    project = load_project(existing_file("--project", args.project)) if args.project else new_project()
    return _Target(out, name, project, new_file=True)


def run_delay_map(args) -> int:
    target = _target(args, "delay-map")
    study = sweep.delay_map(target.name, parse_values("--speeds", args.speeds, KMH),
                            _names("--strategies", args.strategies, STRATEGIES[1:]),
                            parse_values("--tau1", args.tau1, 1e-3), parse_values("--tau2", args.tau2, 1e-3),
                            _seeds(args.seeds, target.project.irregularity.seed), **_base(args, target.project))
    return _run(args, study, target)


def run_speed_sweep(args) -> int:
    target = _target(args, "speed-sweep")
    study = sweep.speed_sweep(target.name, parse_values("--speeds", args.speeds, KMH),
                              _names("--strategies", args.strategies, STRATEGIES),
                              _seeds(args.seeds, target.project.irregularity.seed), **_base(args, target.project))
    return _run(args, study, target)


def _with_case(args, base: dict) -> dict:
    run = dataclasses.replace(base["run"], speed=args.speed * KMH)
    try:
        control = dataclasses.replace(base["control"], strategy=args.strategy, tau1=args.tau1 * 1e-3,
                                      tau2=args.tau2 * 1e-3)
    except InputError as exc:
        raise CliError(str(exc)) from None
    return base | {"run": run, "control": control}


def run_seeds(args) -> int:
    target = _target(args, "seed-ensemble")
    study = sweep.seed_ensemble(target.name, _seeds(args.seeds, target.project.irregularity.seed),
                                **_with_case(args, _base(args, target.project)))
    return _run(args, study, target)


def run_parameter_sweep(args) -> int:
    target = _target(args, "parameter-sweep")
    parameters = []
    for option, text in (("--param", args.param), ("--param2", args.param2)):
        if text is None:
            continue
        path, _, values = text.partition("=")
        if not path or not values:
            raise CliError(f"{option}: expected PATH=VALUES, got {text!r}")
        parameters.append((path.strip(), parse_values(option, values)))
    study = sweep.parameter_sweep(target.name, parameters, _seeds(args.seeds, target.project.irregularity.seed),
                                  **_with_case(args, _base(args, target.project)))
    return _run(args, study, target)


def _run(args, study, target: _Target) -> int:
    from core.project import save_project
    from core.project.results_store import list_studies

    if args.processes and args.scheduler:
        raise CliError("--processes and --scheduler: choose one (a Dask cluster runs its own processes)")
    executor = f"dask:{args.scheduler}" if args.scheduler else "processes" if args.processes else "local"
    if args.workers is not None and args.workers < 1:
        raise CliError(f"--workers must be at least 1, got {args.workers}")
    project = target.project
    trained = project.damper.inverse.model if project.damper.inverse is not None else None
    if target.new_file:
        save_project(project, target.path)
    bar = _ProgressBar()
    try:
        report = sweep.run_study(study, target.path, project.vehicle, damper=project.damper.model,
                                 trained_inverse=trained, executor=executor, workers=args.workers, progress=bar)
    except KeyboardInterrupt:
        bar.close()
        again = "add --resume to the same command" if args.out and not args.resume else "run the same command"
        print(f"semirail study: interrupted; the finished cases are stored in {target.path}: {again} to resume",
              file=sys.stderr)
        return 130
    except InputError:
        if target.new_file and not list_studies(target.path):  # refused before any case: no file left behind
            target.path.unlink()
        raise
    bar.close()
    print_json({"study": study.name, "kind": study.kind, "file": str(target.path), **report})
    return 0


class _ProgressBar:
    """A one-line progress bar on stderr: cases done of total, failed, ETA."""

    def __call__(self, p: sweep.Progress) -> None:
        width = 30
        filled = int(round(width * p.fraction))
        eta = f"{p.eta_s:5.0f} s" if p.eta_s == p.eta_s else "    ?"
        sys.stderr.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {p.done + p.skipped}/{p.total} cases, "
                         f"{p.failed} failed, ETA {eta}")
        sys.stderr.flush()

    def close(self) -> None:
        sys.stderr.write("\n")
        sys.stderr.flush()


def _stored(args) -> tuple[Path, str]:
    """The file and the study that summary, export and report read."""
    from core.project.results_store import list_studies

    if (args.study_file is None) == (args.project is None):
        raise CliError("give the study file (STUDY.h5) or --project P.h5, one of them")
    option, text = ("STUDY.h5", args.study_file) if args.study_file is not None else ("--project", args.project)
    path = existing_file(option, text)
    if args.name is not None:
        return path, args.name
    names = list_studies(path)
    if len(names) != 1:
        raise CliError(f"{path}: {'holds no study' if not names else 'holds several studies'}"
                       f"{': ' + ', '.join(names) if names else ''}; " + ("pick one with --name" if names else
                                                                          "run one with semirail study delay-map"))
    return path, names[0]


def run_summary(args) -> int:
    path, name = _stored(args)
    stored = sweep.load_study(path, name)
    failed = sum(s != "ok" for s in stored.status)
    head = {"study": name, "kind": stored.definition.get("kind"), "file": str(path),
            "cases_total": stored.cases_total, "cases_done": len(stored.keys), "cases_failed": failed,
            "reference": stored.definition.get("reference")}
    if stored.definition.get("kind") != "delay-map":
        print_json(head | {"cases": _case_rows(stored)})
        return 0
    print_json(head | {"results": [_map_summary(m) for m in maps.delay_maps(stored)]})
    return 0


def _map_summary(m) -> dict:
    """One strategy at one speed of a delay map, as the summary JSON gives it (times in ms)."""
    grid_area = float((m.tau1[-1] - m.tau1[0]) * (m.tau2[-1] - m.tau2[0]))
    permissible = {f"tau2_{t2 * 1e3:g}": m.permissible[f"tau1_at_tau2={t2 * 1e3:g}ms"]
                   for t2 in maps.PERMISSIBLE_TAU2 if f"tau1_at_tau2={t2 * 1e3:g}ms" in m.permissible}
    tau2_value, tau2_at_least = m.permissible["tau2_at_tau1=0ms"]
    shown = {"speed_kmh": round(m.speed / KMH, 6), "strategy": m.strategy, "seeds": m.seeds,
             "failed_cases": m.failed, "reference_W": m.W_ref, "reference_W_half_width": m.W_ref_half_width,
             "tau1_ms": _ms(m.tau1), "tau2_ms": _ms(m.tau2), "R": _rows(m.R),
             "improvement_at_zero": m.improvement.get((0.0, 0.0)),
             "improvement": {f"tau1={t1 * 1e3:g}ms,tau2={t2 * 1e3:g}ms": g for (t1, t2), g in m.improvement.items()},
             "effective_area_ms2": m.area * 1e6,
             "effective_share": min(1.0, m.area / grid_area) if grid_area > 0 else None,
             "permissible_tau1_ms": {k: v * 1e3 for k, (v, _) in permissible.items()},
             "permissible_tau2_ms_at_tau1_0": tau2_value * 1e3,
             "permissible_at_least": {**{f"tau1_{k}": flag for k, (_, flag) in permissible.items()},
                                      "tau2_tau1_0": tau2_at_least},
             "boundary": [point for line in m.boundary_lines for point in _points_ms(line)],
             "boundary_lines": [_points_ms(line) for line in m.boundary_lines]}
    if m.seeds > 1:
        shown["R_half_width"] = _rows(m.R_half_width)
        shown["effective_area_band_ms2"] = [a * 1e6 for a in m.area_band]
    return shown


def _points_ms(line) -> list:
    return [[round(float(a) * 1e3, 9), round(float(b) * 1e3, 9)] for a, b in line]


def _case_rows(stored) -> list:
    """Every stored case of a study other than a delay map: its axis values, status and W per point."""
    v = stored.values
    rows = []
    for r, status in enumerate(stored.status):
        rows.append({"strategy": STRATEGIES[int(v["strategy"][r])], "speed_kmh": round(float(v["speed"][r]) / KMH, 6),
                     "seed": int(v["seed"][r]), "tau1_ms": float(v["tau1"][r]) * 1e3,
                     "tau2_ms": float(v["tau2"][r]) * 1e3,
                     "parameters": [float(a) for a in v["axes"][r] if np.isfinite(a)], "status": status,
                     "W_lateral": [float(w) if np.isfinite(w) else None for w in v["W_lateral"][r]],
                     "W_vertical": [float(w) if np.isfinite(w) else None for w in v["W_vertical"][r]]})
    return rows


def _ms(values) -> list:
    return [round(float(v) * 1e3, 9) for v in values]


def _rows(matrix) -> list:
    """Rows of a matrix as lists, NaN (a case not run or not ok) as None."""
    return [[float(v) if np.isfinite(v) else None for v in row] for row in matrix]


def run_export(args) -> int:
    path, name = _stored(args)
    stored = sweep.load_study(path, name)
    folder = Path(args.csv)
    if folder.exists() and not folder.is_dir():
        raise CliError(f"--csv: {folder} is a file, not a folder")
    if not folder.parent.is_dir():
        raise CliError(f"--csv: the folder {folder.parent} does not exist")
    folder.mkdir(exist_ok=True)
    written = []
    for m in maps.delay_maps(stored):
        stem = f"{name}_{m.strategy}_{round(m.speed / KMH, 6):g}kmh"
        header = "tau1_ms \\ tau2_ms," + ",".join(f"{v:g}" for v in _ms(m.tau2))
        for what, matrix, unit in (("R", m.R, "W [-]"),
                                   ("improvement", (m.W_ref - m.R) / m.W_ref, "(W_ref - W) / W_ref [-]")):
            target = folder / f"{stem}_{what}.csv"
            lines = [f"# {name}: {m.strategy} at {round(m.speed / KMH, 6):g} km/h, {unit}; rows tau1, "
                     f"columns tau2; W_ref = {m.W_ref:.6g}", header]
            lines += [f"{t1:g}," + ",".join("" if not np.isfinite(v) else f"{v:.9g}" for v in row)
                      for t1, row in zip(_ms(m.tau1), matrix)]
            target.write_text("\n".join(lines) + "\n", encoding="utf-8")
            written.append(str(target))
        target = folder / f"{stem}_boundary.csv"
        lines = [f"# {name}: {m.strategy} at {round(m.speed / KMH, 6):g} km/h, where R = W_ref: line segments "
                 f"from (tau1_a, tau2_a) to (tau1_b, tau2_b)", "tau1_a_ms,tau2_a_ms,tau1_b_ms,tau2_b_ms"]
        lines += [",".join(f"{v:.6f}" for v in _ms(segment)) for segment in m.boundary]
        target.write_text("\n".join(lines) + "\n", encoding="utf-8")
        written.append(str(target))
    print_json({"study": name, "files": written})
    return 0


def run_report(args) -> int:
    from app.gui.pages.study_report import write_report  # matplotlib only: no Qt

    path, name = _stored(args)
    stored = sweep.load_study(path, name)
    try:
        pages = write_report(args.out, stored, maps_of(stored))
    except InputError as exc:
        raise CliError(f"--out: {exc}") from None
    print_json({"study": name, "report": str(args.out), "pages": pages, "bytes": Path(args.out).stat().st_size})
    return 0


def maps_of(stored) -> list:
    """The delay maps of a stored delay-map study (none for other kinds)."""
    return maps.delay_maps(stored) if stored.definition.get("kind") == "delay-map" else []
