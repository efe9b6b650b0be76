"""ANN inverse model (core.damper.inverse).

References: a plain numpy forward pass of the same network (second method) for the
numba kernel; for the trained model, the trivial predictor (the mean current), whose
rms error is the standard deviation of the current, as the bar to beat on held-out data;
for the saturation samples, the reach interval [F(I_min), F(I_max)] recomputed from the
vectorised loop simulator's z and the force kernel.
"""

import dataclasses

import numpy as np
import pytest

from core.damper.bouc_wen import BoucWenDamper, bouc_wen_force, compile_damper, simulate_loop
from core.damper.identify import split_index
from core.damper.inverse import (DEFAULT_LOW_SATURATION_WEIGHT, DEFAULT_PREVIOUS_CONTROL_NOISE, InverseModel,
                                 TrainingCancelled, _features, _saturation_samples, _unpack, n_weights,
                                 train_inverse, train_inverse_for, train_inverse_on_records, training_data)
from core.damper.synthetic import synthetic_record
from core.errors import InputError


def _numpy_forward(model, inputs):
    W1, b1, W2, b2, W3, b3 = _unpack(np.array(model.weights), model.layer_sizes)
    xs = (inputs - np.array(model.input_mean)) / np.array(model.input_std)
    out = (np.tanh(np.tanh(xs @ W1.T + b1) @ W2.T + b2) @ W3.T + b3)[:, 0]
    return np.clip(out * model.output_std + model.output_mean, model.control_min, model.control_max)


def test_kernel_matches_numpy_forward_pass_and_clips():
    rng = np.random.default_rng(0)
    model = InverseModel(weights=tuple(rng.normal(0, 1.0, n_weights((4, 4, 16, 1)))),
                         input_mean=(0.0, 0.0, 0.0, 1.0), input_std=(0.003, 0.03, 800.0, 0.8),
                         output_mean=1.2, output_std=1.5)
    inputs = np.column_stack([rng.normal(0, 0.003, 500), rng.normal(0, 0.03, 500),
                              rng.normal(0, 800, 500), rng.uniform(0, 2.5, 500)])
    got = model.predict(*inputs.T)
    assert np.allclose(got, _numpy_forward(model, inputs), rtol=0, atol=1e-12)
    assert got.min() == 0.0 and got.max() == 2.5          # the output std makes it hit both limits


def test_the_kernels_tanh_is_libms_to_1e_14():
    # second method: math.tanh (libm) on a dense grid across the whole range an activation meets, near
    # zero on a log scale, beyond the clamp and at zero. The error is absolute (what a network's output
    # feels): the kernel's six squarings multiply e^{2|x|/64}'s rounding by 64, measured 6.0e-15 at most
    import math

    from numba import njit

    from core.damper.inverse import _activate, _tanh

    kernel = njit(lambda x: _tanh(x))
    tiny = np.geomspace(1e-300, 1.0, 3001)
    xs = np.concatenate([np.linspace(-40.0, 40.0, 200001), tiny, -tiny, [0.0, -0.0, 400.0, -400.0, 1e308]])
    got = np.array([kernel(float(x)) for x in xs])
    want = np.array([math.tanh(float(x)) for x in xs])
    assert np.abs(got - want).max() <= 1e-14
    assert kernel(20.5) == 1.0 and kernel(400.0) == 1.0 and kernel(-400.0) == -1.0 and kernel(0.0) == 0.0
    assert math.isnan(kernel(math.nan))
    # the vectorised loop gives every value exactly as the scalar function, wherever it sits in the loop
    # (its vector body and its scalar rest), and leaves the values after ``count`` and the other row alone
    activate = njit(lambda work, row, count: _activate(work, row, count))
    work = np.stack([xs[:1001], xs[1001:2002]])
    activate(work, 1, 997)
    np.testing.assert_array_equal(work[1, :997], got[1001:1998])
    np.testing.assert_array_equal(work[1, 997:], xs[1998:2002])
    np.testing.assert_array_equal(work[0], xs[:1001])


def test_bad_models_are_refused():
    with pytest.raises(InputError):
        InverseModel(layer_sizes=(3, 4, 16, 1), weights=(0.0,) * n_weights((3, 4, 16, 1)))
    with pytest.raises(InputError):
        InverseModel(weights=(0.0,) * 5)


@pytest.fixture(scope="module")
def trained():
    return train_inverse_for(BoucWenDamper.paper(), duration=12.0, fs=500.0, max_iterations=500)


def test_trained_model_beats_the_mean_on_held_out_data(trained):
    validation = training_data(BoucWenDamper.paper(), 4.0, 500.0, seed=321)
    inputs, target = _features([validation])
    error = np.sqrt(np.mean((trained.model.predict(*inputs.T) - target) ** 2))
    assert error < 0.5 * np.std(target)
    assert trained.rms_validation < 0.5 * np.std(target)


