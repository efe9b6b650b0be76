"""Tests of core.track.irregularity: synthesis against the analytic PSDs, seeds, rails, kink.

Frame: track frame, x forward, y left, z up.
"""

import itertools
import math

import numpy as np
import pytest
from scipy import integrate
from scipy import signal as sp_signal

from core.errors import InputError
from core.track import (
    COMPONENTS, ChineseSpectrum, GermanSpectrum, IrregularitySettings, TablePsd, band_harmonics,
    default_band, estimate_psd, generate_irregularity, lateral_kink, psd, sample_count,
)

DX = 0.25
LONG = 10000.0   # a 10 km track: 40 001 samples


def _settings(spectrum=None, **kwargs):
    spectrum = spectrum or GermanSpectrum.low()
    lo, hi = default_band(spectrum)
    values = dict(spectrum=spectrum, length=LONG, dx=DX, min_wavelength=lo, max_wavelength=hi)
    values.update(kwargs)
    return IrregularitySettings(**values)


def _octave_bands(omega_min, omega_max):
    """Octaves [a, 2a) from 1.25·Ω_min up to Ω_max/1.25: clear of the band edges' leakage."""
    bands, a = [], 1.25 * omega_min
    while 2 * a <= omega_max / 1.25:
        bands.append((a, 2 * a))
        a *= 2
    return bands


# --- settings -----------------------------------------------------------------------------

def test_default_settings_are_the_papers_german_low_track():
    settings = IrregularitySettings()
    assert settings.spectrum == GermanSpectrum.low()
    assert (settings.length, settings.dx, settings.min_wavelength, settings.max_wavelength,
            settings.half_gauge) == (1000.0, 0.25, 1.0, 80.0, 0.7465)


@pytest.mark.parametrize("kwargs, message", [
    (dict(min_wavelength=10.0, max_wavelength=10.0), "min_wavelength .* smaller than max_wavelength"),
    (dict(dx=0.6), r"dx \(0.6 m\) must be at most half of min_wavelength"),
    (dict(length=50.0), r"length \(50 m\) must be at least max_wavelength"),
    (dict(dx=0.0), "IrregularitySettings.dx"),
    (dict(seed=-1), "IrregularitySettings.seed"),
    (dict(seed=1.5), "whole number"),
    (dict(half_gauge=2.0), "IrregularitySettings.half_gauge"),
    (dict(amplitude_scale=float("nan")), "finite"),
])
def test_settings_refuse_bad_values(kwargs, message):
    with pytest.raises(InputError, match=message):
        IrregularitySettings(**kwargs)


def test_settings_accept_the_nyquist_limit():
    assert IrregularitySettings(dx=0.5, min_wavelength=1.0).dx == 0.5


def test_settings_take_numpy_integers_as_seeds_and_check_them():
    assert type(IrregularitySettings(seed=np.int64(5)).seed) is int
    with pytest.raises(InputError, match="IrregularitySettings.seed"):
        IrregularitySettings(seed=np.int64(-5))


# --- synthesis against the analytic PSD ----------------------------------------------------

@pytest.mark.parametrize("spectrum", [GermanSpectrum.low(), GermanSpectrum.high(), ChineseSpectrum()],
                         ids=["german-low", "german-high", "chinese"])
def test_welch_psd_of_generated_tracks_matches_the_analytic_psd_in_octave_bands(spectrum):
    # Welch estimates (1000 m Hann segments, 50 % overlap: 19 segments per 10 km track) of 4 seeds,
    # averaged over each octave and compared with the analytic PSD averaged over the same bins.
    # Tolerance: for a Gaussian process each bin's estimate has a relative standard deviation of
    # about 1/sqrt(19/1.06) = 0.24 (Welch's overlap correction for Hann at 50 %); the narrowest
    # octave holds ~16 bins (~11 independent), and 4 seeds divide by 2 more: sigma ≈ 3.6 %.
    # The synthesised process has deterministic amplitudes, which only lowers the spread
    # (measured: 1-2 % per octave at 4 seeds). 10 % is ≥ 2.8 Gaussian sigmas, yet a lost factor 2
    # (one- vs two-sided), 2π (per cycle vs per radian) or a wrong ΔΩ is caught many times over.
    omega_min, omega_max = 2 * math.pi / default_band(spectrum)[1], 2 * math.pi / default_band(spectrum)[0]
    bands = _octave_bands(omega_min, omega_max)
    estimates = {c: 0.0 for c in COMPONENTS}
    seeds = (11, 12, 13, 14)
    for seed in seeds:
        track = generate_irregularity(_settings(spectrum, seed=seed))
        for c in COMPONENTS:
            omega, density = estimate_psd(track.component(c), DX, segment_length=1000.0)
            estimates[c] = estimates[c] + density / len(seeds)
    for c in COMPONENTS:
        analytic = psd(spectrum, c, omega, 0.7465)
        for a, b in bands:
            inside = (omega >= a) & (omega < b)
            ratio = estimates[c][inside].mean() / analytic[inside].mean()
            assert ratio == pytest.approx(1.0, abs=0.10), (c, a, b)


