"""Laws that make one Bouc–Wen parameter a function of the control signal u.

The control signal is the coil current I [A] (or, for a voltage-driven damper,
the voltage [V]; see ``BoucWenDamper.control_kind``). A law is a description
(``CurrentLaw``); ``compile_law`` turns it into a flat float64 block that the
numba kernel ``law_value`` evaluates. Kinds (one registry, ``LAW_KINDS``):

- ``constant``:    p = p0
- ``linear``:      p = p0 + p1 u
- ``exponential``: p = a e^(b u) + c e^(d u)           (the form of eq. (18))
- ``table``:       p piecewise linear through (u_j, p_j), held constant outside

Compiled block: ``[code, coefficients...]``; a table's block is
``[code, m, u_1..u_m, p_1..p_m]``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from core.errors import InputError


@dataclass(frozen=True)
class LawKind:
    """One kind of law: its kernel code, coefficient count (0 = table) and formula."""

    code: int
    n_coefficients: int
    formula: str


LAW_KINDS: dict[str, LawKind] = {
    "constant": LawKind(0, 1, "p0"),
    "linear": LawKind(1, 2, "p0 + p1*u"),
    "exponential": LawKind(2, 4, "a*exp(b*u) + c*exp(d*u)"),
    "table": LawKind(3, 0, "piecewise linear through (u_j, p_j)"),
}

CODE_CONSTANT, CODE_LINEAR, CODE_EXPONENTIAL, CODE_TABLE = 0, 1, 2, 3


@dataclass(frozen=True)
class CurrentLaw:
    """A Bouc–Wen parameter as a function of the control signal u.

    ``kind`` names an entry of ``LAW_KINDS``; ``coefficients`` are its
    coefficients in the order of the formula (for ``table``: the values p_j at
    the breakpoints ``currents`` u_j, strictly increasing). The parameter's unit
    is the one of the damper's model units (see ``BoucWenDamper``).
    """

    kind: str = "constant"
    coefficients: tuple[float, ...] = (0.0,)
    currents: tuple[float, ...] = ()

    def __post_init__(self):
        object.__setattr__(self, "coefficients", tuple(float(c) for c in self.coefficients))
        object.__setattr__(self, "currents", tuple(float(c) for c in self.currents))
        if self.kind not in LAW_KINDS:
            raise InputError(f"CurrentLaw.kind {self.kind!r} is unknown (known: {', '.join(LAW_KINDS)})")
        if not all(math.isfinite(c) for c in self.coefficients + self.currents):
            raise InputError(f"CurrentLaw ({self.kind}): coefficients must be finite numbers")
        if self.kind == "table":
            self._check_table()
        else:
            want = LAW_KINDS[self.kind].n_coefficients
            if len(self.coefficients) != want or self.currents:
                raise InputError(f"CurrentLaw ({self.kind}) takes {want} coefficient(s) and no currents, "
                                 f"got {len(self.coefficients)} and {len(self.currents)}")

    def _check_table(self):
        if len(self.currents) < 2 or len(self.currents) != len(self.coefficients):
            raise InputError("CurrentLaw (table) needs at least 2 breakpoints and one value per breakpoint")
        if any(b <= a for a, b in zip(self.currents, self.currents[1:])):
            raise InputError("CurrentLaw (table): breakpoint currents must be strictly increasing")

    @classmethod
    def constant(cls, p0: float) -> "CurrentLaw":
        """p = p0."""
        return cls("constant", (p0,))

    @classmethod
    def linear(cls, p0: float, p1: float) -> "CurrentLaw":
        """p = p0 + p1 u."""
        return cls("linear", (p0, p1))

    @classmethod
    def exponential(cls, a: float, b: float, c: float, d: float) -> "CurrentLaw":
        """p = a e^(b u) + c e^(d u)."""
        return cls("exponential", (a, b, c, d))

    @classmethod
    def table(cls, currents, values) -> "CurrentLaw":
        """p piecewise linear through (currents[j], values[j])."""
        return cls("table", tuple(values), tuple(currents))

    def value(self, u):
        """The parameter at control value(s) ``u`` (scalar or array)."""
        block = compile_law(self)
        arr = np.asarray(u, dtype=np.float64).ravel()
        out = _law_values(block, arr)
        return float(out[0]) if np.ndim(u) == 0 else out.reshape(np.shape(u))

    def breakpoints(self) -> tuple[float, ...]:
        """Control values where the law has a kink (table breakpoints), else empty."""
        return self.currents


def compile_law(law: CurrentLaw) -> np.ndarray:
    """The flat float64 block of ``law`` (see the module docstring)."""
    code = LAW_KINDS[law.kind].code
    if code == CODE_TABLE:
        return np.array([code, len(law.currents), *law.currents, *law.coefficients], dtype=np.float64)
    return np.array([code, *law.coefficients], dtype=np.float64)


@njit(cache=True, nogil=True, inline="always")
def law_value(block, offset, u):
    """Value of the law whose block starts at ``block[offset]``, at control ``u``."""
    code = int(block[offset])
    if code == CODE_CONSTANT:
        return block[offset + 1]
    if code == CODE_LINEAR:
        return block[offset + 1] + block[offset + 2] * u
    if code == CODE_EXPONENTIAL:
        return (block[offset + 1] * math.exp(block[offset + 2] * u)
                + block[offset + 3] * math.exp(block[offset + 4] * u))
    # table: held constant outside, linear between breakpoints
    m = int(block[offset + 1])
    us = offset + 2
    ps = us + m
    if u <= block[us]:
        return block[ps]
    if u >= block[us + m - 1]:
        return block[ps + m - 1]
    j = 0
    while block[us + j + 1] < u:
        j += 1
    w = (u - block[us + j]) / (block[us + j + 1] - block[us + j])
    return block[ps + j] + w * (block[ps + j + 1] - block[ps + j])


@njit(cache=True, nogil=True)
def _law_values(block, u):
    out = np.empty(u.shape[0])
    for i in range(u.shape[0]):
        out[i] = law_value(block, 0, u[i])
    return out
