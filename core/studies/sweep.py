"""Studies as sweeps of cases: one case model for the delay map, the strategy speed sweep, the seed
ensemble and general one- or two-parameter sweeps; resumable execution on local cores or a Dask
cluster, every finished case appended to the project's results area (core.project.results_store).

A study (``Study``) is a base case and axes. A case is the base with one value of every axis; an
axis names what it sets: "speed" [m/s], "seed", "strategy", "tau1" / "tau2" [s], or any numeric field
of the controller ("control.c_max"), of the run ("run.duration") or of a vehicle element or body
("vehicle.<name>.<field>", e.g. "vehicle.lateral_damper_1.device.c_low"). Expanding the axes gives
the cases; a new kind of study is a new set of axes, not new machinery (``delay_map``,
``speed_sweep``, ``seed_ensemble``, ``parameter_sweep``).

Keys. Every case has a stable key: the SHA-256 of everything that makes its result — the vehicle,
the run settings, the controller, the MR damper and its inverse model as they reach the engine, and
the engine's version. Two studies that need the same run share its key; a resumed study skips every
key its results area holds. The reference of a controlled case (the car's own dampers, or the MR
damper held low / high, on the same speed and seed) is a case of its own, run once and shared by
every case that needs it.

Execution. Cases run in parallel, on threads of this process (``executor="local"``: the time loop is
a nogil numba kernel; the contact table is built once and shared), on processes of this machine
(``"processes"``: each started fresh, given the table once; what a case does in Python — building its
model and track, its indices — then never holds this process's interpreter, which a GUI needs for
itself) or on a Dask cluster (``"dask:ADDRESS"``, or "dask:local" for a LocalCluster here; an optional
extra). The one writer is the calling thread: it appends each case as it finishes. A case's result
depends only on its own inputs, so the stored values are the same bit for bit whatever the executor,
the number of workers or the order in which cases finish. A run that ends early is stored with its status (its indices NaN); a case that
raises is stored as status "error".
"""

from __future__ import annotations

import dataclasses
import json
import math
import time
import multiprocessing
import os
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, ThreadPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from typing import Callable, Sequence

import numpy as np

from core import __version__
from core.control import REFERENCES, STRATEGIES, ControlSettings
from core.control.defaults import default_damper, inverse_for
from core.errors import InputError
from core.project.results_store import Column, ResultsWriter, canonical_json, key_of_canonical, read_study
from core.sim.run import MEASURING_POINTS, Controller, RunSettings, simulate
from core.sim.track_support import TrackSupport
from core.studies.summary import RAW_ONLY, summarize_run

KINDS = ("delay-map", "speed-sweep", "seed-ensemble", "parameter-sweep")
COLUMNS = (Column("strategy", "1"), Column("speed", "m/s"), Column("seed", "1"), Column("tau1", "s"), Column("tau2", "s"),
           Column("W_lateral", "1", len(MEASURING_POINTS)), Column("W_vertical", "1", len(MEASURING_POINTS)),
           Column("max_derailment", "1"), Column("max_unloading", "1"), Column("event_time", "s"),
           Column("wall_time", "s"), Column("axes", "1", 2))
"""What the results area keeps of every case (per measuring point for W, core.sim.run.MEASURING_POINTS);
"strategy" is the index in core.control.STRATEGIES (0: the car's own dampers); "axes" holds the values
of a parameter sweep's one or two parameters (NaN otherwise)."""
ERROR = "error"


@dataclass(frozen=True)
class Axis:
    """One dimension of a study: what it sets (module docstring) and its values (SI; names for
    "strategy")."""

    name: str
    values: tuple

    def __post_init__(self):
        object.__setattr__(self, "values", tuple(self.values))
        if not self.values:
            raise InputError(f"study axis {self.name!r} has no values")


