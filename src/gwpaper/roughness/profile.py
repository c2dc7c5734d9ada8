"""Measured (or synthetic) profiles: read a CSV, detrend, estimate the PSD (Welch).

CSV format: ``#`` comment lines, an optional header row, then rows
``distance_m, elevation_m`` (both in metres, distance increasing).  The PSD is the
two-sided PSD in wavenumber r = 1/lambda (cycles/m), m^3 -- the convention of the
paper's PSD figures and of :mod:`gwpaper.roughness.spectra` -- estimated with
``scipy.signal.welch`` (Hann window, 50 % overlap, linear detrend per segment), whose
one-sided density is halved.

The shipped ``gwpaper/data/profile_iso_C_synthetic.csv`` is *synthetic*: ISO 8608 class C
by the sum-of-sinusoids method (:func:`synthesize_iso_profile`, seed 8608), made by
:func:`write_shipped_profile`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np

from ..errors import InputError
from .spectra import ISO_BAND_CPM, ISO_GD_N0, ISO_N0, TargetSpectrum, iso_one_sided

__all__ = [
    "SHIPPED_PROFILE_NAME",
    "SHIPPED_PROFILE_SEED",
    "shipped_profile_path",
    "read_profile_csv",
    "detrend_profile",
    "ProfileSpectrum",
    "welch_psd",
    "profile_spectrum",
    "profile_target",
    "synthesize_iso_profile",
    "write_profile_csv",
    "write_shipped_profile",
]

SHIPPED_PROFILE_NAME = "profile_iso_C_synthetic.csv"
SHIPPED_PROFILE_SEED = 8608
#: shipped profile: 4096 samples at 0.125 m (512 m), class C, ISO band
SHIPPED_PROFILE_SPEC = dict(cls="C", n=4096, dx=0.125, band_cpm=ISO_BAND_CPM, seed=SHIPPED_PROFILE_SEED)

MIN_ROWS = 64


def shipped_profile_path() -> Path:
    """Path of the shipped synthetic ISO class C profile (package data)."""
    return Path(str(resources.files("gwpaper").joinpath("data", SHIPPED_PROFILE_NAME)))


def _one_line(exc: BaseException) -> str:
    return " ".join(str(exc).split()) or type(exc).__name__


def read_profile_csv(path) -> tuple[np.ndarray, np.ndarray]:
    """Read ``distance_m, elevation_m`` rows (m, m); ``#`` lines and one header row skipped.

    Checks: at least 64 rows, finite numbers, distance strictly increasing and uniformly
    spaced to 1 % (a measured profile with jitter is resampled onto its median spacing
    by linear interpolation).  Raises InputError (one line) otherwise.
    """
    p = Path(path)
    label = f"SPECTRUM: profile {str(path)!r}"
    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{label} unreadable: {_one_line(exc)}") from None
    xs: list[float] = []
    hs: list[float] = []
    header_seen = False
    for lineno, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        fields = [f.strip() for f in line.replace(";", ",").split(",")]
        if len(fields) < 2:
            fields = line.split()
        try:
            x, h = float(fields[0]), float(fields[1])
        except (ValueError, IndexError):
            if not xs and not header_seen:
                header_seen = True
                continue
            raise InputError(
                f"{label} line {lineno}: expected two numbers 'distance_m,elevation_m', got {line[:60]!r}"
            ) from None
        xs.append(x)
        hs.append(h)
    if len(xs) < MIN_ROWS:
        raise InputError(f"{label}: needs at least {MIN_ROWS} rows of distance_m,elevation_m, found {len(xs)}")
    x = np.asarray(xs)
    h = np.asarray(hs)
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(h))):
        raise InputError(f"{label}: distance and elevation must be finite numbers")
    d = np.diff(x)
    if np.any(d <= 0):
        raise InputError(f"{label}: distance_m must increase strictly (row {int(np.argmax(d <= 0)) + 2})")
    dx = float(np.median(d))
    if np.max(np.abs(d - dx)) > 0.01 * dx:
        xu = x[0] + dx * np.arange(int(math.floor((x[-1] - x[0]) / dx)) + 1)
        h = np.interp(xu, x, h)
        x = xu
    return x, h


def detrend_profile(h, kind: str = "linear") -> np.ndarray:
    """Remove the mean (``kind="constant"``) or the least-squares line (``"linear"``), m."""
    from scipy.signal import detrend

    return detrend(np.asarray(h, dtype=float), type=kind)


@dataclass(frozen=True)
class ProfileSpectrum:
    """Welch estimate of a profile's PSD.

    r: wavenumbers (cycles/m), DC and Nyquist bins dropped; S_two: two-sided PSD (m^3);
    dx: sample spacing (m); nperseg: segment length (samples); length_m: profile length.
    """

    r: np.ndarray
    S_two: np.ndarray
    dx: float
    nperseg: int
    length_m: float
    variance: float

    @property
    def allowed_band_m(self) -> tuple[float, float]:
        """Resolvable wavelengths (m): 1/r_max (about 2 dx) to 1/r_min (= nperseg dx)."""
        return float(1.0 / self.r[-1]), float(1.0 / self.r[0])

    @property
    def default_band_m(self) -> tuple[float, float]:
        """Default fit band (m): 4 dx to nperseg dx / 2 (away from Nyquist and the first bins)."""
        lo = max(4.0 * self.dx, self.allowed_band_m[0])
        hi = min(0.5 * self.nperseg * self.dx, self.allowed_band_m[1])
        return float(lo), float(hi)

    def psd(self, r):
        """Log-log interpolation of the estimate (m^3); r in cycles/m, inside [r_min, r_max]."""
        r = np.asarray(r, dtype=float)
        good = self.S_two > 0
        return np.exp(np.interp(np.log(r), np.log(self.r[good]), np.log(self.S_two[good]), left=np.nan, right=np.nan))


def welch_psd(h, dx: float, nperseg: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Two-sided PSD in cycles/m (m^3) of a uniformly sampled profile (spacing dx, m).

    ``scipy.signal.welch`` with fs = 1/dx samples per metre, Hann window, 50 % overlap,
    linear detrend per segment, ``scaling="density"``; its one-sided density is halved.
    Default ``nperseg``: the largest power of two <= n/4 (about 7 segments).
    Returns (r, S_two) without the DC and Nyquist bins.
    """
    from scipy.signal import welch

    h = np.asarray(h, dtype=float)
    if nperseg is None:
        nperseg = 2 ** int(math.floor(math.log2(max(len(h) // 4, 16))))
    nperseg = int(min(nperseg, len(h)))
    f, P = welch(h, fs=1.0 / dx, window="hann", nperseg=nperseg, noverlap=nperseg // 2,
                 detrend="linear", scaling="density", return_onesided=True)
    sl = slice(1, -1) if nperseg % 2 == 0 else slice(1, None)
    return f[sl], P[sl] / 2.0


def profile_spectrum(x, h, nperseg: int | None = None) -> ProfileSpectrum:
    """Detrend (linear) and Welch-estimate a profile read by :func:`read_profile_csv`."""
    x = np.asarray(x, dtype=float)
    dx = float(np.median(np.diff(x)))
    hd = detrend_profile(h)
    r, S = welch_psd(hd, dx, nperseg)
    if nperseg is None:
        nperseg = 2 ** int(math.floor(math.log2(max(len(hd) // 4, 16))))
    return ProfileSpectrum(r=r, S_two=S, dx=dx, nperseg=int(min(nperseg, len(hd))),
                           length_m=float(x[-1] - x[0] + dx), variance=float(np.var(hd)))


def profile_target(path) -> TargetSpectrum:
    """A profile CSV as a fit target: its Welch two-sided PSD, interpolated log-log."""
    x, h = read_profile_csv(path)
    spec = profile_spectrum(x, h)
    if not np.any(spec.S_two > 0):
        raise InputError(f"SPECTRUM: profile {str(path)!r} has zero power (a flat profile)")
    return TargetSpectrum(
        name=f"profile:{path}",
        psd=spec.psd,
        default_band_m=spec.default_band_m,
        allowed_band_m=spec.allowed_band_m,
        description=f"Welch PSD of {Path(path).name} ({len(x)} rows, dx = {spec.dx:g} m)",
    )


# --- synthesis --------------------------------------------------------------------------

def synthesize_iso_profile(cls: str = "C", n: int = 4096, dx: float = 0.125,
                           band_cpm=ISO_BAND_CPM, seed: int = SHIPPED_PROFILE_SEED):
    """ISO 8608 profile by the sum of sinusoids (standards.md), seeded.

    ``h(x) = sum_i sqrt(2 G_d(n_i) dn) cos(2 pi n_i x + phase_i)`` with n_i = k / (n dx)
    (the harmonics of the profile length, so dn = 1/(n dx)) inside ``band_cpm``
    (cycles/m), phases uniform on [0, 2 pi) from ``numpy.random.default_rng(seed)``.
    Its variance is ``sum G_d(n_i) dn``, the one-sided band integral of G_d.
    Returns (x, h) in m, x = 0, dx, ..., (n-1) dx.
    """
    if cls.upper() not in ISO_GD_N0:
        raise InputError(f"cls: ISO 8608 class {cls!r} unknown; allowed A..H")
    length = n * dx
    dn = 1.0 / length
    k = np.arange(int(math.ceil(band_cpm[0] * length)), int(math.floor(band_cpm[1] * length)) + 1)
    ni = k * dn
    if ni[-1] >= 0.5 / dx:
        raise InputError(f"dx: {dx} m cannot resolve {band_cpm[1]} cycles/m; need dx < {0.5 / band_cpm[1]:.4g} m")
    amp = np.sqrt(2.0 * iso_one_sided(ni, cls) * dn)
    phase = np.random.default_rng(seed).uniform(0.0, 2.0 * math.pi, size=ni.size)
    x = dx * np.arange(n)
    h = np.zeros(n)
    for j0 in range(0, ni.size, 256):  # chunks keep memory small
        sl = slice(j0, j0 + 256)
        h += np.cos(2.0 * math.pi * np.outer(x, ni[sl]) + phase[sl]) @ amp[sl]
    return x, h


def write_profile_csv(path, x, h, header_lines: list[str] = ()) -> Path:
    """Write ``# header`` lines, ``distance_m,elevation_m`` and rows (m, 7 decimals)."""
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    lines = [f"# {s}" for s in header_lines]
    lines.append("distance_m,elevation_m")
    lines.extend(f"{xi:.4f},{hi:.7f}" for xi, hi in zip(x, h))
    p.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return p


def write_shipped_profile(path=None) -> Path:
    """(Re)make ``gwpaper/data/profile_iso_C_synthetic.csv`` from SHIPPED_PROFILE_SPEC."""
    spec = SHIPPED_PROFILE_SPEC
    x, h = synthesize_iso_profile(**spec)
    lo, hi = spec["band_cpm"]
    header = [
        "SYNTHETIC road profile -- not measured data.",
        f"ISO 8608 class {spec['cls']}: one-sided G_d(n) = {ISO_GD_N0[spec['cls']]:.6g} m^3 (n/{ISO_N0})^-2, n in cycles/m.",
        "Method: sum of sinusoids, h(x) = sum sqrt(2 G_d(n_i) dn) cos(2 pi n_i x + phase_i),",
        f"  n_i = k/(N dx) in {lo}-{hi} cycles/m, dn = 1/(N dx), phases uniform [0, 2 pi).",
        f"Seed: numpy.random.default_rng({spec['seed']}); N = {spec['n']} samples, dx = {spec['dx']} m.",
        "Made by gwpaper.roughness.profile.write_shipped_profile(). Units: distance m, elevation m.",
    ]
    return write_profile_csv(path or shipped_profile_path(), x, h, header)


if __name__ == "__main__":  # pragma: no cover
    print(write_shipped_profile())
