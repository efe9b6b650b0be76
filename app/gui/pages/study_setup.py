"""What the study page's form edits: one study's grid and run options, and its study for the engine.

``StudySetup`` is the form's description (a frozen dataclass of ``param()`` fields, edited by
``ParamForm`` with units and ranges): the kind of study (core.studies.sweep.KINDS), its name, the
speed, τ1 and τ2 grids as start / stop / step (the stop included), the seeds, the strategies, the run's
duration and settling time, rigid rails or the flexible track, the reference. ``study(project)`` builds
the core's ``Study`` the same way ``semirail study`` does (app.commands.study: the same grid values and
base run, so either can resume a study the other began); ``from_definition`` reads a stored study's
definition back into a setup. The controller is the project's (the Controller page) when the study is
first started; a stored study keeps the one it was started with. ``to_json`` / ``from_json`` are what a
draft (a study not started) keeps in the project file (core.studies.results.StudyDraft): the form's
fields themselves, not the engine's definition, which needs the project's inputs and a grid the engine
accepts and would fix "the project's controller" of a draft to the one it had when saved. No Qt here.
"""

from __future__ import annotations

import dataclasses
import json
import math
import typing
from dataclasses import dataclass

from app.commands.study import grid_values, study_run
from core.control import REFERENCES, STRATEGIES, ControlSettings
from core.errors import InputError
from core.params import check_ranges, param
from core.studies import sweep

KMH = 1 / 3.6
KIND_TEXT = {"delay-map": "Delay map (τ1 × τ2, Figs. 23–28)", "speed-sweep": "Speed sweep (Fig. 19)",
             "seed-ensemble": "Seed ensemble (one case, several tracks)",
             "parameter-sweep": "Parameter sweep (one numeric field)"}
SECONDS_PER_CASE = 1.2
"""A first guess of one 20 s rigid-rail case's wall time on one core [s] (measured on the 2-core
development machine), scaled by the run's length and rails until a study has timed cases of its own."""
FLEXIBLE_COST = 4.0
"""How much longer a case takes on the flexible track than on rigid rails (the README's factor)."""