@dataclass(frozen=True)
class Study:
    """A study: its kind (KINDS), a name, the base run and controller, the axes, and the reference the
    controlled cases are compared with (core.control.REFERENCES)."""

    name: str
    kind: str
    axes: tuple[Axis, ...]
    run: RunSettings = field(default_factory=lambda: RunSettings(duration=20.0, track_support=TrackSupport.rigid()))
    control: ControlSettings = field(default_factory=ControlSettings)
    reference: str = "passive"

    def __post_init__(self):
        if self.kind not in KINDS:
            raise InputError(f"study kind must be one of {', '.join(KINDS)}, got {self.kind!r}")
        if self.reference not in REFERENCES:
            raise InputError(f"study reference must be one of {', '.join(REFERENCES)}, got {self.reference!r}")
        names = [a.name for a in self.axes]
        if len(set(names)) != len(names):
            raise InputError(f"study {self.name!r}: an axis repeats ({', '.join(names)})")

    def cases(self) -> list[dict]:
        """Every case as the axis values it takes (a dict axis name → value), axes varying fastest last."""
        grids = np.meshgrid(*[np.arange(len(a.values)) for a in self.axes], indexing="ij")
        return [{a.name: a.values[int(g.flat[i])] for a, g in zip(self.axes, grids)} for i in range(grids[0].size)]

    def definition(self) -> dict:
        """The study as JSON-able data (stored with its cases)."""
        return {"name": self.name, "kind": self.kind, "reference": self.reference,
                "axes": [{"name": a.name, "values": list(a.values)} for a in self.axes],
                "run": _plain(self.run), "control": _plain(self.control), "engine": __version__}


def delay_map(name: str, speeds: Sequence[float], strategies: Sequence[str] = ("sh", "sh-add"),
              tau1: Sequence[float] = tuple(np.arange(21) * 0.01), tau2: Sequence[float] = tuple(np.arange(21) * 0.01),
              seeds: Sequence[int] = (1,), **base) -> Study:
    """The paper's time-delay study (Sec. 5): strategies × speeds [m/s] × τ1 × τ2 [s] × seeds."""
    return Study(name, "delay-map", (Axis("strategy", strategies), Axis("speed", speeds), Axis("seed", seeds),
                                     Axis("tau1", tau1), Axis("tau2", tau2)), **base)


def speed_sweep(name: str, speeds: Sequence[float], strategies: Sequence[str], seeds: Sequence[int] = (1,),
                **base) -> Study:
    """W against speed for each strategy (Fig. 19): strategies × speeds [m/s] × seeds."""
    return Study(name, "speed-sweep", (Axis("strategy", strategies), Axis("speed", speeds), Axis("seed", seeds)),
                 **base)


def seed_ensemble(name: str, seeds: Sequence[int], **base) -> Study:
    """One case (the base) on several irregularity seeds."""
    return Study(name, "seed-ensemble", (Axis("seed", seeds),), **base)


def parameter_sweep(name: str, parameters: Sequence[tuple[str, Sequence[float]]], seeds: Sequence[int] = (1,),
                    **base) -> Study:
    """One or two numeric fields (module docstring) over their values, on each seed."""
    if not 1 <= len(parameters) <= 2:
        raise InputError("a parameter sweep varies one or two parameters")
    return Study(name, "parameter-sweep", tuple(Axis(p, v) for p, v in parameters) + (Axis("seed", seeds),), **base)


# ----------------------------------------------------------------------------- cases


@dataclass(frozen=True, eq=False)
class CaseInputs:
    """Everything one run needs, with its key: the vehicle, the run settings, the controller (None: the
    car's own dampers), the axis values, and whether it is a reference run."""

    key: str
    vehicle: object
    run: RunSettings
    controller: Controller | None
    values: dict
    reference_key: str = ""


