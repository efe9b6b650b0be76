"""Random track irregularity synthesised from a PSD, and its rail form.

Frame: track frame, x (= distance s) forward along the track, y to the left,
z up; left/right as seen facing forward. Components: vertical z_v [m],
alignment y_a [m] (lateral, positive to the left), cross-level θc [rad] (an
angle, positive when the left rail is higher) and gauge y_g [m] (positive
when the gauge is wider than nominal). The rails follow from them as in the
paper's eq. (9) read with its errata (../shared/paper/README.md):

    z_left  = z_v + b·θc        z_right = z_v − b·θc
    y_left  = y_a + y_g/2       y_right = y_a − y_g/2

with b the half distance between the rolling circles, so the rails' height
difference is 2b·θc and, y being positive to the left, a positive y_g moves the
left rail left and the right rail right: a wider gauge.

Synthesis (``generate_irregularity``): the spectral representation method
(Shinozuka & Deodatis, Appl. Mech. Rev. 44(4), 1991) evaluated by one inverse
FFT. On the FFT grid Ω_k = k·ΔΩ, ΔΩ = 2π/(N·dx), each harmonic inside the
wavelength band gets the amplitude a_k = sqrt(2·S(Ω_k)·ΔΩ) and a phase drawn
uniformly in [0, 2π), and x(s) = Σ a_k cos(Ω_k s + φ_k). Deterministic
amplitudes make the variance of every realisation exactly Σ S(Ω_k)·ΔΩ (the
band integral of the PSD up to the rectangle rule), and the FFT makes 10 km at
dx = 0.25 m take milliseconds where an explicit sum of harmonics would take
minutes. The track is periodic with period N·dx.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np
from scipy import signal as sp_signal

from core.errors import InputError
from core.params import check_ranges, param
from core.track.spectra import COMPONENTS, HALF_GAUGE, ChineseSpectrum, GermanSpectrum, TablePsd


@dataclass(frozen=True)
class IrregularitySettings:
    """How to synthesise a random irregularity: spectrum, length, spacing, band, seed.

    The four components come from independent random streams of ``seed``
    (numpy SeedSequence.spawn), so the same settings give bit-identical tracks.
    """

    spectrum: GermanSpectrum | ChineseSpectrum | TablePsd = field(default_factory=GermanSpectrum.low)
    length: float = param(1000.0, "m", 0.0, 1e6, lo_open=True, label="track length",
                          doc="Length of the generated track; samples at s = 0, dx, ..., <= length.")
    dx: float = param(0.25, "m", 0.0, 10.0, lo_open=True, label="spacing",
                      doc="Distance between samples; at most half the shortest wavelength.")
    seed: int = param(1, "", 0, None, label="seed",
                      doc="Seed of the random phases: same seed, same track.")
    min_wavelength: float = param(1.0, "m", 0.0, 1e4, lo_open=True, label="shortest wavelength",
                                  doc="Shortest wavelength synthesised.")
    max_wavelength: float = param(80.0, "m", 0.0, 1e4, lo_open=True, label="longest wavelength",
                                  doc="Longest wavelength synthesised.")
    half_gauge: float = param(HALF_GAUGE, "m", 0.3, 1.2, label="half gauge b",
                              doc="Half the lateral distance between the rolling circles.")
    amplitude_scale: float = param(1.0, "", 0.0, 10.0, label="amplitude scale",
                                   doc="Factor on every irregularity amplitude (the PSD by its square).")

    def __post_init__(self):
        if not isinstance(self.seed, (int, np.integer)) or isinstance(self.seed, bool):
            raise InputError(f"IrregularitySettings.seed = {self.seed!r} must be a whole number")
        object.__setattr__(self, "seed", int(self.seed))  # a numpy integer (read from a file) as int
        check_ranges(self)
        if not self.min_wavelength < self.max_wavelength:
            raise InputError(f"IrregularitySettings: min_wavelength ({self.min_wavelength:g} m) must be "
                             f"smaller than max_wavelength ({self.max_wavelength:g} m)")
        if self.dx > self.min_wavelength / 2:
            raise InputError(f"IrregularitySettings: dx ({self.dx:g} m) must be at most half of "
                             f"min_wavelength ({self.min_wavelength:g} m) to resolve it (Nyquist)")
        if self.length < self.max_wavelength:
            raise InputError(f"IrregularitySettings: length ({self.length:g} m) must be at least "
                             f"max_wavelength ({self.max_wavelength:g} m)")


@dataclass(frozen=True, eq=False)
class RailIrregularity:
    """Irregularity of the left and right rails at distances ``s`` [m], each shape (N,).

    z positive up [m], y positive to the left [m] (track frame).
    """

    s: np.ndarray
    z_left: np.ndarray
    z_right: np.ndarray
    y_left: np.ndarray
    y_right: np.ndarray


@dataclass(frozen=True, eq=False)
class TrackIrregularity:
    """The four irregularity components at distances ``s`` [m], each shape (N,).

    ``vertical`` [m], ``alignment`` [m], ``crosslevel`` [rad], ``gauge`` [m]
    (signs in the module docstring); ``half_gauge`` b [m] links cross-level
    angle and rail heights.
    """

    s: np.ndarray
    vertical: np.ndarray
    alignment: np.ndarray
    crosslevel: np.ndarray
    gauge: np.ndarray
    half_gauge: float = HALF_GAUGE

    def component(self, name: str) -> np.ndarray:
        """The component ``name`` (one of COMPONENTS), shape (N,)."""
        if name not in COMPONENTS:
            raise InputError(f"unknown irregularity component {name!r} (known: {', '.join(COMPONENTS)})")
        return getattr(self, name)

    def rails(self) -> RailIrregularity:
        """Left and right rail irregularities (the module docstring's relations)."""
        height = self.half_gauge * self.crosslevel
        half_gauge_change = 0.5 * self.gauge
        return RailIrregularity(s=self.s,
                                z_left=self.vertical + height, z_right=self.vertical - height,
                                y_left=self.alignment + half_gauge_change,
                                y_right=self.alignment - half_gauge_change)


def sample_count(length: float, dx: float) -> int:
    """Number of samples s = 0, dx, 2dx, ... not beyond ``length`` [m] (within rounding)."""
    return int(math.floor(length / dx + 1e-9)) + 1


def band_harmonics(settings: IrregularitySettings) -> tuple[np.ndarray, np.ndarray, float]:
    """The FFT-grid wavenumbers of a track, which of them are in the band, and ΔΩ.

    Returns (omega [rad/m] shape (N//2+1,), in_band bool mask of that shape,
    delta_omega [rad/m]); N = sample_count(length, dx). The zero and Nyquist
    harmonics are never in the band (they cannot carry a random phase).
    """
    n = sample_count(settings.length, settings.dx)
    delta_omega = 2.0 * math.pi / (n * settings.dx)
    omega = delta_omega * np.arange(n // 2 + 1)
    in_band = (omega >= 2.0 * math.pi / settings.max_wavelength) & (omega <= 2.0 * math.pi / settings.min_wavelength)
    in_band[0] = False
    if n % 2 == 0:
        in_band[-1] = False
    return omega, in_band, delta_omega


def generate_irregularity(settings: IrregularitySettings) -> TrackIrregularity:
    """Synthesise the four irregularity components described by ``settings``.

    Spectral representation with random phases by inverse FFT (module
    docstring). Each component uses its own stream spawned from
    ``settings.seed``; the phases of every FFT harmonic are drawn whatever the
    band, so a harmonic keeps its phase when the band changes. Arrays of
    shape (N,) with N = sample_count(length, dx), read-only: the last few tracks
    are kept (``_recent``) and handed out again for the same settings, so a study's
    hundreds of cases on one seed synthesise it once (an 8 km track at 0.25 m is
    an FFT of 32 001 points: about 0.1 s, a quarter of a 20 s case's own time).
    """
    try:
        hash(settings)
    except TypeError:  # a spectrum holding arrays (a PSD table): not kept
        return _synthesise(settings)
    return _recent(settings)


@functools.lru_cache(maxsize=4)
def _recent(settings: IrregularitySettings) -> TrackIrregularity:
    """The latest tracks generated, by their (hashable) settings."""
    return _synthesise(settings)


def _synthesise(settings: IrregularitySettings) -> TrackIrregularity:
    """generate_irregularity without the recent tracks."""
    n = sample_count(settings.length, settings.dx)
    omega, in_band, delta_omega = band_harmonics(settings)
    streams = np.random.SeedSequence(settings.seed).spawn(len(COMPONENTS))
    components = {}
    for name, stream in zip(COMPONENTS, streams):
        phases = np.random.default_rng(stream).uniform(0.0, 2.0 * math.pi, omega.size)
        density = np.where(in_band, settings.spectrum.psd(name, omega, settings.half_gauge), 0.0)
        amplitude = settings.amplitude_scale * np.sqrt(2.0 * density * delta_omega)
        # irfft(X)[j] = (1/N)·Σ (X_k e^{iΩ_k s_j} + c.c.), so X_k = (N/2)·a_k·e^{iφ_k} gives Σ a_k cos(Ω_k s_j + φ_k)
        components[name] = np.fft.irfft(0.5 * n * amplitude * np.exp(1j * phases), n=n)
    s = settings.dx * np.arange(n)
    for values in (s, *components.values()):
        values.setflags(write=False)
    return TrackIrregularity(s=s, half_gauge=settings.half_gauge, **components)


def estimate_psd(signal: np.ndarray, dx: float,
                 segment_length: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Welch estimate of the one-sided PSD of ``signal`` sampled every ``dx`` [m].

    Hann segments of ``segment_length`` [m] (default: an eighth of the record)
    overlapping by half, mean removed per segment. Returns (omega [rad/m],
    PSD [unit²/(rad/m)]), both shape (M,), normalised like ``psd`` so the two
    overlay: the Welch density per cycle/m divided by 2π, since S_f df = S_Ω dΩ.
    """
    x = np.asarray(signal, dtype=float)
    if x.ndim != 1 or x.size < 8:
        raise InputError(f"estimate_psd needs a 1-D signal of at least 8 samples, got shape {x.shape}")
    if not (dx > 0 and math.isfinite(dx)):
        raise InputError(f"estimate_psd: dx = {dx:g} m must be a positive number")
    if segment_length is None:
        nperseg = x.size // 8
    else:
        nperseg = int(round(segment_length / dx))
        if not 8 <= nperseg <= x.size:
            raise InputError(f"estimate_psd: segment_length = {segment_length:g} m must span 8 samples "
                             f"to the whole record ({x.size * dx:g} m)")
    f, density_f = sp_signal.welch(x, fs=1.0 / dx, window="hann", nperseg=nperseg,
                                   detrend="constant", scaling="density")
    return 2.0 * math.pi * f, density_f / (2.0 * math.pi)


def lateral_kink(s, position: float, length: float, amplitude: float) -> np.ndarray:
    """A single smooth lateral pulse, to add to the alignment for critical-speed runs.

    y(s) = amplitude·(1 − cos(2π(s − position)/length))/2 for position <= s <=
    position + length, else 0: one period of a (1 − cos) shape with peak
    ``amplitude`` [m] at its middle, continuous with its slope at both ends.
    ``s`` [m] any shape; returns y [m] of the same shape (positive to the left).
    """
    if not (length > 0 and math.isfinite(length)):
        raise InputError(f"lateral_kink: length = {length:g} m must be a positive number")
    phase = (np.asarray(s, dtype=float) - position) / length
    inside = (phase >= 0.0) & (phase <= 1.0)
    return np.where(inside, 0.5 * amplitude * (1.0 - np.cos(2.0 * math.pi * phase)), 0.0)