def test_the_reported_errors_are_those_of_the_validation_record_recomputed(trained):
    # train_inverse_for validates on forward-model data of seed + 100 over a quarter of the training
    # duration; the error recomputed there with the plain numpy forward pass (inputs x_k, v_k, F_k and
    # I_(k-1), target I_k), and relative to the paper's current range 0-2.5 A (Sec. 3.2)
    record = training_data(BoucWenDamper.paper(), 12.0 / 4.0, 500.0, seed=100)
    inputs = np.column_stack([record.x[1:], record.v[1:], record.force[1:], record.control[:-1]])
    error = np.sqrt(np.mean((_numpy_forward(trained.model, inputs) - record.control[1:]) ** 2))
    assert trained.rms_validation == pytest.approx(error, rel=1e-9)
    assert trained.relative_validation == pytest.approx(error / 2.5, rel=1e-9)


def test_blurring_the_previous_control_makes_the_network_read_the_force():
    # the record holds the control, so an unblurred network leans on I_(k-1); with
    # I_(k-1) shuffled on held-out data the blurred (default) one must lose less. The
    # saturation samples also teach it not to echo, so both go without them here.
    paper = BoucWenDamper.paper()
    train, validation = training_data(paper, 12.0, 500.0, 0), training_data(paper, 3.0, 500.0, 100)
    blurred, echo = (train_inverse([train], [validation], control_min=0.0, control_max=2.5, damper=paper,
                                   saturation_share=0.0, previous_control_noise=noise, max_iterations=500).model
                     for noise in (DEFAULT_PREVIOUS_CONTROL_NOISE, 0.0))
    inputs, target = _features([training_data(paper, 4.0, 500.0, seed=321)])
    inputs[:, 3] = np.random.default_rng(1).permutation(inputs[:, 3])
    errors = [np.sqrt(np.mean((m.predict(*inputs.T) - target) ** 2)) for m in (blurred, echo)]
    assert errors[0] < 0.9 * errors[1]
    with pytest.raises(InputError):
        train_inverse([train], [validation], control_min=0.0, control_max=2.5, previous_control_noise=-0.1)


def test_training_can_be_cancelled():
    with pytest.raises(TrainingCancelled):
        train_inverse_for(BoucWenDamper.paper(), duration=2.0, max_iterations=100, cancel=lambda: True)


def test_saturation_samples_lie_beyond_the_reach_on_the_side_of_their_target():
    paper = BoucWenDamper.paper()
    record = training_data(paper, 4.0, 500.0, seed=11)
    inputs, targets = _saturation_samples(paper, [record], share=0.5, seed=3)
    _, z = simulate_loop(paper, record.t, record.x, record.v, record.control)
    p = compile_damper(paper)
    rows = {(xk, vk): k for k, (xk, vk) in enumerate(zip(record.x, record.v))}
    low = targets == paper.control_min
    assert np.all(low | (targets == paper.control_max))
    assert low.mean() == pytest.approx(DEFAULT_LOW_SATURATION_WEIGHT, abs=0.05)
    negative_velocity = 0
    for (x, v, force, u_prev), is_low in zip(inputs, low):
        k = rows[(x, v)]
        assert u_prev == record.control[k - 1]
        f_min, f_max = (bouc_wen_force(x, v, z[k], u, p) for u in (paper.control_min, paper.control_max))
        outward = np.sign(f_max - f_min) * (-1.0 if is_low else 1.0)   # away from the other limit
        assert (force - (f_min if is_low else f_max)) * outward >= 0.0
        negative_velocity += v < 0
    assert 0.3 * len(inputs) < negative_velocity < 0.7 * len(inputs)   # both directions of motion covered


def test_training_on_rig_records_validates_on_their_held_out_end():
    paper = BoucWenDamper.paper()
    record = synthetic_record(paper, duration=10.0, fs=500.0, rms=0.004, noise=0.02, seed=4, hold=(0.01, 0.3))
    result = train_inverse_on_records(paper, [record], validate_fraction=0.25, max_iterations=300)
    k = split_index(record, 0.25)
    tail = record.part(k, record.n_samples)
    inputs, target = _features([tail])
    error = np.sqrt(np.mean((result.model.predict(*inputs.T) - target) ** 2))
    assert result.rms_validation == pytest.approx(error, rel=1e-12)     # the held-out end, recomputed
    assert error < 0.6 * np.std(target)                                 # far better than the mean current
    assert result.model.sample_rate == pytest.approx(500.0)


def test_training_on_rig_records_refuses_what_it_cannot_use():
    paper = BoucWenDamper.paper()
    fast, slow = (synthetic_record(paper, duration=2.0, fs=fs, seed=1) for fs in (500.0, 250.0))
    with pytest.raises(InputError, match="sample rates differ"):
        train_inverse_on_records(paper, [fast, slow], max_iterations=5)
    volts = dataclasses.replace(paper, control_kind="voltage", control_max=10.0)
    with pytest.raises(InputError, match="control"):
        train_inverse_on_records(volts, [fast], max_iterations=5)
    with pytest.raises(InputError, match="no test-rig records"):
        train_inverse_on_records(paper, [], max_iterations=5)
    with pytest.raises(InputError, match="validate fraction"):
        train_inverse_on_records(paper, [fast], validate_fraction=0.9, max_iterations=5)