def test_generated_track_has_no_power_outside_the_band():
    # German spectra are nonzero at every wavenumber, so power outside the band would be visible.
    # Hann leakage from inside the band is < 1e-6 of the analytic PSD there (sidelobes fall as
    # 1/n³ from -31 dB); 1e-3 leaves room and is still far below any in-band level. The two lowest
    # bins are left out: removing each segment's mean puts that mean's window spectrum there.
    spectrum = GermanSpectrum.low()
    track = generate_irregularity(_settings(spectrum, seed=5, min_wavelength=2.0, max_wavelength=50.0))
    for c in COMPONENTS:
        omega, density = estimate_psd(track.component(c), DX, segment_length=1000.0)
        analytic = psd(spectrum, c, omega)
        outside = ((omega > omega[1]) & (omega < 0.5 * 2 * math.pi / 50.0)) | (omega > 1.5 * 2 * math.pi / 2.0)
        assert np.all(density[outside] < 1e-3 * analytic[outside]), c


@pytest.mark.parametrize("spectrum", [
    GermanSpectrum.low(), ChineseSpectrum(),
    TablePsd(wavenumber=(0.05, 0.5, 7.0), vertical=(1e-4, 1e-6, 1e-10), alignment=(2e-5, 3e-7, 4e-11),
             crosslevel=(1e-5, 1e-6, 1e-9), gauge=(1e-6, 1e-7, 1e-12)),
], ids=["german-low", "chinese", "table"])
def test_variance_equals_the_integral_of_the_psd_over_the_band(spectrum):
    # Parseval: with deterministic amplitudes the variance is Σ S(Ω_k)ΔΩ, a rectangle rule of the
    # band integral. Its error is at most ΔΩ·(S(Ω_min) + S(Ω_max)) at the band edges (where the
    # first and last harmonic sit up to one ΔΩ inside) plus a curvature term far below 0.1 %.
    settings = _settings(spectrum, seed=3)
    track = generate_irregularity(settings)
    omega_min, omega_max = 2 * math.pi / settings.max_wavelength, 2 * math.pi / settings.min_wavelength
    delta_omega = band_harmonics(settings)[2]
    for c in COMPONENTS:
        points = np.geomspace(omega_min, omega_max, 60)   # integrate piecewise: the table has kinks
        reference = sum(integrate.quad(lambda w: float(psd(spectrum, c, w)), a, b)[0]
                        for a, b in zip(points[:-1], points[1:]))
        edges = delta_omega * float(psd(spectrum, c, omega_min) + psd(spectrum, c, omega_max))
        variance = np.mean((track.component(c) - track.component(c).mean()) ** 2)
        assert variance == pytest.approx(reference, abs=edges + 1e-3 * reference), c


def test_amplitude_scale_scales_every_component():
    plain = generate_irregularity(_settings(seed=4, length=1000.0))
    scaled = generate_irregularity(_settings(seed=4, length=1000.0, amplitude_scale=2.5))
    for c in COMPONENTS:
        np.testing.assert_allclose(scaled.component(c), 2.5 * plain.component(c), rtol=1e-12, atol=0)


# --- seeds and independence ----------------------------------------------------------------

def test_a_recent_track_is_handed_out_again_and_cannot_be_changed():
    # a study's cases on one seed share its track: the same settings give the same (read-only) arrays,
    # other settings their own, and a track pushed out of the recent ones is synthesised again, equal
    first = generate_irregularity(_settings(seed=11, length=1000.0))
    assert generate_irregularity(_settings(seed=11, length=1000.0)) is first
    assert generate_irregularity(_settings(seed=11, length=1200.0)) is not first
    with pytest.raises(ValueError):
        first.vertical[0] = 1.0
    for seed in range(20, 30):
        generate_irregularity(_settings(seed=seed, length=500.0))
    again = generate_irregularity(_settings(seed=11, length=1000.0))
    assert again is not first and all(np.array_equal(again.component(c), first.component(c)) for c in COMPONENTS)


def test_same_seed_gives_identical_arrays_and_another_seed_differs():
    from core.track.irregularity import _synthesise

    first = generate_irregularity(_settings(seed=7, length=2000.0))
    again = _synthesise(_settings(seed=7, length=2000.0))  # synthesised afresh, not the recent track
    other = generate_irregularity(_settings(seed=8, length=2000.0))
    for c in COMPONENTS:
        assert np.array_equal(first.component(c), again.component(c))
        # different phases: the tracks are uncorrelated, not merely a little different
        assert abs(np.corrcoef(first.component(c), other.component(c))[0, 1]) < 0.5
    assert np.array_equal(first.s, DX * np.arange(sample_count(2000.0, DX)))
    assert first.s[-1] == 2000.0