def _plain(obj):
    """A JSON-able image of a description (dataclasses, tuples, arrays, floats)."""
    if dataclasses.is_dataclass(obj):
        return {"type": type(obj).__name__, **{f.name: _plain(getattr(obj, f.name)) for f in dataclasses.fields(obj)}}
    if isinstance(obj, (tuple, list)):
        return [_plain(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return [_plain(v) for v in obj.tolist()]
    if isinstance(obj, dict):
        return {str(k): _plain(v) for k, v in obj.items()}
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else repr(obj)
    return obj


def _set_path(obj, path: Sequence[str], value):
    """``obj`` with the (nested) field at ``path`` replaced; elements and bodies of a vehicle by name."""
    head, rest = path[0], path[1:]
    if hasattr(obj, "elements") and hasattr(obj, "bodies") and not hasattr(type(obj), head):
        for group in ("elements", "bodies"):
            parts = getattr(obj, group)
            if any(p.name == head for p in parts):
                changed = tuple(_set_path(p, rest, value) if p.name == head else p for p in parts)
                return dataclasses.replace(obj, **{group: changed})
        raise InputError(f"study parameter: the vehicle has no element or body {head!r}")
    if not dataclasses.is_dataclass(obj) or head not in {f.name for f in dataclasses.fields(obj)}:
        raise InputError(f"study parameter: {type(obj).__name__} has no field {head!r}")
    if rest:
        return dataclasses.replace(obj, **{head: _set_path(getattr(obj, head), rest, value)})
    if not isinstance(getattr(obj, head), (int, float)) or isinstance(getattr(obj, head), bool):
        raise InputError(f"study parameter: {type(obj).__name__}.{head} is not a numeric field")
    return dataclasses.replace(obj, **{head: type(getattr(obj, head))(value)})


def case_inputs(study: Study, vehicle, damper=None, trained_inverse=None) -> list[CaseInputs]:
    """The study's cases and the reference runs they need, each once, references first."""
    cases, seen, memo = [], {}, {}
    for values in study.cases():
        case, reference = case_of(study, values, vehicle, damper, trained_inverse, memo)
        for item in (reference, case):
            if item.key not in seen:
                seen[item.key] = item
                cases.append(item)
        seen[case.key] = dataclasses.replace(seen[case.key], reference_key=reference.key)
    cases = [seen[c.key] for c in cases]
    return sorted(cases, key=lambda c: c.reference_key != "")  # references (no reference of their own) first


def case_of(study: Study, values: dict, vehicle, damper=None, trained_inverse=None,
            memo: dict | None = None) -> tuple[CaseInputs, CaseInputs]:
    """The case of ``study`` at the axis values ``values`` (a dict axis name → value, as Study.cases
    gives) and the reference run it is compared with; ``memo``: see ``_one_case``."""
    damper = default_damper() if damper is None else damper
    run, control, car = study.run, study.control, vehicle
    for name, value in values.items():
        if name == "speed":
            run = dataclasses.replace(run, speed=float(value))
        elif name == "seed":
            run = dataclasses.replace(run, irregularity=dataclasses.replace(run.irregularity, seed=int(value)))
        elif name in ("strategy", "tau1", "tau2"):
            control = dataclasses.replace(control, **{name: value if name == "strategy" else float(value)})
        elif name.startswith("control."):
            control = _set_path(control, name.split(".")[1:], value)
        elif name.startswith("run."):
            run = _set_path(run, name.split(".")[1:], value)
        elif name.startswith("vehicle."):
            car = _set_path(car, name.split(".")[1:], value)
        else:
            raise InputError(f"study axis {name!r}: not speed, seed, strategy, tau1, tau2, control.*, run.* "
                             f"or vehicle.*")
    reference = _one_case(car, run, control.reference(study.reference), damper, trained_inverse, {}, memo)
    return _one_case(car, run, control, damper, trained_inverse, values, memo), reference


def _one_case(vehicle, run: RunSettings, control: ControlSettings, damper, trained_inverse, values,
              memo: dict | None = None) -> CaseInputs:
    """A case's inputs and its key: content_key of {"controller": …, "engine": …, "run": …, "vehicle": …}.

    The key's canonical JSON is put together from the canonical JSON of its parts (json.dumps with
    sort_keys orders the four keys alphabetically, so the text and the key are the same as of the whole
    dict); ``memo`` keeps the text of the large parts (the vehicle, the damper, the inverse model's
    weights) by object, so a study of thousands of cases serialises them once (5.8 → under 1 ms/case)."""
    memo = {} if memo is None else memo
    controller = None
    if control.controlled:
        inverse = inverse_for(damper, trained_inverse, control.rate) if control.needs_inverse else None
        controller = Controller(control, damper, inverse)
    parts = [("controller", "null" if controller is None else "{" + ",".join((
                 f'"control":{_canonical(control)}', f'"damper":{_canonical_once(damper, memo)}',
                 f'"inverse":{_canonical_once(controller.inverse, memo)}')) + "}"),
             ("engine", _canonical(__version__)), ("run", _canonical(run)), ("vehicle", _canonical_once(vehicle, memo))]
    text = "{" + ",".join(f'"{name}":{part}' for name, part in parts) + "}"
    return CaseInputs(key_of_canonical(text), vehicle, run, controller, dict(values))


def _canonical(obj) -> str:
    """The canonical JSON of a description's plain image, as content_key writes it."""
    return canonical_json(_plain(obj))


def _canonical_once(obj, memo: dict) -> str:
    """``_canonical(obj)``, computed once per object in ``memo`` (which keeps the object, so its id stays
    its own while the memo lives)."""
    hit = memo.get(id(obj))
    if hit is None or hit[0] is not obj:
        hit = memo[id(obj)] = (obj, _canonical(obj))
    return hit[1]


# ----------------------------------------------------------------------------- running


def run_case(case: CaseInputs, table=None) -> tuple[str, dict]:
    """(status, column values) of one case (COLUMNS); status ERROR with NaN values when it raised."""
    control = case.controller.settings if case.controller is not None else None
    row = {"strategy": float(STRATEGIES.index(control.strategy)) if control else 0.0, "speed": case.run.speed, "seed": float(case.run.irregularity.seed),
           "tau1": control.tau1 if control else 0.0, "tau2": control.tau2 if control else 0.0,
           "axes": [float(v) for v in list(_numeric_axes(case.values)) + [math.nan] * 2][:2]}
    try:
        result = simulate(case.vehicle, case.run, table=table, controller=case.controller)
        summary = summarize_run(result, evaluations=RAW_ONLY)
    except Exception:  # noqa: BLE001 - kept as the case's status, the sweep goes on
        nan = [math.nan] * len(MEASURING_POINTS)
        return ERROR, row | {"W_lateral": nan, "W_vertical": nan, "max_derailment": math.nan,
                             "max_unloading": math.nan, "event_time": math.nan, "wall_time": math.nan}
    return summary.status, row | {"W_lateral": list(summary.ride_lateral), "W_vertical": list(summary.ride_vertical),
                                  "max_derailment": summary.max_derailment, "max_unloading": summary.max_unloading,
                                  "event_time": summary.event_time, "wall_time": summary.wall_time_s}


def _numeric_axes(values: dict):
    """The values of a parameter sweep's parameters (axes other than the case model's own)."""
    return [v for k, v in values.items() if k not in ("speed", "seed", "strategy", "tau1", "tau2")]


@dataclass(frozen=True)
class Progress:
    """Where a running study stands: cases done (this run and before), failed, total, ETA [s]."""

    done: int
    failed: int
    total: int
    skipped: int
    eta_s: float

    @property
    def fraction(self) -> float:
        return (self.done + self.skipped) / self.total if self.total else 1.0


def run_study(study: Study, project_path, vehicle, *, damper=None, trained_inverse=None, executor: str = "local",
              workers: int | None = None, progress: Callable[[Progress], None] | None = None,
              cancel: Callable[[], bool] | None = None) -> dict:
    """Run every case of ``study`` not yet stored in the project file's results area and append each
    as it finishes. Returns {"total", "run", "skipped", "failed", "cancelled", "wall_s"}.

    executor: "local" (threads of this process; ``workers`` of them, default one per core), "processes"
    (``workers`` processes of this machine) or "dask:ADDRESS" / "dask:local" (module docstring)."""
    from core.contact import build_contact_table
    from core.studies.batch import default_workers

    cases = case_inputs(study, vehicle, damper, trained_inverse)
    planned = [c.key for c in cases]
    with ResultsWriter(project_path, study.name, study.definition(), COLUMNS, planned=planned) as writer:
        # closed on return: the study no longer counts as running (results_store.delete_study)
        table = build_contact_table(vehicle.wheel_rail)
        return _run_pending(cases, writer, table, executor, workers or default_workers(), progress, cancel)


def _run_pending(cases, writer, table, executor, workers, progress, cancel) -> dict:
    """run_study's cases that ``writer`` does not hold yet, each appended as it finishes."""
    pending = [c for c in cases if c.key not in writer.keys]
    skipped = len(cases) - len(pending)
    start = time.perf_counter()
    counts = {"done": 0, "failed": 0}

    def finished(case, status, row):
        writer.append(case.key, status, row)
        counts["done"] += 1
        counts["failed"] += status != "ok"
        if progress:
            elapsed = time.perf_counter() - start
            left = len(pending) - counts["done"]
            progress(Progress(counts["done"], counts["failed"], len(cases), skipped,
                              elapsed / counts["done"] * left if counts["done"] else math.nan))

    cancelled = _execute(pending, table, executor, workers, finished, cancel)
    return {"total": len(cases), "run": counts["done"], "skipped": skipped, "failed": counts["failed"],
            "cancelled": cancelled, "wall_s": time.perf_counter() - start}


def _execute(cases, table, executor, workers, finished, cancel) -> bool:
    """Run ``cases`` and call finished(case, status, row) for each in this thread; True if cancelled."""
    if executor == "local":
        with ThreadPoolExecutor(max_workers=workers) as pool:
            return _drain(cases, lambda c: pool.submit(run_case, c, table),
                          lambda flying: wait(flying, return_when=FIRST_COMPLETED)[0], workers, finished, cancel)
    if executor == "processes":
        return _execute_in_processes(cases, table, workers, finished, cancel)
    if executor.startswith("dask:"):
        try:
            from dask.distributed import Client, LocalCluster
            from dask.distributed import wait as dask_wait
        except ImportError:
            raise InputError("the Dask executor needs the optional extra: pip install 'semirail[dask]'") from None
        address = executor[5:]
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1) if address == "local" else None
        with Client(cluster if cluster is not None else address) as client:
            shared = client.scatter(table, broadcast=True)
            try:
                return _drain(cases, lambda c: client.submit(run_case, c, shared, pure=False),
                              lambda flying: dask_wait(flying, return_when="FIRST_COMPLETED").done, workers * 2,
                              finished, cancel)
            finally:
                if cluster is not None:
                    cluster.close()
    raise InputError(f"executor must be 'local', 'processes' or 'dask:ADDRESS' (or 'dask:local'), got {executor!r}")


_PROCESS_TABLE = {}
"""The contact table of a study's worker process (set once when the process starts)."""
WORKER_NICENESS = 10
"""How much lower a worker process's scheduling priority is (POSIX nice): on a machine whose cores the
cases fill, the process that started them (a GUI) still gets a core when it needs one."""


def _start_worker(table) -> None:
    """A worker process's start: keep the table, step back in priority."""
    _PROCESS_TABLE["table"] = table
    if hasattr(os, "nice"):
        os.nice(WORKER_NICENESS)


def _run_case_in_process(case: CaseInputs) -> tuple[str, dict]:
    return run_case(case, _PROCESS_TABLE["table"])


def _execute_in_processes(cases, table, workers, finished, cancel) -> bool:
    """_execute on ``workers`` fresh processes ("spawn": safe beside the threads of a GUI), each given the
    contact table once and a lower priority (WORKER_NICENESS); a process that dies (killed, out of memory) stops the study with a message (the
    cases finished before it are stored)."""
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"),
                               initializer=_start_worker, initargs=(table,))
    try:
        with pool:
            return _drain(cases, lambda c: pool.submit(_run_case_in_process, c),
                          lambda flying: wait(flying, return_when=FIRST_COMPLETED)[0], workers, finished, cancel)
    except BrokenProcessPool:
        raise RuntimeError("a worker process of the study ended abruptly (killed, or out of memory); the cases "
                           "finished before are stored, and a new start resumes the study") from None


