"""Continuous beams of any spans: exact modes and exact influence lines.

A uniform Euler-Bernoulli beam (EI, mbar constant) pinned at every support, span lengths
l_s in units of the reference span L (the first span, so l_1 = 1); x = distance from the
first support / L. The modes are exact (no discretisation):

- Each span's exact dynamic stiffness in its end rotations (end displacements zero),
  EI = L = 1, lambda = beta l (beta = beta_i L per unit x/L)::

      near = (lambda / l) (sin lambda cosh lambda - cos lambda sinh lambda) / (1 - cos lambda cosh lambda)
      far  = (lambda / l) (sinh lambda - sin lambda) / (1 - cos lambda cosh lambda)

  (4/l and 2/l at lambda -> 0, the static slope-deflection coefficients), written with
  t = exp(-lambda) (numerator and denominator divided by e^lambda / 2: no overflow at any
  lambda) and by their Taylor series below lambda = SERIES_BELOW (no cancellation).
- Assembled at the supports' rotations into K(beta) (tridiagonal); a natural frequency
  is a beta with K(beta) theta = 0.
- The Wittrick-Williams count (Wittrick and Williams 1971): the number of natural
  frequencies below beta is J0 + s(K(beta)), s the count of negative pivots of K and J0
  the sum over spans of the clamped-clamped frequencies below beta,
  J_cc = i - (1 - (-1)^i sgn(1 - cos lambda cosh lambda)) / 2, i = floor(lambda / pi).
  Bisection on the count brackets each mode to round-off, so no frequency is missed.
- The mode shape at each root: on each span the exact solution
  c1 sin(beta xi) + c2 cos(beta xi) + c3 exp(-beta xi) + c4 exp(-beta (l - xi))
  (bounded terms only), or below lambda = SERIES_BELOW the Krylov functions
  K_j(z) = sum_m z^(4m+j) / (4m+j)! (z = beta xi, no cancellation in a short span), its
  4 coefficients per span the null vector of the support conditions (w = 0 at every
  support, w' and w'' continuous at the interior ones, w'' = 0 at the ends; every row
  O(1), so a span at one of its clamped-clamped frequencies, a pole of K, is no problem);
  derivatives 0-3 analytic; normalised to integral phi^2 dx = 1 over the beam (modal mass
  mbar L); sign: phi'(0) > 0. f_i = (beta_i / beta_1)^2; beta_1 L is
  :attr:`ContinuousBeam.beta1_L`: omega_1 = (beta_1 / L)^2 sqrt(EI / mbar).

Influence lines by the three-moment equations (Clapeyron): for interior support r
between spans r and r+1, ``M_(r-1) l_r + 2 M_r (l_r + l_(r+1)) + M_(r+1) l_(r+1) =
-6 (theta_r^ss + theta_(r+1)^ss)`` with the simply supported end rotations of a unit load
at alpha in a span of length l, alpha (l^2 - alpha^2) / (6 l) at its right-hand end and
b (l^2 - b^2) / (6 l) (b = l - alpha) at its left-hand end; then the response in each
span is the simply supported one plus the support moments' (two equal spans: the
support moment -a (L^2 - a^2) / (4 L^2)). Signs as :mod:`gwpaper.model.beam`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Any, Sequence

import numpy as np

from ..errors import InputError
from .beam import STATIC_RESPONSES, Beam, _frozen, modal_damping

#: below this lambda = beta l a span's stiffness and shape use their Taylor series
SERIES_BELOW = 1.5
_SERIES_TERMS = 10
_MAX_BISECTIONS = 200


def check_spans(spans: Any, field: str = "beam.spans") -> np.ndarray:
    """Span lengths in units of the reference span: a non-empty list of finite numbers
    > 0, the first 1 (the reference span L). InputError naming the field otherwise."""
    if isinstance(spans, np.ndarray):
        spans = spans.tolist()
    if not isinstance(spans, (list, tuple)) or not spans:
        raise InputError(f"{field}: expected a non-empty list of span lengths (> 0, in spans L), got {spans!r}")
    out = []
    for i, v in enumerate(spans):
        if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)) or not math.isfinite(v):
            raise InputError(f"{field}[{i}]: expected a number (> 0), got {v!r}")
        if v <= 0:
            raise InputError(f"{field}[{i}]: {v!r} is out of range; allowed > 0")
        out.append(float(v))
    if out[0] != 1.0:
        raise InputError(f"{field}[0]: {out[0]!r} is not allowed; allowed 1 (the first span is the reference span L; "
                         "give the others in units of it)")
    return np.array(out)


def _series(lam: np.ndarray, start: int, step_sign: float) -> np.ndarray:
    """sum_m c^m lam^(4m+start) / (4m+start)! for c = step_sign (Taylor series)."""
    term = lam**start / math.factorial(start)
    total = term.copy()
    for m in range(1, _SERIES_TERMS):
        k = 4 * m + start
        term = term * step_sign * lam**4 / ((k - 3) * (k - 2) * (k - 1) * k)
        total = total + term
    return total


def span_stiffness(lam) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(near, far, sign) of a span's dynamic rotation stiffness times l/EI at lambda = beta l.

    near, far: module docstring; sign = sgn(1 - cos lambda cosh lambda), the sign of the
    common denominator (for the clamped-clamped count)."""
    lam = np.asarray(lam, dtype=float)
    small = lam < SERIES_BELOW
    ls = np.where(small, lam, 1.0)
    # series: N_near = sum (-1)^m 4^(m+1) l^(4m+3)/(4m+3)!, D = -sum_(m>=1) (-4)^m l^(4m)/(4m)!, N_far = 2 sum l^(4m+3)/(4m+3)!
    n_near_s = 4.0 * _series(ls, 3, -4.0)
    d_s = 4.0 * _series(ls, 4, -4.0)
    n_far_s = 2.0 * _series(ls, 3, 1.0)
    ll = np.where(small, 2.0, lam)
    t = np.exp(-ll)
    s, c = np.sin(ll), np.cos(ll)
    d_l = 2.0 * t - c * (1.0 + t * t)
    n_near_l = s * (1.0 + t * t) - c * (1.0 - t * t)
    n_far_l = (1.0 - t * t) - 2.0 * t * s
    d = np.where(small, d_s, d_l)
    d = np.where(d == 0.0, np.finfo(float).tiny, d)
    near = lam * np.where(small, n_near_s, n_near_l) / d
    far = lam * np.where(small, n_far_s, n_far_l) / d
    return near, far, np.sign(d)


