"""Shaping filters driven by white noise (paper Ch. 2.2-2.3.1, eqs 2.1-2.17).

Conventions
-----------
The paper writes every filter in terms of a wavenumber ``r`` and a filter wavenumber
``r_f`` (1/m) and calls every PSD two-sided (eq 2.9).  The transfer functions below are
those of the paper's differential equations (eqs 2.1, 2.6) with ``d/dx -> i r``; that
substitution is exact when ``r`` is the *angular* wavenumber (rad/m).  The paper also
calls ``r`` "the inverse of wavelength"; the two readings differ by 2 pi in ``r`` and are
kept apart in :mod:`gwpaper.roughness.domains` and :mod:`gwpaper.roughness.spectra`.
The functions here are dimensionless in ``r/r_f`` and are valid for either reading as
long as ``r`` and ``r_f`` share units.

Units: ``S0`` is the two-sided white-noise intensity (m^3 for a spatial process in
metres, i.e. m^2 per unit wavenumber); ``q0 = 2 pi S0`` is the strength (eq 2.15);
``Delta_c = 1/r_f`` is the correlation distance (m).
"""
from __future__ import annotations

import math

import numpy as np

__all__ = [
    "transfer_first_order",
    "transfer_first_order_derivative",
    "transfer_second_order",
    "abs2_first_order",
    "abs2_first_order_derivative",
    "abs2_second_order",
    "psd_from_intensity",
    "first_order_psd",
    "second_order_psd",
    "filter_variances",
    "strength_from_intensity",
    "intensity_from_strength",
    "first_order_variance",
    "first_order_autocovariance",
    "first_order_autocorrelation",
]


def transfer_first_order(r, r_f):
    """H(r) between W_d and h_d for ``h_d'/r_f + h_d = W_d`` (eqs 2.1-2.2).

    ``H(r) = 1 / (1 + i r/r_f)``; ``r`` and ``r_f`` in the same units (1/m). Complex.
    """
    u = np.asarray(r, dtype=float) / r_f
    return 1.0 / (1.0 + 1j * u)


def transfer_first_order_derivative(r, r_f):
    """H(r) between W_d and ``h_d'/r_f`` for the first-order filter (eq 2.4).

    The paper prints ``(r/r_f) / (1 + (r/r_f) i)``; differentiating eq 2.1 gives the
    factor ``i r/r_f``, which has the same modulus, so |H|^2 (eq 2.5) is unaffected.
    Returned here with the ``i`` (the phase of a derivative). Complex, dimensionless.
    """
    u = np.asarray(r, dtype=float) / r_f
    return 1j * u / (1.0 + 1j * u)


def transfer_second_order(r, r_f, xi_f):
    """H(r) for ``h_d''/r_f^2 + (2 xi_f/r_f) h_d' + h_d = W_d`` (eqs 2.6-2.7).

    ``H(r) = 1 / (1 - (r/r_f)^2 + 2 i xi_f r/r_f)``. Complex, dimensionless.
    """
    u = np.asarray(r, dtype=float) / r_f
    return 1.0 / (1.0 - u**2 + 2j * xi_f * u)


def abs2_first_order(r, r_f):
    """|H(r)|^2 = 1 / (1 + (r/r_f)^2) for the first-order filter (eq 2.3). Equals 0.5 at r = r_f."""
    u = np.asarray(r, dtype=float) / r_f
    return 1.0 / (1.0 + u**2)


def abs2_first_order_derivative(r, r_f):
    """|H(r)|^2 = (r/r_f)^2 / (1 + (r/r_f)^2) between W_d and h_d'/r_f (eq 2.5): a high-pass."""
    u = np.asarray(r, dtype=float) / r_f
    return u**2 / (1.0 + u**2)


def abs2_second_order(r, r_f, xi_f):
    """|H(r)|^2 = 1 / ((1 - (r/r_f)^2)^2 + (2 xi_f r/r_f)^2) (eq 2.8); 1/(2 xi_f)^2 at r = r_f."""
    u = np.asarray(r, dtype=float) / r_f
    return 1.0 / ((1.0 - u**2) ** 2 + (2.0 * xi_f * u) ** 2)