def _drain(cases, submit, first_done, window, finished, cancel) -> bool:
    """Keep ``window`` cases in flight (submit(case) → a future; first_done(futures) → the finished
    ones); hand each finished one to ``finished``; stop starting new ones when cancel() turns true
    (those in flight finish and are kept)."""
    queue, flying = list(cases), {}
    while queue or flying:
        while queue and len(flying) < window and not (cancel and cancel()):
            case = queue.pop(0)
            flying[submit(case)] = case
        if not flying:
            return bool(queue)
        for future in first_done(list(flying)):
            case = flying.pop(future)
            status, row = future.result()
            finished(case, status, row)
    return False


# ----------------------------------------------------------------------------- reading back


@dataclass(frozen=True, eq=False)
class StoredStudy:
    """A study's stored cases with their axis values: the definition (dict), per case its key, status and
    values of COLUMNS; how many cases it has in all (None: stored before studies kept their plan)."""

    definition: dict
    keys: tuple[str, ...]
    status: tuple[str, ...]
    values: dict
    cases_total: int | None = None


def load_study(project_path, name: str) -> StoredStudy:
    """The stored cases of study ``name`` in the project file."""
    stored = read_study(project_path, name)
    return StoredStudy(json.loads(stored.definition), stored.keys, stored.status, stored.values, stored.cases_total)