@dataclass(frozen=True)
class StudySetup:
    """A study as the form shows it. Speeds in m/s and delays in s (shown in km/h and ms)."""

    kind: str = "delay-map"
    name: str = "delay-map"
    strategies: tuple[str, ...] = ("sh", "sh-add")
    reference: str = "passive"
    parameter: str = "control.c_max"
    control: ControlSettings | None = None
    """The controller of the cases (strategy and delays set by the axes); None: the project's at start."""
    speed_start: float = param(300 * KMH, "m/s", 0.0, 250.0, lo_open=True, label="speed from",
                               display_unit="km/h", doc="The first speed of the grid.")
    speed_stop: float = param(300 * KMH, "m/s", 0.0, 250.0, lo_open=True, label="speed to", display_unit="km/h",
                              doc="The last speed of the grid (included).")
    speed_step: float = param(50 * KMH, "m/s", 0.0, 250.0, lo_open=True, label="speed step",
                              display_unit="km/h", doc="The spacing of the speed grid.")
    tau1_start: float = param(0.0, "s", 0.0, 0.5, label="τ1 from", display_unit="ms",
                              doc="Collection delay (sensors → controller): the grid's first value.")
    tau1_stop: float = param(0.2, "s", 0.0, 0.5, label="τ1 to", display_unit="ms",
                             doc="Collection delay: the grid's last value (included).")
    tau1_step: float = param(0.01, "s", 0.0, 0.5, lo_open=True, label="τ1 step", display_unit="ms",
                             doc="Collection delay: the grid's spacing (a whole number of controller samples).")
    tau2_start: float = param(0.0, "s", 0.0, 0.5, label="τ2 from", display_unit="ms",
                              doc="Execution delay (controller → damper): the grid's first value.")
    tau2_stop: float = param(0.2, "s", 0.0, 0.5, label="τ2 to", display_unit="ms",
                             doc="Execution delay: the grid's last value (included).")
    tau2_step: float = param(0.01, "s", 0.0, 0.5, lo_open=True, label="τ2 step", display_unit="ms",
                             doc="Execution delay: the grid's spacing (a whole number of controller samples).")
    parameter_start: float = param(2e4, "", -1e12, 1e12, label="parameter from",
                                   doc="A parameter sweep's first value (SI).")
    parameter_stop: float = param(1e5, "", -1e12, 1e12, label="parameter to",
                                  doc="A parameter sweep's last value (SI, included).")
    parameter_step: float = param(2e4, "", 0.0, 1e12, lo_open=True, label="parameter step",
                                  doc="A parameter sweep's spacing (SI).")
    first_seed: int = param(1, "", 0, 2 ** 31 - 1, label="first seed",
                            doc="The irregularity seed of the first track (the next ones follow).")
    seeds: int = param(1, "", 1, 1000, label="seeds",
                       doc="How many random tracks each case runs on (more: a confidence band).")
    duration: float = param(20.0, "s", 0.0, 3600.0, lo_open=True, label="duration",
                            doc="Simulated time of each case (one 18 s ride-index section after settling).")
    settling_time: float = param(2.0, "s", 0.0, 600.0, label="settling", doc="Time before the indices start.")
    rigid_rails: bool = param(True, "", label="rigid rails",
                              doc="Rigid rails: about four times faster, the same ride index within 0.2 % "
                                  "(off: the flexible track).")

    def __post_init__(self):
        check_ranges(self)
        if self.kind not in sweep.KINDS:
            raise InputError(f"study kind must be one of {', '.join(sweep.KINDS)}, got {self.kind!r}")
        if not self.strategies or any(s not in STRATEGIES for s in self.strategies):
            raise InputError(f"study strategies: choose at least one of {', '.join(STRATEGIES)}")
        if self.reference not in REFERENCES:
            raise InputError(f"study reference must be one of {', '.join(REFERENCES)}, got {self.reference!r}")
        if not self.duration > self.settling_time + 18.0 - 1e-9:
            raise InputError(f"duration ({self.duration:g} s) must leave one 18 s ride-index section after the "
                             f"settling time ({self.settling_time:g} s)")
        for name, unit, scale in (("speed", "km/h", 3.6), ("tau1", "ms", 1e3), ("tau2", "ms", 1e3),
                                  ("parameter", "", 1.0)):
            if getattr(self, f"{name}_stop") < getattr(self, f"{name}_start"):
                raise InputError(f"{name.replace('tau', 'τ')} grid: 'to' ({getattr(self, f'{name}_stop') * scale:g}"
                                 f" {unit}) must not be below 'from' ({getattr(self, f'{name}_start') * scale:g} "
                                 f"{unit})".replace(" )", ")"))

    # ------------------------------------------------------------------ grids
    def speeds(self) -> tuple[float, ...]:
        """The speed grid [m/s] (from the km/h shown, as the command line scales it)."""
        return grid_values(*(round(getattr(self, f"speed_{p}") * 3.6, 9) for p in ("start", "stop", "step")), KMH)

    def delays(self, which: str) -> tuple[float, ...]:
        """The τ1 or τ2 grid [s] ("tau1" / "tau2"), from the ms shown."""
        return grid_values(*(round(getattr(self, f"{which}_{p}") * 1e3, 9) for p in ("start", "stop", "step")), 1e-3)

    def seed_list(self) -> tuple[int, ...]:
        """The irregularity seeds of every case."""
        return tuple(range(self.first_seed, self.first_seed + self.seeds))

    def parameter_values(self) -> tuple[float, ...]:
        """A parameter sweep's values (SI)."""
        return grid_values(self.parameter_start, self.parameter_stop, self.parameter_step)

    # ------------------------------------------------------------------ the engine's study
    def study(self, project, control: ControlSettings | None = None) -> sweep.Study:
        """The core Study of this setup on ``project`` (its irregularity; the controller ``control``, else
        this setup's, else the project's). InputError for a grid the engine refuses."""
        control = control or self.control or project.control
        base = {"run": study_run(project, self.duration, self.settling_time, self.rigid_rails),
                "control": control, "reference": self.reference}
        # a delay not a whole number of controller samples is refused by ControlSettings: check every grid value
        for which in ("tau1", "tau2"):
            for value in self.delays(which):
                dataclasses.replace(control, **{which: value})
        if self.kind == "delay-map":
            return sweep.delay_map(self.name, self.speeds(), self.strategies, self.delays("tau1"),
                                   self.delays("tau2"), self.seed_list(), **base)
        if self.kind == "speed-sweep":
            return sweep.speed_sweep(self.name, self.speeds(), self.strategies, self.seed_list(), **base)
        one = dict(base, run=dataclasses.replace(base["run"], speed=self.speeds()[0]),
                   control=dataclasses.replace(control, strategy=self.strategies[0], tau1=self.delays("tau1")[0],
                                               tau2=self.delays("tau2")[0]))
        if self.kind == "seed-ensemble":
            return sweep.seed_ensemble(self.name, self.seed_list(), **one)
        return sweep.parameter_sweep(self.name, [(self.parameter, self.parameter_values())], self.seed_list(), **one)

    def axis_sizes(self) -> dict:
        """How many values each axis of the study has (without building it)."""
        sizes = {"seed": self.seeds}
        if self.kind in ("delay-map", "speed-sweep"):
            sizes |= {"strategy": len(self.strategies), "speed": len(self.speeds())}
        if self.kind == "delay-map":
            sizes |= {"tau1": len(self.delays("tau1")), "tau2": len(self.delays("tau2"))}
        if self.kind == "parameter-sweep":
            sizes["parameter"] = len(self.parameter_values())
        return sizes

    def case_count(self) -> int:
        """Runs the study needs: its cases and the reference runs they share (one per speed and seed; per
        case of a parameter sweep unless the parameter is the controller's and the reference the passive
        car; a strategy that is the reference is its own)."""
        sizes = self.axis_sizes()
        cases = math.prod(sizes.values())
        if self.kind == "delay-map":
            return cases + sizes["speed"] * self.seeds
        if self.kind == "speed-sweep":
            own = self.reference in self.strategies
            return cases + (0 if own else sizes["speed"] * self.seeds)
        own = self.strategies[0] == self.reference
        if self.kind == "seed-ensemble":
            return cases + (0 if own else self.seeds)
        # the passive reference does not see a controller field; the MR references and any other field do
        shared = self.parameter.startswith("control.") and self.reference == "passive"
        return cases + (0 if own else self.seeds if shared else cases)

    def estimated_seconds(self, workers: int, seconds_per_case: float | None = None) -> float:
        """A first estimate of the study's wall time on ``workers`` cores [s]: ``seconds_per_case`` (a
        measured time of one case on one core) or SECONDS_PER_CASE scaled by the run's length and rails."""
        if seconds_per_case is None:
            seconds_per_case = SECONDS_PER_CASE * self.duration / 20.0 * (1.0 if self.rigid_rails else FLEXIBLE_COST)
        return self.case_count() * seconds_per_case / max(1, workers)

    # ------------------------------------------------------------------ stored studies
    @classmethod
    def from_definition(cls, definition: dict) -> "StudySetup":
        """The setup of a stored study (core.studies.sweep.Study.definition); InputError for a
        definition this page cannot show (a grid that is not evenly spaced, a second parameter)."""
        axes = {a["name"]: a["values"] for a in definition["axes"]}
        run, control = definition["run"], dict(definition["control"])
        control.pop("type", None)
        fields = {"kind": definition["kind"], "name": definition["name"], "reference": definition["reference"],
                  "duration": float(run["duration"]), "settling_time": float(run["settling_time"]),
                  "rigid_rails": not run["track_support"]["enabled"], "control": ControlSettings(**control)}
        seeds = [int(s) for s in axes.get("seed", [run["irregularity"]["seed"]])]
        if seeds != list(range(seeds[0], seeds[0] + len(seeds))):
            raise InputError(f"study {definition['name']}: seeds {seeds} are not consecutive")
        fields |= {"first_seed": seeds[0], "seeds": len(seeds)}
        speeds = axes.get("speed", [run["speed"]])
        fields |= _grid_fields("speed", speeds, 3.6)
        strategies = axes.get("strategy", [control["strategy"]])
        fields["strategies"] = tuple(strategies)
        for which in ("tau1", "tau2"):
            fields |= _grid_fields(which, axes.get(which, [control[which]]), 1e3)
        others = [name for name in axes if name not in ("strategy", "speed", "seed", "tau1", "tau2")]
        if len(others) > 1:
            raise InputError(f"study {definition['name']}: a two-parameter sweep; this page shows one parameter")
        if others:
            fields["parameter"] = others[0]
            fields |= _grid_fields("parameter", axes[others[0]], 1.0)
        return cls(**fields)

    # ------------------------------------------------------------------ drafts in the project file
    def to_json(self) -> str:
        """This setup as JSON text: every field by name, the controller as its fields (null: the project's)."""
        data = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}
        data["strategies"] = list(self.strategies)
        data["control"] = dataclasses.asdict(self.control) if self.control is not None else None
        return json.dumps(data, sort_keys=True, ensure_ascii=False)

    @classmethod
    def from_json(cls, text: str) -> "StudySetup":
        """The setup ``to_json`` wrote; a field left out takes its default (a draft saved before the field
        existed). InputError naming the field for anything else: unknown fields (a newer SemiRail's),
        values of the wrong type or outside their range."""
        try:
            data = json.loads(text)
        except (TypeError, ValueError) as exc:
            raise InputError(f"study draft: not JSON text ({exc})") from None
        if not isinstance(data, dict):
            raise InputError(f"study draft: a JSON object is needed, got {type(data).__name__}")
        where = f"study draft {data.get('name', '')!s}".rstrip()
        fields = _json_fields(cls, {k: v for k, v in data.items() if k != "control"}, where)
        control = data.get("control")
        if control is not None:
            if not isinstance(control, dict):
                raise InputError(f"{where}: control must be an object of controller fields or null")
            fields["control"] = ControlSettings(**_json_fields(ControlSettings, control, f"{where}: control"))
        return cls(**fields)

    def matches(self, study: sweep.Study, stored_definition: dict) -> bool:
        """Whether ``study`` (built from this setup) is the stored study of that definition (a resume
        appends to it; otherwise the project's inputs changed since it began)."""
        return json.loads(json.dumps(study.definition(), sort_keys=True)) == stored_definition


