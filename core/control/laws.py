"""The switching laws of the semi-active strategies (core.control.description, eqs. 11–13), one kernel
for all of them, shared by the vehicle's time loop and the quarter car.

Every law decides the damping coefficient c [N s/m] from the body's absolute velocity ẋ2, the
unsprung (frame) body's ẋ1 [m/s] and the body's acceleration ẍ2 [m/s²]; the desired force on the
body is then −c·(ẋ2 − ẋ1). The laws are homogeneous of degree 0 in the signals (scaling every signal
by the same factor keeps c), which makes a sky-hook quarter car's transmissibility independent of the
excitation's amplitude.
"""

from __future__ import annotations

from numba import njit

from core.control.description import STRATEGIES

PASSIVE, PASSIVE_LOW, PASSIVE_HIGH, SH, ADD, SH_ADD, GROUND_HOOK = range(len(STRATEGIES))
RULE_SH, RULE_ADD = 0, 1
"""Which rule of SH-ADD acted (recorded per sample)."""


@njit(cache=True, nogil=True, inline="always")
def switching_damping(strategy, v_body, v_frame, a_body, alpha, c_min, c_max):
    """(c [N s/m], rule) of ``strategy`` (index in STRATEGIES) at ẋ2 = v_body, ẋ1 = v_frame [m/s],
    ẍ2 = a_body [m/s²] and α [rad/s] (SH-ADD only). rule: RULE_ADD where SH-ADD used its ADD rule (and
    for ADD itself), RULE_SH otherwise."""
    relative = v_body - v_frame
    if strategy == PASSIVE_LOW:
        return c_min, RULE_SH
    if strategy == PASSIVE_HIGH:
        return c_max, RULE_SH
    if strategy == SH:
        return (c_max if v_body * relative >= 0.0 else c_min), RULE_SH
    if strategy == ADD:
        return (c_max if a_body * relative >= 0.0 else c_min), RULE_ADD
    if strategy == SH_ADD:
        if a_body * a_body - alpha * alpha * v_body * v_body <= 0.0:
            return (c_max if v_body * relative >= 0.0 else c_min), RULE_SH
        return (c_max if a_body * relative >= 0.0 else c_min), RULE_ADD
    if strategy == GROUND_HOOK:
        return (c_max if -v_frame * relative >= 0.0 else c_min), RULE_SH
    return c_min, RULE_SH