def _clamped_count(lam: np.ndarray, sign: np.ndarray) -> np.ndarray:
    """Clamped-clamped frequencies of a span below lambda (Wittrick-Williams J_m)."""
    i = np.floor(lam / np.pi)
    return i - (1.0 - (-1.0) ** i * sign) / 2.0


def _stiffness(lengths: np.ndarray, beta: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Diagonal (..., n+1), off-diagonal (..., n) of K(beta) (EI = L = 1) and J0 (...)."""
    lam = beta[..., None] * lengths
    near, far, sign = span_stiffness(lam)
    near, far = near / lengths, far / lengths
    diag = np.zeros(beta.shape + (len(lengths) + 1,))
    diag[..., :-1] += near
    diag[..., 1:] += near
    return diag, far, _clamped_count(lam, sign).sum(axis=-1)


def mode_count(spans: Sequence[float], beta_L) -> np.ndarray:
    """Wittrick-Williams count: the number of natural frequencies with beta_i L < beta_L
    (module docstring), for an array of beta_L > 0."""
    lengths = np.asarray(spans, dtype=float)
    beta = np.asarray(beta_L, dtype=float)
    diag, off, j0 = _stiffness(lengths, beta)
    negative = np.zeros(beta.shape)
    pivot = diag[..., 0]
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):  # a pivot of ~0: the next is -+inf
        for k in range(diag.shape[-1]):
            if k:
                pivot = diag[..., k] - off[..., k - 1] ** 2 / pivot
            pivot = np.where(pivot == 0.0, np.finfo(float).tiny, pivot)
            negative += pivot < 0.0
    return j0 + negative


def _roots(lengths: np.ndarray, modes: int) -> np.ndarray:
    """beta_i L of the first ``modes`` modes: bisection on the count to round-off."""
    hi = np.pi / lengths.max()
    while mode_count(lengths, np.array(hi)) < modes:
        hi *= 2.0
    index = np.arange(1, modes + 1)
    lo, hi = np.zeros(modes), np.full(modes, hi)
    for _ in range(_MAX_BISECTIONS):
        mid = 0.5 * (lo + hi)
        above = mode_count(lengths, mid) >= index
        hi, lo = np.where(above, mid, hi), np.where(above, lo, mid)
        if np.all(hi - lo <= 4.0 * np.spacing(hi)):
            break
    return 0.5 * (lo + hi)


def _krylov(z: np.ndarray) -> np.ndarray:
    """K_j(z) = sum_m z^(4m+j)/(4m+j)!, j = 0..3, shape (4, *z.shape)."""
    return np.stack([_series(z, j, 1.0) for j in range(4)])


def _basis(lam, z, d, series) -> np.ndarray:
    """The four basis functions of a span's shape, d-th derivative / beta^d, at z = beta xi,
    shape (*z.shape, 4): exp(-beta xi) forms, or where ``series`` (a short span) the
    Krylov functions scaled to O(1) on the span, j! K_j(z) / lambda^j."""
    zt = np.where(series, 0.0, z)
    ph = zt + d * np.pi / 2
    expo = np.stack([np.sin(ph), np.cos(ph), (-1.0) ** d * np.exp(-zt),
                     np.exp(-(np.where(series, 0.0, lam) - zt))], -1)
    K = _krylov(np.where(series, z, 0.0))
    ls = np.where(series, lam, 1.0)
    kry = np.stack([math.factorial(j) * K[(j - d) % 4] / ls**j for j in range(4)], -1)
    return np.where(series[..., None], kry, expo)


def _mode_coefficients(lengths: np.ndarray, beta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per mode and span the shape's coefficients (n, spans, 4) in :func:`_basis`, and
    which spans take the series form: the null vector (SVD) of the conditions w = 0 at
    every support, w' and w'' continuous at the interior ones, w'' = 0 at the two ends
    (4 per span, each row O(1): no pole of the rotation stiffness where a span sits at a
    clamped-clamped frequency)."""
    n, S = len(beta), len(lengths)
    lam = beta[:, None] * lengths[None, :]
    series = lam < SERIES_BELOW
    zero = np.zeros((n, S))
    at = {(d, end): _basis(lam, zero if end == 0 else lam, d, series) for d in (0, 1, 2) for end in (0, 1)}
    A = np.zeros((n, 4 * S, 4 * S))
    row = 0
    for s in range(S):
        cols = slice(4 * s, 4 * s + 4)
        A[:, row, cols], A[:, row + 1, cols] = at[0, 0][:, s], at[0, 1][:, s]
        row += 2
    for s in range(S - 1):
        left, right = slice(4 * s, 4 * s + 4), slice(4 * s + 4, 4 * s + 8)
        for d in (1, 2):
            A[:, row, left], A[:, row, right] = at[d, 1][:, s], -at[d, 0][:, s + 1]
            row += 1
    A[:, row, 0:4], A[:, row + 1, 4 * S - 4:] = at[2, 0][:, 0], at[2, 1][:, S - 1]
    coef = np.linalg.svd(A)[2][:, -1, :].reshape(n, S, 4)
    slope = np.einsum("ij,ij->i", at[1, 0][:, 0], coef[:, 0])
    return coef * np.sign(slope)[:, None, None], series


def _evaluate(beta, lengths, coef, series, m, xi, d):
    """phi^(d) at local positions xi in spans m, for every mode: (n, *xi.shape)."""
    B = beta.reshape((-1,) + (1,) * xi.ndim)
    basis = _basis(B * lengths[m], B * xi, d, series[:, m])
    return B**d * np.einsum("...j,...j->...", coef[:, m], basis)


@dataclass(frozen=True, eq=False)
class ContinuousBeam(Beam):
    """A uniform beam pinned at every support, spans ``span_lengths`` (x/L), exact modes."""

    span_lengths: np.ndarray = None
    beta: np.ndarray = None  # beta_i L per mode
    coef: np.ndarray = None  # (n, spans, 4): module docstring
    series: np.ndarray = None  # (n, spans): Krylov form

    kind = "continuous"

    def _shape_values(self, x, derivative):
        m = np.clip(np.searchsorted(self.supports, x, side="left") - 1, 0, self.spans - 1)
        xi = x - self.supports[m]
        return _evaluate(self.beta, self.span_lengths, self.coef, self.series, m, xi, derivative)

    def influence_line(self, response: str, x: float, a) -> np.ndarray:
        """Exact static response at x of a unit load at a (:func:`continuous_influence_line`)."""
        return continuous_influence_line(self.span_lengths, response, x, a)


def _normalise(beta, lengths, supports, coef, series) -> np.ndarray:
    """1 / sqrt(integral phi^2 dx) per mode (Gauss-Legendre per span, enough points for
    the fastest mode: the quadrature is exact to round-off)."""
    total = np.zeros(len(beta))
    for s, l in enumerate(lengths):
        nq = int(1.5 * beta.max() * l) + 40
        xq, wq = np.polynomial.legendre.leggauss(nq)
        xi = 0.5 * l * (xq + 1.0)
        phi = _evaluate(beta, lengths, coef, series, np.full(nq, s), xi, 0)
        total += 0.5 * l * (phi**2) @ wq
    return 1.0 / np.sqrt(total)


@lru_cache(maxsize=32)
def _exact_modes(lengths: tuple[float, ...], modes: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(beta, coef, series) of the first ``modes`` modes, read-only: a pure function of the
    spans, kept because a physical case builds its beam for each static peak and response."""
    spans = np.array(lengths)
    supports = np.concatenate([[0.0], np.cumsum(spans)])
    beta = _roots(spans, modes)
    coef, series = _mode_coefficients(spans, beta)
    coef = coef * _normalise(beta, spans, supports, coef, series)[:, None, None]
    series = np.array(series)
    series.setflags(write=False)
    return _frozen(beta), _frozen(coef), series


def continuous_beam(spans: Sequence[float], modes: int, damping: float | Sequence[float] = 0.01,
                    field: str = "beam") -> ContinuousBeam:
    """A continuous beam of spans ``spans`` (units of the reference span L, the first 1),
    pinned at every support, uniform EI and mbar: its first ``modes`` exact modes (module
    docstring), modal damping ``damping`` (one value or one per mode). ``field`` names
    the entry in InputError messages (``beam.spans[1]: -1 is out of range; allowed > 0``)."""
    lengths = check_spans(spans, f"{field}.spans")
    if isinstance(modes, bool) or not isinstance(modes, (int, np.integer)) or modes < 1:
        raise InputError(f"{field}.modes: {modes!r} is out of range; allowed an integer >= 1")
    modes = int(modes)
    xi = modal_damping(damping, modes, f"{field}.damping")
    supports = np.concatenate([[0.0], np.cumsum(lengths)])
    beta, coef, series = _exact_modes(tuple(float(x) for x in lengths), modes)
    return ContinuousBeam(supports=_frozen(supports), frequencies=_frozen((beta / beta[0]) ** 2), damping=xi,
                          beta1_L=float(beta[0]), span_lengths=_frozen(lengths), beta=beta,
                          coef=coef, series=series)  # the cached modes are read-only already


# --------------------------------------------------------------------------- statics
def _ss(response: str, xi, alpha, l):
    """Simply supported span of length l (EI = 1): response at xi of a unit load at alpha."""
    b = l - alpha
    left = xi <= alpha
    if response == "v":
        return np.where(left, b * xi * (l * l - b * b - xi * xi), alpha * (l - xi) * (l * l - alpha**2 - (l - xi) ** 2)) / (6 * l)
    if response == "M":
        return np.where(left, xi * b, alpha * (l - xi)) / l
    return np.where(xi < alpha, b, -alpha) / l


def support_moments(spans: Sequence[float], a) -> np.ndarray:
    """Support moments (sagging positive) of a unit load at a, shape (spans + 1, *a.shape)
    (zero at the end supports and for a load off the beam): the three-moment equations."""
    lengths = np.asarray(spans, dtype=float)
    a = np.asarray(a, dtype=float)
    supports = np.concatenate([[0.0], np.cumsum(lengths)])
    n = len(lengths)
    out = np.zeros((n + 1,) + a.shape)
    if n == 1:
        return out
    on = (a >= 0.0) & (a <= supports[-1])
    k = np.clip(np.searchsorted(supports, a, side="right") - 1, 0, n - 1)
    alpha = np.clip(a - supports[k], 0.0, lengths[k])
    l = lengths[k]
    right = np.where(on, alpha * (l * l - alpha**2) / (6 * l), 0.0)  # at the span's right-hand support
    left = np.where(on, (l - alpha) * (l * l - (l - alpha) ** 2) / (6 * l), 0.0)
    A = np.diag((lengths[:-1] + lengths[1:]) / 3.0) + np.diag(lengths[1:-1] / 6.0, 1) + np.diag(lengths[1:-1] / 6.0, -1)
    rhs = np.zeros((n - 1,) + a.shape)
    for r in range(1, n):  # interior support r: spans r-1 (left of it) and r (right of it)
        rhs[r - 1] = -np.where(k == r - 1, right, 0.0) - np.where(k == r, left, 0.0)
    out[1:-1] = np.linalg.solve(A, rhs.reshape(n - 1, -1)).reshape((n - 1,) + a.shape)
    return out


def continuous_influence_line(spans: Sequence[float], response: str, x: float, a) -> np.ndarray:
    """Exact static response at x (anywhere on the beam) of a unit downward load at
    positions a (EI = L = 1): ``response`` "v" (deflection), "M" (sagging moment) or "S"
    (shear dM/dx, at a support the value just left of it); zero for a load off the beam."""
    if response not in STATIC_RESPONSES:
        raise ValueError(f"unknown response {response!r}; allowed {STATIC_RESPONSES}")
    lengths = np.asarray(spans, dtype=float)
    supports = np.concatenate([[0.0], np.cumsum(lengths)])
    if not 0.0 <= x <= supports[-1]:
        raise ValueError(f"x = {x!r} is off the beam [0, {supports[-1]:g}]")
    a = np.asarray(a, dtype=float)
    on = (a >= 0.0) & (a <= supports[-1])
    Ms = support_moments(lengths, a)
    m = int(min(max(np.searchsorted(supports, x, side="left") - 1, 0), len(lengths) - 1))
    l, xi = lengths[m], x - supports[m]
    in_span = on & (a >= supports[m]) & (a <= supports[m + 1])
    simple = np.where(in_span, _ss(response, xi, np.clip(a - supports[m], 0.0, l), l), 0.0)
    Ma, Mb = Ms[m], Ms[m + 1]
    if response == "v":
        end = (Ma * (l - xi) * (l * l - (l - xi) ** 2) + Mb * xi * (l * l - xi * xi)) / (6 * l)
    elif response == "M":
        end = Ma * (1.0 - xi / l) + Mb * xi / l
    else:
        end = (Mb - Ma) / l
    return np.where(on, simple + end, 0.0)