def psd_from_intensity(abs2_h, S0):
    """Two-sided PSD of the filter output, ``S_hh(r) = |H(r)|^2 S0`` (eq 2.9).

    ``S0`` is the white-noise intensity (m^3 for a spatial process); result in the units of S0.
    """
    return np.asarray(abs2_h, dtype=float) * S0


def first_order_psd(r, S0, r_f):
    """Two-sided PSD ``S0 / (1 + (r/r_f)^2)`` of the first-order filter (eqs 2.3, 2.9), units of S0."""
    return psd_from_intensity(abs2_first_order(r, r_f), S0)


def second_order_psd(r, S0, r_f, xi_f):
    """Two-sided PSD ``S0 |H(r)|^2`` of the second-order filter (eqs 2.8, 2.9), units of S0."""
    return psd_from_intensity(abs2_second_order(r, r_f, xi_f), S0)


def filter_variances(order: int, S0: float, r_f: float, xi_f: float | None = None) -> dict[int, float]:
    """Variances of h, h', h'' from the integrals of eqs 2.10-2.12, in closed form.

    ``sigma^2_(k) = integral_{-inf}^{inf} r^(2k) |H(r)|^2 S0 dr`` for k = 0, 1, 2 (the
    paper's weights r^2, r^4; with ``r`` the angular wavenumber these are the variances
    of the k-th derivative).  An integrand ~ r^m / r^n is integrable only for
    ``m - n < -1``; the paper's rule "m must be less than n" with even powers.

    - first order (eq 2.1): ``sigma_h^2 = pi S0 r_f``; h' and h'' do not exist (inf).
    - second order (eq 2.6): ``sigma_h^2 = pi S0 r_f / (2 xi_f)``,
      ``sigma_h'^2 = pi S0 r_f^3 / (2 xi_f)``; h'' does not exist (inf).

    Returns ``{0: var_h, 1: var_h', 2: var_h''}``; units S0 * r_f^(2k+1).
    """
    if order == 1:
        return {0: math.pi * S0 * r_f, 1: math.inf, 2: math.inf}
    if order == 2:
        if xi_f is None or not xi_f > 0:
            raise ValueError("xi_f: the second-order filter needs a damping ratio xi_f > 0")
        return {
            0: math.pi * S0 * r_f / (2.0 * xi_f),
            1: math.pi * S0 * r_f**3 / (2.0 * xi_f),
            2: math.inf,
        }
    raise ValueError(f"order: must be 1 or 2, got {order!r}")


def strength_from_intensity(S0):
    """White-noise strength ``q0 = 2 pi S0`` (eq 2.15); same units as S0."""
    return 2.0 * math.pi * S0


def intensity_from_strength(q0):
    """White-noise intensity ``S0 = q0 / (2 pi)`` (inverse of eq 2.15)."""
    return q0 / (2.0 * math.pi)


def first_order_variance(q0, Delta_c):
    """Stationary variance ``q0 / (2 Delta_c)`` of ``Delta_c h' + h = W`` (eq 2.16), m^2.

    Equivalent to ``pi S0 / Delta_c``, the integral of eq 2.10 with ``r_f = 1/Delta_c``.
    """
    return q0 / (2.0 * Delta_c)


def first_order_autocovariance(lag, q0, Delta_c):
    """Stationary autocovariance ``q0/(2 Delta_c) exp(-|lag|/Delta_c)`` (eq 2.14), m^2.

    ``lag`` (m) and ``Delta_c`` (m) share units; the same form serves the temporal
    (eq 2.19, 2.24) and nondimensional (eq 2.31) processes with their own q and Delta_c.
    """
    lag = np.asarray(lag, dtype=float)
    return q0 / (2.0 * Delta_c) * np.exp(-np.abs(lag) / Delta_c)


def first_order_autocorrelation(lag, Delta_c):
    """Stationary autocorrelation ``exp(-|lag|/Delta_c)`` (eqs 2.17, 2.21, 2.26, 2.33); e^-1 at lag = Delta_c."""
    lag = np.asarray(lag, dtype=float)
    return np.exp(-np.abs(lag) / Delta_c)
