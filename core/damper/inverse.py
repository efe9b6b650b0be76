"""ANN inverse model of an MR damper, eq. (19): the control that produces a force.

Inputs [x_k, ẋ_k, F_k, I_(k−1)] (m, m/s, N, A or V), two tanh hidden layers
(the paper's 4 and 16 neurons), a linear output I_k, clipped to the control
range. Inputs and output are standardised (mean, standard deviation of the
training data). Training: mean squared error of the standardised output plus
a small weight decay, minimised by scipy's L-BFGS-B with the gradient from
back-propagation (numpy). Training data: records of the forward model
(random displacement, random control held for random short times;
``train_inverse_for``) or rig records (``train_inverse_on_records``). In such
records the control is held, so I_k = I_(k−1) on almost every sample and a
network fed the true I_(k−1) learns to echo it; in the closed loop of Fig. 16
that makes the command stick wherever it happens to be. So the I_(k−1) input
of the record samples is blurred by Gaussian noise (standard deviation
``previous_control_noise`` times the control range, then clipped to the range)
in training only: the network has to read I_k from x, ẋ and F and uses
I_(k−1) as a hint. Saturation samples (``_saturation_samples``, 30 % extra)
teach the clip: a force beyond the reach at the state asks for the nearer
limit. They lean to the lowest control (70 %) because a semi-active demand
sits at the passive-off force wherever its sign is not dissipative. The effect
on the tracking is measured in core.damper.tracking. Inference: the numba
kernels ``inverse_current`` and ``inverse_currents_into`` (several at once) on the arrays of
``compile_inverse``, without allocation.

Compiled form (``InverseNet``): the scalers [in_mean(n_in), in_std(n_in), out_mean, out_std, u_min,
u_max, b3], the first layer's weights input-major (n_in, h1) and biases, the second layer's
hidden-major (h1, h2) and biases, the output weights (h2,). Transposed against the training's
(out × in) matrices so that the loops over a layer's neurons run over contiguous memory, which the
compiler puts into vector lanes; each neuron's sum still adds its terms in the training's order.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections import namedtuple
from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np
from numba import njit
from scipy.optimize import minimize

from core.damper.bouc_wen import BoucWenDamper, bouc_wen_force, compile_damper, simulate_compiled, simulate_loop
from core.damper.identify import FitCancelled, split_index
from core.damper.rig import RigRecord
from core.damper.synthetic import random_displacement, switching_control
from core.errors import InputError

N_INPUTS = 4
PAPER_LAYERS = (4, 4, 16, 1)
_WEIGHT_DECAY = 1e-6
DEFAULT_PREVIOUS_CONTROL_NOISE = 0.2   # of the control range; see the module docstring
DEFAULT_SATURATION_SHARE = 0.3
DEFAULT_LOW_SATURATION_WEIGHT = 0.7   # share of the saturation samples at the lowest control


class TrainingCancelled(FitCancelled):
    """The training was cancelled by its ``cancel`` callable."""


@dataclass(frozen=True)
class InverseModel:
    """A trained inverse model: layer sizes (n_in, h1, h2, 1), weights and scalers.

    weights: every layer's weight matrix (row-major, out × in) then its bias,
    layer by layer. input_mean/input_std: the scalers of [x, ẋ, F, I_prev] in
    SI; output_mean/output_std: of I. control_min/max: the clip range.
    sample_rate [Hz]: the rate of the training data; I_(k−1) is one sample of
    it back, so the model is meant to run at this rate.
    """

    layer_sizes: tuple[int, ...] = PAPER_LAYERS
    weights: tuple[float, ...] = ()
    input_mean: tuple[float, ...] = (0.0,) * N_INPUTS
    input_std: tuple[float, ...] = (1.0,) * N_INPUTS
    output_mean: float = 0.0
    output_std: float = 1.0
    control_min: float = 0.0
    control_max: float = 2.5
    control_kind: str = "current"
    sample_rate: float = 500.0

    def __post_init__(self):
        sizes = tuple(int(s) for s in self.layer_sizes)
        object.__setattr__(self, "layer_sizes", sizes)
        object.__setattr__(self, "weights", tuple(float(w) for w in self.weights))
        object.__setattr__(self, "input_mean", tuple(float(w) for w in self.input_mean))
        object.__setattr__(self, "input_std", tuple(float(w) for w in self.input_std))
        if len(sizes) != 4 or sizes[0] != N_INPUTS or sizes[3] != 1 or min(sizes) < 1:
            raise InputError(f"InverseModel: layer sizes must be ({N_INPUTS}, h1, h2, 1), got {sizes}")
        if len(self.weights) != n_weights(sizes):
            raise InputError(f"InverseModel: {len(self.weights)} weights for layers {sizes} "
                             f"(needs {n_weights(sizes)})")
        if len(self.input_mean) != N_INPUTS or len(self.input_std) != N_INPUTS or \
                not all(s > 0 for s in self.input_std) or not self.output_std > 0:
            raise InputError("InverseModel: scalers must have 4 inputs with positive standard deviations")
        if not self.sample_rate > 0:
            raise InputError("InverseModel: sample_rate must be positive")
        if not self.control_max > self.control_min:
            raise InputError("InverseModel: control_max must be greater than control_min")
        if not all(math.isfinite(w) for w in self.weights):
            raise InputError("InverseModel: weights must be finite")

    def predict(self, x, v, force, u_prev) -> np.ndarray:
        """I_k for arrays of inputs (SI), clipped to the control range; shape of the inputs."""
        net = compile_inverse(self)
        args = np.broadcast_arrays(*(np.asarray(a, dtype=np.float64) for a in (x, v, force, u_prev)))
        inputs = np.ascontiguousarray(np.stack([a.ravel() for a in args]))
        return _predict(net, inputs).reshape(args[0].shape)


def n_weights(sizes: Sequence[int]) -> int:
    """Number of weights and biases of a network with these layer sizes."""
    return sum(sizes[i + 1] * (sizes[i] + 1) for i in range(len(sizes) - 1))


InverseNet = namedtuple("InverseNet", ("scalers", "w1", "b1", "w2", "b2", "w3"))
"""The compiled inverse model the kernels read (module docstring, Compiled form)."""
_MEAN, _STD, _OUT_MEAN, _OUT_STD, _LOW, _HIGH, _B3 = 0, N_INPUTS, 2 * N_INPUTS, 2 * N_INPUTS + 1, \
    2 * N_INPUTS + 2, 2 * N_INPUTS + 3, 2 * N_INPUTS + 4


def compile_inverse(model: InverseModel) -> InverseNet:
    """The InverseNet of ``model`` (module docstring, Compiled form)."""
    W1, b1, W2, b2, W3, b3 = _unpack(np.array(model.weights, dtype=np.float64), model.layer_sizes)
    scalers = np.array([*model.input_mean, *model.input_std, model.output_mean, model.output_std,
                        model.control_min, model.control_max, b3[0]], dtype=np.float64)
    return InverseNet(scalers, np.ascontiguousarray(W1.T), b1.copy(), np.ascontiguousarray(W2.T), b2.copy(),
                      np.ascontiguousarray(W3[0]))


def no_inverse() -> InverseNet:
    """An InverseNet with no neurons, of the same types, for a run that needs no inverse model."""
    return InverseNet(np.zeros(2 * N_INPUTS + 5), np.zeros((N_INPUTS, 0)), np.zeros(0), np.zeros((0, 0)),
                      np.zeros(0), np.zeros(0))


@njit(cache=True, nogil=True)
def inverse_current(x, v, force, u_prev, net):
    """The control I_k [A or V] for displacement x [m], velocity v [m/s], force [N], I_(k−1)."""
    inputs = np.empty((N_INPUTS, 1))
    inputs[0, 0], inputs[1, 0], inputs[2, 0], inputs[3, 0] = x, v, force, u_prev
    out = np.empty(1)
    inverse_currents_into(inputs, net, scratch(net, 1), out)
    return out[0]


# e^r = Σ r^k / k!, k = 0 … 15: for r ≤ 0.625 the first term left out is below 1e-16 of the sum
_EXP_TERMS = tuple(1.0 / math.factorial(k) for k in range(16))
_TANH_CLAMP = 20.0  # |x| beyond which tanh(x) rounds to ±1 (1 − tanh 20 = 8e-18)


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def _tanh(x):
    """tanh(x) = 1 − 2/(e + 1) with e = e^{2|x|} and the sign of x: e from a Taylor polynomial of
    e^{2|x|/64} (|x| ≤ 20: its argument ≤ 0.625), squared six times. Only multiplications, additions
    and one division, so a loop of them runs in the CPU's vector lanes (libm's exp or tanh is a call,
    one at a time). The six squarings multiply e's rounding error by 64: within 1e-14 of math.tanh,
    absolute (measured 6e-15, near |x| = 0.1; a network's activation feels absolute errors only, its
    output current then moves by ~1e-13 A), tests/unit/test_damper_inverse.py. (E ← E·(2 + E) on
    E = e − 1 keeps 2 ulp, but its longer chain made the network 25 % slower.) ±1 beyond |x| = 20;
    NaN stays NaN."""
    a = abs(x)
    a = a if not a > _TANH_CLAMP else _TANH_CLAMP
    r = a * (2.0 / 64.0)
    e = _EXP_TERMS[15]
    e = e * r + _EXP_TERMS[14]
    e = e * r + _EXP_TERMS[13]
    e = e * r + _EXP_TERMS[12]
    e = e * r + _EXP_TERMS[11]
    e = e * r + _EXP_TERMS[10]
    e = e * r + _EXP_TERMS[9]
    e = e * r + _EXP_TERMS[8]
    e = e * r + _EXP_TERMS[7]
    e = e * r + _EXP_TERMS[6]
    e = e * r + _EXP_TERMS[5]
    e = e * r + _EXP_TERMS[4]
    e = e * r + _EXP_TERMS[3]
    e = e * r + _EXP_TERMS[2]
    e = e * r + _EXP_TERMS[1]
    e = e * r + _EXP_TERMS[0]
    e = e * e
    e = e * e
    e = e * e
    e = e * e
    e = e * e
    e = e * e
    magnitude = 1.0 - 2.0 / (e + 1.0)
    return magnitude if x >= 0.0 else -magnitude


@njit(cache=True, nogil=True, error_model="numpy", boundscheck=False, fastmath={"contract"}, inline="always")
def _activate(work, row, count):
    """work[row, :count] = tanh of themselves. A loop from 0 over one row, which the compiler puts into
    vector lanes (a loop from a start known only at run time is not: numba's negative-index handling
    then hides that the accesses are consecutive). "contract" lets LLVM fuse each multiply and add into
    one FMA, the same in every lane and in the scalar rest, so a value does not depend on where in the
    loop it is."""
    for q in range(count):
        work[row, q] = _tanh(work[row, q])


@njit(cache=True, nogil=True)
def scratch(net, n):
    """The scratch ``inverse_currents_into`` needs for n inputs at once: (2, max(h1, h2)·n), one row
    per hidden layer."""
    return np.empty((2, max(net.b1.shape[0], net.b2.shape[0]) * n))


@njit(cache=True, nogil=True, error_model="numpy", boundscheck=False, fastmath={"contract"})
def inverse_currents_into(inputs, net, work, out):
    """``inverse_current`` for n inputs at once into out (n,): inputs (4, n) the rows x [m], v [m/s],
    F [N], I_(k−1) (a controlled vehicle run asks for its four slots at each controller sample); work
    (``scratch``). No allocation. Input by input, each layer's sums run over contiguous weights (in
    vector lanes); each layer's activations of all n in one run of ``_activate``. Every input's sums
    are in the same order as one at a time, so its result does not depend on n."""
    scalers, w1, b1, w2, b2, w3 = net
    h1, h2, n = b1.shape[0], b2.shape[0], inputs.shape[1]
    for k in range(n):
        s0 = (inputs[0, k] - scalers[_MEAN]) / scalers[_STD]
        s1 = (inputs[1, k] - scalers[_MEAN + 1]) / scalers[_STD + 1]
        s2 = (inputs[2, k] - scalers[_MEAN + 2]) / scalers[_STD + 2]
        s3 = (inputs[3, k] - scalers[_MEAN + 3]) / scalers[_STD + 3]
        at = k * h1
        for i in range(h1):
            work[0, at + i] = b1[i] + w1[0, i] * s0 + w1[1, i] * s1 + w1[2, i] * s2 + w1[3, i] * s3
    _activate(work, 0, h1 * n)
    for k in range(n):
        at = k * h2
        for j in range(h2):
            work[1, at + j] = b2[j]
        for i in range(h1):
            hidden = work[0, k * h1 + i]
            for j in range(h2):
                work[1, at + j] += w2[i, j] * hidden
    _activate(work, 1, h2 * n)
    for k in range(n):
        total = scalers[_B3]
        at = k * h2
        for j in range(h2):
            total += w3[j] * work[1, at + j]
        u = scalers[_OUT_MEAN] + scalers[_OUT_STD] * total
        out[k] = min(max(u, scalers[_LOW]), scalers[_HIGH])


@njit(cache=True, nogil=True)
def _predict(net, inputs):
    out = np.empty(inputs.shape[1])
    inverse_currents_into(inputs, net, scratch(net, inputs.shape[1]), out)
    return out


@dataclass(frozen=True)
class TrainResult:
    """A trained model with its errors: rms of I_model − I_data [A or V] and that over the range.

    data: what it was trained on, "forward model" (train_inverse_for) or "rig
    records" (train_inverse_on_records, whose held-out end fraction is
    ``validate_fraction``; 0 for forward-model data).
    """

    model: InverseModel
    rms_train: float
    rms_validation: float
    relative_train: float
    relative_validation: float
    iterations: int
    elapsed_s: float
    message: str
    data: str = "forward model"
    validate_fraction: float = 0.0


def training_data(desc: BoucWenDamper, duration: float = 40.0, fs: float = 1000.0, seed: int = 0,
                  rms: float = 0.004, band=(0.1, 5.0), hold=(0.002, 0.1)) -> RigRecord:
    """Forward-model data for the inverse: random displacement, control held 2–100 ms at random levels."""
    t, x, v = random_displacement(duration, fs, rms, band, seed)
    u = switching_control(t, desc.control_min, desc.control_max, hold, seed + 1)
    force, _ = simulate_loop(desc, t, x, v, u)
    return RigRecord(t=t, x=x, v=v, force=force, control=u, control_kind=desc.control_kind,
                     source=f"forward model (seed {seed})")


def _features(records: Sequence[RigRecord]):
    """Inputs [x_k, ẋ_k, F_k, I_(k−1)] and targets I_k over the records (first sample dropped)."""
    inputs = np.vstack([np.column_stack([r.x[1:], r.v[1:], r.force[1:], r.control[:-1]]) for r in records])
    return inputs, np.concatenate([r.control[1:] for r in records])


def _saturation_samples(damper: BoucWenDamper, records: Sequence[RigRecord], share: float, seed: int,
                        low_weight: float = DEFAULT_LOW_SATURATION_WEIGHT):
    """Extra samples that teach the clip: a force beyond the reach at the state asks for I_min / I_max.

    For a random ``share`` of the samples the force is replaced by the force at
    the lowest (probability ``low_weight``) or highest control at the same
    (x, ẋ, z), moved out of the reach interval [F(I_min), F(I_max)] by up to
    half the rms force, with that control as the target. "Out" is away from
    the other end of the interval: its direction is the sign of
    F(I_max) − F(I_min) at that state, so it flips with the velocity.
    """
    params = compile_damper(damper)
    rng = np.random.default_rng(seed)
    inputs, targets = [], []
    for r in records:
        _, z = simulate_compiled(params, r.t, r.x, r.v, r.control)
        k = np.flatnonzero(rng.random(r.n_samples - 1) < share) + 1
        f_min, f_max = (np.array([bouc_wen_force(r.x[i], r.v[i], z[i], u, params) for i in k])
                        for u in (damper.control_min, damper.control_max))
        high = rng.random(k.size) >= low_weight
        outward = np.where(high, 1.0, -1.0) * np.where(f_max >= f_min, 1.0, -1.0)
        beyond = rng.uniform(0.0, 0.5, k.size) * np.sqrt(np.mean(r.force ** 2))
        f_out = np.where(high, f_max, f_min) + outward * beyond
        inputs.append(np.column_stack([r.x[k], r.v[k], f_out, r.control[k - 1]]))
        targets.append(np.where(high, damper.control_max, damper.control_min))
    return np.vstack(inputs), np.concatenate(targets)


def _blur_previous_control(inputs: np.ndarray, spread: float, low: float, high: float, seed: int) -> np.ndarray:
    """A copy of the inputs with Gaussian noise (std ``spread``) on I_(k−1), clipped to [low, high]."""
    rng = np.random.default_rng(seed + 7)
    out = inputs.copy()
    out[:, 3] = np.clip(out[:, 3] + rng.normal(0.0, spread, out.shape[0]), low, high)
    return out


def _unpack(w, sizes):
    n_in, h1, h2, _ = sizes
    shapes = [(h1, n_in), (h1,), (h2, h1), (h2,), (1, h2), (1,)]
    out, start = [], 0
    for shape in shapes:
        size = int(np.prod(shape))
        out.append(w[start:start + size].reshape(shape))
        start += size
    return out


def _loss_and_gradient(w, sizes, xs, ys):
    """MSE of the standardised output plus weight decay, and its gradient (back-propagation)."""
    W1, b1, W2, b2, W3, b3 = _unpack(w, sizes)
    a1 = np.tanh(xs @ W1.T + b1)
    a2 = np.tanh(a1 @ W2.T + b2)
    err = (a2 @ W3.T + b3)[:, 0] - ys
    m = ys.size
    loss = float(err @ err) / m + _WEIGHT_DECAY * float(w @ w)
    d3 = (2.0 / m) * err[:, None]                     # dL/d(output)
    d2 = (d3 @ W3) * (1.0 - a2 ** 2)
    d1 = (d2 @ W2) * (1.0 - a1 ** 2)
    grads = [d1.T @ xs, d1.sum(0), d2.T @ a1, d2.sum(0), d3.T @ a2, d3.sum(0)]
    return loss, np.concatenate([g.ravel() for g in grads]) + 2.0 * _WEIGHT_DECAY * w


def train_inverse(train: Sequence[RigRecord], validation: Sequence[RigRecord], *, control_min: float,
                  control_max: float, damper: BoucWenDamper | None = None,
                  saturation_share: float = DEFAULT_SATURATION_SHARE,
                  previous_control_noise: float = DEFAULT_PREVIOUS_CONTROL_NOISE,
                  layer_sizes=PAPER_LAYERS, max_iterations: int = 1500, seed: int = 0,
                  progress: Callable[[float, str], None] | None = None,
                  cancel: Callable[[], bool] | None = None) -> TrainResult:
    """Train the inverse model on ``train`` records and report its error on ``validation``.

    The records give x, ẋ, F and the control (SI). With ``damper`` (the
    forward model of the records) a ``saturation_share`` of extra samples
    teaches the network to ask for the control's limits when the force is out
    of reach (see _saturation_samples). ``previous_control_noise`` (a fraction
    of the control range) blurs the I_(k−1) input of the record samples in
    training (module docstring); the errors reported are on the records' own,
    unblurred samples. progress(fraction, message)
    is called every 50 iterations; cancel() is checked every iteration and
    makes the training raise TrainingCancelled.
    """
    started = time.perf_counter()
    sizes = tuple(int(s) for s in layer_sizes)
    kinds = {r.control_kind for r in list(train) + list(validation)}
    if len(kinds) != 1 or not train or not validation:
        raise InputError("train inverse: give training and validation records of one control kind")
    if not previous_control_noise >= 0:
        raise InputError("train inverse: previous_control_noise must be >= 0")
    inputs, target = _features(train)
    if previous_control_noise > 0:
        inputs = _blur_previous_control(inputs, previous_control_noise * (control_max - control_min),
                                        control_min, control_max, seed)
    if damper is not None and saturation_share > 0:
        extra_in, extra_out = _saturation_samples(damper, train, saturation_share, seed)
        inputs, target = np.vstack([inputs, extra_in]), np.concatenate([target, extra_out])
    mean, std = inputs.mean(0), inputs.std(0)
    std = np.where(std > 0, std, 1.0)
    out_mean, out_std = float(target.mean()), float(target.std()) or 1.0
    xs, ys = (inputs - mean) / std, (target - out_mean) / out_std
    rng = np.random.default_rng(seed)
    w0 = np.concatenate([rng.normal(0.0, 1.0 / math.sqrt(sizes[i]), sizes[i + 1] * sizes[i]).tolist()
                         + [0.0] * sizes[i + 1] for i in range(3)])
    count = [0]

    def step(_w):
        count[0] += 1
        if cancel is not None and cancel():
            raise TrainingCancelled("inverse-model training cancelled")
        if progress is not None and count[0] % 50 == 0:
            progress(min(0.99, count[0] / max_iterations), f"training, iteration {count[0]}")

    run = minimize(_loss_and_gradient, w0, args=(sizes, xs, ys), jac=True, method="L-BFGS-B",
                   callback=step, options={"maxiter": max_iterations, "maxfun": 2 * max_iterations})
    model = InverseModel(layer_sizes=sizes, weights=tuple(run.x), input_mean=tuple(mean), input_std=tuple(std),
                         output_mean=out_mean, output_std=out_std, control_min=control_min,
                         control_max=control_max, control_kind=kinds.pop(),
                         sample_rate=float(train[0].sample_rate))
    span = control_max - control_min
    rms_t, rms_v = (_rms_error(model, records) for records in (train, validation))
    if progress is not None:
        progress(1.0, "training done")
    return TrainResult(model=model, rms_train=rms_t, rms_validation=rms_v, relative_train=rms_t / span,
                       relative_validation=rms_v / span, iterations=int(run.nit),
                       elapsed_s=time.perf_counter() - started, message=str(run.message))


def train_inverse_for(desc: BoucWenDamper, *, duration: float = 30.0, fs: float = 500.0, seed: int = 0,
                      max_iterations: int = 1500, progress=None, cancel=None) -> TrainResult:
    """Train on forward-model data of ``desc`` (seed) and validate on an independent record (seed + 100)."""
    train = training_data(desc, duration, fs, seed)
    validation = training_data(desc, duration / 4.0, fs, seed + 100)
    return train_inverse([train], [validation], control_min=desc.control_min, control_max=desc.control_max,
                         damper=desc, max_iterations=max_iterations, seed=seed, progress=progress, cancel=cancel)


def train_inverse_on_records(desc: BoucWenDamper, records: Sequence[RigRecord], *, validate_fraction: float = 0.2,
                             seed: int = 0, max_iterations: int = 1500, progress=None,
                             cancel=None) -> TrainResult:
    """Train on test-rig records of the damper ``desc`` models (its fit): each record's first
    1 − ``validate_fraction`` trains, its end validates (as in core.damper.identify).

    ``desc`` gives the control range and the saturation samples. The records
    must share one sample rate (I_(k−1) is one sample back); the model runs at it.
    """
    if not records:
        raise InputError("train inverse: no test-rig records to train on")
    if not 0.05 <= validate_fraction <= 0.5:
        raise InputError(f"train inverse: validate fraction must be in 0.05..0.5, got {validate_fraction:g}")
    if any(r.control_kind != desc.control_kind for r in records):
        raise InputError(f"train inverse: the records' control is not the damper's ({desc.control_kind})")
    rates = [r.sample_rate for r in records]
    if max(rates) > 1.01 * min(rates):
        raise InputError(f"train inverse: the records' sample rates differ ({min(rates):g}..{max(rates):g} Hz); "
                         "the inverse model runs at one rate")
    parts = [(r.part(0, split_index(r, validate_fraction)), r.part(split_index(r, validate_fraction), r.n_samples))
             for r in records]
    result = train_inverse([p[0] for p in parts], [p[1] for p in parts], control_min=desc.control_min,
                           control_max=desc.control_max, damper=desc, max_iterations=max_iterations, seed=seed,
                           progress=progress, cancel=cancel)
    return dataclasses.replace(result, data="rig records", validate_fraction=float(validate_fraction))


def _rms_error(model: InverseModel, records: Sequence[RigRecord]) -> float:
    inputs, target = _features(records)
    predicted = model.predict(*inputs.T)
    return float(np.sqrt(np.mean((predicted - target) ** 2)))