def test_the_four_components_are_independent():
    # Magnitude-squared coherence of independent signals averages ~1/K over K Welch segments
    # (here K ≈ 79 of 250 m): measured 0.013-0.015. Shared or shifted phases give coherence 1.
    track = generate_irregularity(_settings(seed=3))
    for a, b in itertools.combinations(COMPONENTS, 2):
        f, coherence = sp_signal.coherence(track.component(a), track.component(b), fs=1 / DX, nperseg=1000)
        omega = 2 * math.pi * f
        inside = (omega > 2 * math.pi / 80) & (omega < 2 * math.pi)
        assert coherence[inside].mean() < 0.05, (a, b)


# --- rails -----------------------------------------------------------------------------------

def test_rails_follow_the_corrected_eq_9():
    track = generate_irregularity(_settings(seed=2, length=500.0, half_gauge=0.75))
    rails = track.rails()
    # the height difference is 2b·θc, the mean height is z_v
    np.testing.assert_allclose(rails.z_left - rails.z_right, 2 * 0.75 * track.crosslevel, rtol=1e-12, atol=1e-18)
    np.testing.assert_allclose(0.5 * (rails.z_left + rails.z_right), track.vertical, rtol=1e-12, atol=1e-18)
    # y positive to the left: left minus right rail position is the gauge widening y_g
    np.testing.assert_allclose(rails.y_left - rails.y_right, track.gauge, rtol=1e-12, atol=1e-18)
    np.testing.assert_allclose(0.5 * (rails.y_left + rails.y_right), track.alignment, rtol=1e-12, atol=1e-18)
    assert rails.s is track.s


def test_component_by_name():
    track = generate_irregularity(_settings(seed=2, length=100.0))
    assert track.component("gauge") is track.gauge
    with pytest.raises(InputError, match="unknown irregularity component"):
        track.component("twist")


# --- the estimator on its own ----------------------------------------------------------------

def test_estimate_psd_of_white_noise_is_its_closed_form():
    # White noise of variance σ² sampled every dx has the one-sided PSD σ²·dx/π per rad/m
    # (σ²·dx per cycle/m two-sided, doubled, divided by 2π); its integral up to π/dx is σ².
    rng = np.random.default_rng(0)
    sigma, dx = 3e-3, 0.5
    noise = rng.normal(0.0, sigma, 2 ** 18)
    omega, density = estimate_psd(noise, dx, segment_length=256 * dx)
    assert omega[-1] == pytest.approx(math.pi / dx)
    assert density[1:-1].mean() == pytest.approx(sigma ** 2 * dx / math.pi, rel=0.01)


def test_estimate_psd_of_a_sine_integrates_to_its_mean_square():
    # A sine of amplitude a has the mean square a²/2, all of it near its wavenumber.
    dx, a, wavelength = 0.25, 2e-3, 25.0
    s = dx * np.arange(40000)
    omega, density = estimate_psd(a * np.sin(2 * math.pi * s / wavelength), dx, segment_length=500.0)
    assert np.sum(density) * (omega[1] - omega[0]) == pytest.approx(a ** 2 / 2, rel=1e-3)
    assert omega[np.argmax(density)] == pytest.approx(2 * math.pi / wavelength, abs=omega[1])


def test_estimate_psd_refuses_bad_input():
    with pytest.raises(InputError, match="segment_length"):
        estimate_psd(np.zeros(100), 0.25, segment_length=1000.0)
    with pytest.raises(InputError, match="1-D"):
        estimate_psd(np.zeros((10, 10)), 0.25)
    with pytest.raises(InputError, match="dx"):
        estimate_psd(np.zeros(100), 0.0)


# --- deterministic excitation ----------------------------------------------------------------

def test_lateral_kink_is_one_smooth_one_minus_cosine_period():
    s = np.linspace(0.0, 100.0, 100001)
    y = lateral_kink(s, position=40.0, length=20.0, amplitude=6e-3)
    assert y[s < 40.0].max() == 0.0 and y[s > 60.0].max() == 0.0
    assert lateral_kink(50.0, 40.0, 20.0, 6e-3) == pytest.approx(6e-3)              # peak at the middle
    assert lateral_kink(45.0, 40.0, 20.0, 6e-3) == pytest.approx(3e-3)              # (1 − cos 90°)/2
    # area of a·(1 − cos)/2 over one period is a·length/2
    assert np.trapezoid(y, s) == pytest.approx(6e-3 * 20.0 / 2, rel=1e-6)
    # continuous with its slope: the largest step between neighbours is that of the steepest part
    steepest = 6e-3 * math.pi / 20.0 * (s[1] - s[0])
    assert np.max(np.abs(np.diff(y))) == pytest.approx(steepest, rel=1e-3)
    with pytest.raises(InputError, match="length"):
        lateral_kink(s, 40.0, 0.0, 1e-3)