def _grid_fields(name: str, values, scale: float) -> dict:
    """start / stop / step fields of the evenly spaced grid ``values`` (SI; shown times ``scale``)."""
    values = [float(v) for v in values]
    step = values[1] - values[0] if len(values) > 1 else _default(f"{name}_step")
    regenerated = grid_values(round(values[0] * scale, 9), round(values[-1] * scale, 9), round(step * scale, 9),
                              1.0 / scale)
    if len(regenerated) != len(values) or any(not math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12)
                                              for a, b in zip(regenerated, values)):
        raise InputError(f"the {name} values {values} are not an evenly spaced grid")
    return {f"{name}_start": values[0], f"{name}_stop": values[-1], f"{name}_step": step}


def _json_fields(cls, data: dict, where: str) -> dict:
    """The fields of ``cls`` (scalars and tuples of strings) that JSON ``data`` gives, type-checked against
    the field's type (an int where a float goes is a float); InputError naming the first one wrong."""
    hints = typing.get_type_hints(cls)
    known = {f.name for f in dataclasses.fields(cls)}
    unknown = sorted(set(data) - known)
    if unknown:
        raise InputError(f"{where}: unknown field{'s' if len(unknown) > 1 else ''} {', '.join(unknown)} "
                         f"(written by a newer SemiRail?)")
    fields = {}
    for name, value in data.items():
        hint = hints[name]
        number = isinstance(value, (int, float)) and not isinstance(value, bool)
        if hint is float and number:
            fields[name] = float(value)
        elif hint is int and number and float(value).is_integer():
            fields[name] = int(value)
        elif hint in (bool, str) and type(value) is hint:
            fields[name] = value
        elif typing.get_origin(hint) is tuple and isinstance(value, list) and all(isinstance(v, str) for v in value):
            fields[name] = tuple(value)
        else:
            wanted = {float: "a number", int: "a whole number", bool: "true or false", str: "a string"}
            raise InputError(f"{where}: {name} must be {wanted.get(hint, 'a list of strings')}, got {value!r}")
    return fields


def _default(name: str) -> float:
    return next(f.default for f in dataclasses.fields(StudySetup) if f.name == name)
