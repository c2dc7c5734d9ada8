"""Roughness models: the shaping filters of Chapter 2 and a target spectrum used as it is.

One interface for every model (:class:`RoughnessModel`), in the solver's conventions: x
and h divided by the span L, omega per rad of x/L, spectra two-sided, the white noise W of
strength q0_L3 (E[W(x) W(x')] = q0_L3 delta(x - x')). A filter is a linear system

    g' = A g + b W,    h = c . g,

- ``first_order`` (paper Eq. 2.30): dc_L h' + h = W, S_h = q0/(2 pi) / (1 + (omega dc)^2),
  VAR[h] = q0/(2 dc) (Eq. 2.16);
- ``second_order`` (Eq. 2.6, dc_L = 1/(r_f L)): dc^2 h'' + 2 xi_f dc h' + h = W, states
  [h, h'], S_h = q0/(2 pi) / ((1 - (omega dc)^2)^2 + (2 xi_f omega dc)^2),
  VAR[h] = q0/(4 xi_f dc), VAR[h'] = q0/(4 xi_f dc^3);
- ``cascade`` of n first-order stages (Ch. 4, "cascaded linear first order differential
  equations driven by white noise"): dc_i g_i' + g_i = g_(i-1), g_0 = W, h = g_n,
  S_h = q0/(2 pi) prod_i 1/(1 + (omega dc_i)^2); equal stages (a repeated pole) are
  handled like any other, from the state (no partial fractions). One stage is the first
  order filter itself (kind ``first_order``, the solver's Chapter 3 filter);

and ``spectrum`` is a target spectrum with no filter, integrated over its band only (zero
outside it): a one-sided G(Omega) in m^2/(rad/m) of the profile in metres becomes
S_h(omega) = G(omega/L) / (2 L^3).

The variance of h^(k) is the integral of omega^(2k) S_h (paper Eqs. 2.10-2.12): finite only
if S_h falls faster than omega^-(2k+1). A filter of relative degree r (first order 1,
second order 2, a cascade of n stages n) has h, ..., h^(r-1) as linear functions of its
state (h^(k) = c A^k g, :meth:`RoughnessModel.output_row`) and exactly these derivatives
with a finite variance; a band-limited spectrum has them all (the solver uses up to h'').

Covariances: a filter's from its stationary state covariance P (A P + P A^T + q0 b b^T = 0)
and the state transition e^{A s}, exact for repeated poles; a spectrum's by composite
Gauss-Legendre quadrature of the band integral on panels no wider than a twentieth of a
decade and a period of e^{-i omega lag} (16 points each, exact for polynomials of degree
31: relative error near machine precision, tested against adaptive quadrature).
"""
from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field
from typing import Callable, Mapping, Sequence

import numpy as np

from ..errors import InputError

__all__ = ["RoughnessModel", "FILTERS", "first_order", "second_order", "cascade", "spectrum_model",
           "roughness_model", "require_derivatives", "DERIVATIVE_EQUATIONS"]

#: roughness.filter: the shaping filters a case may name
FILTERS = ("first_order", "second_order", "cascade")
#: the paper's equation for the variance of h, h', h''
DERIVATIVE_EQUATIONS = {0: "Eq. 2.10", 1: "Eq. 2.11", 2: "Eq. 2.12"}
_DERIVATIVE_NAMES = {0: "h", 1: "h'", 2: "h''"}
#: the keys of a filter entry, refused beside roughness.spectrum
_FILTER_KEYS = ("filter", "q0_L3", "dc_L", "xi_f")
#: band quadrature: Gauss-Legendre points per panel, panels per decade, panel width: one
#: period of e^{-i omega lag}
_GL_POINTS = 16
_PANELS_PER_DECADE = 20
_PANEL_PHASE = 2.0 * math.pi
#: lags evaluated together in the band quadrature (bounds the work array)
_LAG_CHUNK = 64


@dataclass(frozen=True, eq=False)
class RoughnessModel:
    """A roughness model (module docstring): a filter (A, b, c, q0_L3) or a spectrum on a band.

    Compared by identity (its fields are arrays). ``density``: S_h(omega) of a spectrum
    inside its band (omega > 0), None for a filter; ``analytic``: the density is analytic
    inside the band (a standard's formula, not a measured profile's interpolated PSD).
    """

    kind: str
    q0_L3: float
    A: np.ndarray = field(repr=False)
    b: np.ndarray = field(repr=False)
    c: np.ndarray = field(repr=False)
    band: tuple[float, float] | None = None
    name: str = ""
    density: Callable | None = field(default=None, repr=False)
    analytic: bool = False

    # -- structure ------------------------------------------------------------------
    @property
    def states(self) -> int:
        """n_f: the filter's states (0 for a spectrum)."""
        return len(self.b)

    @property
    def relative_degree(self) -> int:
        """r: the first k with c A^(k-1) b != 0 (0 for a spectrum). The filters here have
        exact structural zeros in c A^j b for j < r - 1."""
        for k in range(1, self.states + 1):
            if abs(float(self.c @ np.linalg.matrix_power(self.A, k - 1) @ self.b)) > 0.0:
                return k
        return 0

    @property
    def derivatives(self) -> int:
        """The highest k with a finite VAR[h^(k)]: relative degree - 1 for a filter
        (first order 0, second order 1, a cascade of n stages n - 1); a band-limited
        spectrum 2 (it has them all; the solver uses up to h'')."""
        return 2 if self.kind == "spectrum" else self.relative_degree - 1

    def output_row(self, k: int) -> np.ndarray:
        """c A^k: h^(k) = output_row(k) . g, for 0 <= k < the relative degree (else ValueError)."""
        if not 0 <= k < self.relative_degree:
            raise ValueError(f"{self.kind}: h^({k}) is not a linear function of the filter state")
        return self.c @ np.linalg.matrix_power(self.A, k)

    def _require_filter(self, what: str) -> None:
        if self.kind == "spectrum":
            raise ValueError(f"{self.name or 'spectrum'}: a spectrum used as it is has no filter ({what})")

    # -- spectrum and moments -------------------------------------------------------
    def transfer(self, omega) -> np.ndarray:
        """H(i omega) = c (i omega I - A)^-1 b of a filter (complex, the shape of omega)."""
        self._require_filter("transfer")
        omega = np.asarray(omega, dtype=float)
        M = 1j * omega[..., None, None] * np.eye(self.states) - self.A
        rhs = np.broadcast_to(self.b.astype(complex), omega.shape + (self.states,))[..., None]
        return np.linalg.solve(M, rhs)[..., 0] @ self.c

    def spectrum(self, omega) -> np.ndarray:
        """S_h(omega), two-sided per rad of x/L: q0_L3/(2 pi) |H(i omega)|^2 of a filter; a
        spectrum's target inside its band (|omega| in [lo, hi]) and zero outside."""
        omega = np.asarray(omega, dtype=float)
        if self.kind == "spectrum":
            lo, hi = self.band
            w = np.abs(omega)
            inside = (w >= lo) & (w <= hi)
            return np.where(inside, self.density(np.where(inside, w, lo)), 0.0)
        return self.q0_L3 / (2.0 * math.pi) * np.abs(self.transfer(omega)) ** 2

    def stationary_covariance(self) -> np.ndarray:
        """P of the filter state: A P + P A^T + q0_L3 b b^T = 0 (symmetric, positive semidefinite)."""
        self._require_filter("stationary covariance")
        from scipy.linalg import solve_continuous_lyapunov

        P = solve_continuous_lyapunov(self.A, -self.q0_L3 * np.outer(self.b, self.b))
        return 0.5 * (P + P.T)

    def variance(self, k: int = 0) -> float:
        """VAR[h^(k)] = integral of omega^(2k) S_h over all omega (paper Eqs. 2.10-2.12):
        c A^k P (c A^k)^T of a filter, the band integral of a spectrum; math.inf where it
        diverges (k above :attr:`derivatives`)."""
        if k < 0:
            raise ValueError(f"variance: k = {k} is negative")
        if k > self.derivatives:
            return math.inf
        return float(self.covariance(0.0, k, k))

    def covariance(self, lag, a: int = 0, b: int = 0) -> np.ndarray:
        """E[h^(a)(x) h^(b)(x + lag)] = int (i omega)^a (-i omega)^b e^{-i omega lag} S_h d omega,
        for any real lag (an array: the same shape) and a, b <= :attr:`derivatives`.

        A filter: with h^(a) = c A^a g, E[g(x) g(x + s)^T] = P e^{A^T s} for s >= 0 and
        e^{A |s|} P for s < 0 (the transpose rule). A spectrum: the band integral (module doc).
        It is (-1)^a d^(a+b)/d lag^(a+b) of covariance(lag).
        """
        lag = np.asarray(lag, dtype=float)
        if min(a, b) < 0 or max(a, b) > self.derivatives:
            raise ValueError(f"{self.kind}: h^({max(a, b)}) has no finite variance (derivatives "
                             f"0..{self.derivatives})")
        if self.kind == "spectrum":
            return self._band_covariance(lag, a, b)
        from scipy.linalg import expm

        P = self.stationary_covariance()
        ra, rb = self.output_row(a), self.output_row(b)
        M = expm(np.multiply.outer(np.abs(lag), self.A))             # e^{A |s|}, (..., n, n)
        ahead = np.einsum("...ij,i,j->...", M, rb, P @ ra)          # ra P e^{A^T s} rb, s >= 0
        behind = np.einsum("...ij,i,j->...", M, ra, P @ rb)         # ra e^{A |s|} P rb, s < 0
        return np.where(lag >= 0.0, ahead, behind)

    def _band_covariance(self, lag: np.ndarray, a: int, b: int) -> np.ndarray:
        """The band integral at every distinct |lag| once, in ascending chunks (each chunk's
        panels follow its own largest lag); a negative lag by the parity
        C(-lag) = (-1)^(a+b) C(lag) of a real, even S_h (substitute omega -> -omega)."""
        flat = lag.reshape(-1)
        distinct, where = np.unique(np.abs(flat), return_inverse=True)
        values = np.empty(distinct.shape)
        # (i)^a (-i)^b = (-1)^b i^(a+b): real for a + b even (a cosine integral), imaginary for
        # odd (a sine integral); Re(phase e^{-i omega s}) = Re(phase) cos(omega s) + Im(phase) sin(omega s)
        sign = (-1.0) ** b * (-1.0) ** ((a + b) // 2)
        trig = np.cos if (a + b) % 2 == 0 else np.sin
        for start in range(0, distinct.size, _LAG_CHUNK):
            part = distinct[start:start + _LAG_CHUNK]
            omega, weight = _band_nodes(self.band, float(part[-1]))
            weight = weight * omega ** (a + b) * self.density(omega)
            # S_h even: the negative half is the complex conjugate of the positive half
            values[start:start + _LAG_CHUNK] = 2.0 * sign * (trig(np.multiply.outer(part, omega)) @ weight)
        out = values[where.reshape(-1)]
        if (a + b) % 2:
            out = np.where(flat < 0.0, -out, out)
        return out.reshape(lag.shape)

    def autocorrelation(self, lag) -> np.ndarray:
        """covariance(lag) / covariance(0): the normalised autocorrelation rho_h(lag)."""
        return self.covariance(lag) / float(self.covariance(0.0))


def _band_nodes(band: tuple[float, float], max_lag: float) -> tuple[np.ndarray, np.ndarray]:
    """Composite Gauss-Legendre nodes and weights on [lo, hi]: panels at most 1/20 decade and
    a period of e^{-i omega max_lag} wide (module doc)."""
    lo, hi = band
    edges = np.geomspace(lo, hi, max(2, math.ceil(_PANELS_PER_DECADE * math.log10(hi / lo))) + 1)
    if max_lag > 0.0:
        edges = np.union1d(edges, np.linspace(lo, hi, math.ceil((hi - lo) * max_lag / _PANEL_PHASE) + 1))
    x, w = np.polynomial.legendre.leggauss(_GL_POINTS)
    half = 0.5 * np.diff(edges)
    mid = 0.5 * (edges[1:] + edges[:-1])
    return (mid[:, None] + half[:, None] * x).ravel(), (half[:, None] * w).ravel()


# ----------------------------------------------------------------------------- factories
def first_order(q0_L3: float, dc_L: float) -> RoughnessModel:
    """dc_L h' + h = W (paper Eq. 2.30): the solver's filter of Chapter 3."""
    return RoughnessModel("first_order", float(q0_L3), np.array([[-1.0 / dc_L]]), np.array([1.0 / dc_L]),
                          np.array([1.0]), name=f"first_order dc_L={dc_L:.6g}")


def second_order(q0_L3: float, dc_L: float, xi_f: float) -> RoughnessModel:
    """dc^2 h'' + 2 xi_f dc h' + h = W (paper Eq. 2.6, dc_L = 1/(r_f L)), states [h, h']."""
    A = np.array([[0.0, 1.0], [-1.0 / dc_L**2, -2.0 * xi_f / dc_L]])
    return RoughnessModel("second_order", float(q0_L3), A, np.array([0.0, 1.0 / dc_L**2]), np.array([1.0, 0.0]),
                          name=f"second_order dc_L={dc_L:.6g} xi_f={xi_f:.6g}")


def cascade(q0_L3: float, dc_L: Sequence[float]) -> RoughnessModel:
    """First-order stages in series, dc_i g_i' + g_i = g_(i-1), g_0 = W, h = g_n (Ch. 4),
    states [g_1, ..., g_n]. One stage is the first-order filter (kind ``first_order``)."""
    dc = np.asarray(dc_L, dtype=float).reshape(-1)
    if dc.size == 0:
        raise ValueError("cascade: needs at least one stage")
    n = dc.size
    A = np.diag(-1.0 / dc) + np.diag(1.0 / dc[1:], -1)
    b = np.zeros(n)
    b[0] = 1.0 / dc[0]
    c = np.zeros(n)
    c[-1] = 1.0
    kind = "first_order" if n == 1 else "cascade"
    return RoughnessModel(kind, float(q0_L3), A, b, c, name=f"cascade dc_L={[float(f'{d:.6g}') for d in dc]}")


def spectrum_model(name: str, span_m: float) -> RoughnessModel:
    """A target spectrum (a name :func:`.targets.target_from_name` reads) used as it is,
    scaled to the span L = ``span_m``: a two-sided cycles/m PSD S(r) (m^3) of the profile in
    metres is S_h(omega) = S(omega / (2 pi L)) / (2 pi L^3) (= G(omega/L) / (2 L^3) for the
    one-sided rad/m G of the standards, model.md) over the band of the target (wavelengths
    lambda in [lambda_min, lambda_max]: omega in [2 pi L / lambda_max, 2 pi L / lambda_min])."""
    from .targets import target_from_name

    target = target_from_name(name)
    L = float(span_m)
    lam_lo, lam_hi = target.default_band_m
    band = (2.0 * math.pi * L / lam_hi, 2.0 * math.pi * L / lam_lo)
    psd = target.psd

    def density(omega):
        return np.asarray(psd(np.asarray(omega) / (2.0 * math.pi * L)), dtype=float) / (2.0 * math.pi * L**3)

    return RoughnessModel("spectrum", math.nan, np.zeros((0, 0)), np.zeros(0), np.zeros(0), band=band,
                          name=f"{target.name} (L = {L:g} m)", density=density,
                          analytic=not str(name).startswith("profile:"))


# ----------------------------------------------------------------------------- validation
def _number(value, field: str, allow_zero: bool = False) -> float:
    ok = isinstance(value, numbers.Real) and not isinstance(value, bool) and math.isfinite(value)
    text = ">= 0" if allow_zero else "> 0"
    if not ok:
        raise InputError(f"{field}: expected a number ({text}), got {value!r}")
    if not (value >= 0.0 if allow_zero else value > 0.0):
        raise InputError(f"{field}: {value!r} is out of range; allowed {text}")
    return float(value)


def _spectrum_entry(entry: Mapping, field: str) -> RoughnessModel:
    for key in _FILTER_KEYS:
        if entry.get(key) is not None:
            raise InputError(f"{field}.{key}: not with {field}.spectrum (a spectrum is used as it is, no filter); "
                             "allowed null")
    name = entry["spectrum"]
    if not isinstance(name, str):
        raise InputError(f"{field}.spectrum: expected a name, got {name!r}")
    span = _number(entry.get("span_m"), f"{field}.span_m")
    try:
        return spectrum_model(name, span)
    except InputError as exc:  # target_from_name names its argument SPECTRUM
        raise InputError(f"{field}.spectrum: {str(exc).split(': ', 1)[-1]}") from None


def roughness_model(entry: Mapping, field: str = "roughness") -> RoughnessModel:
    """The model a case's roughness entry names, validated (InputError naming the field).

    ``{filter: first_order (default) | second_order | cascade, q0_L3 (>= 0), dc_L (> 0; a
    list of the stages' > 0 values for a cascade, at least one), xi_f (> 0, second_order
    only)}`` or ``{spectrum: NAME, span_m (> 0, the span L in m the spectrum is scaled by)}``.
    Other keys (``lag``, ...) are the case's and are not read here.
    """
    if not isinstance(entry, Mapping):
        raise InputError(f"{field}: expected a mapping, got {entry!r}")
    if entry.get("spectrum") is not None:
        return _spectrum_entry(entry, field)
    if entry.get("span_m") is not None:
        raise InputError(f"{field}.span_m: only with {field}.spectrum (the span that scales it); allowed null")
    kind = entry.get("filter")
    kind = "first_order" if kind is None else kind
    if not isinstance(kind, str) or kind not in FILTERS:
        raise InputError(f"{field}.filter: {kind!r} is not allowed; allowed values {list(FILTERS)}")
    q0 = _number(entry.get("q0_L3"), f"{field}.q0_L3", allow_zero=True)
    dc = entry.get("dc_L")
    if kind != "second_order" and entry.get("xi_f") is not None:
        raise InputError(f"{field}.xi_f: only with filter 'second_order'; allowed null with {kind!r}")
    if kind == "cascade":
        if not isinstance(dc, (list, tuple)):
            raise InputError(f"{field}.dc_L: {dc!r} is not allowed; a cascade takes a list of its stages' "
                             "dc_L, allowed a list of values > 0 (at least one stage)")
        if not dc:
            raise InputError(f"{field}.dc_L: a cascade needs at least one stage; allowed a list of values > 0")
        return cascade(q0, [_number(d, f"{field}.dc_L[{i}]") for i, d in enumerate(dc)])
    if isinstance(dc, (list, tuple)):
        raise InputError(f"{field}.dc_L: a list is a cascade's; allowed one value > 0 with filter {kind!r}")
    dc = _number(dc, f"{field}.dc_L")
    if kind == "second_order":
        return second_order(q0, dc, _number(entry.get("xi_f"), f"{field}.xi_f"))
    return first_order(q0, dc)


def _filter_label(model: RoughnessModel) -> str:
    """The filter as a case names it: 'first_order', 'second_order', 'cascade' of n stages."""
    if model.name.startswith("cascade"):
        n = model.states
        return f"'cascade' of {n} stage{'s' if n != 1 else ''}"
    return repr(model.kind)


def require_derivatives(model: RoughnessModel, k: int, who: str, field: str = "roughness") -> None:
    """InputError unless VAR[h^(k)] is finite (paper Eqs. 2.10-2.12): ``who`` (an interface,
    e.g. "the contact dashpot (vehicles.f_c2)") needs h^(k), k = 0, 1 or 2."""
    if k not in _DERIVATIVE_NAMES:
        raise ValueError(f"require_derivatives: k = {k!r}; allowed 0, 1, 2")
    if k <= model.derivatives:
        return
    stages = {1: "second_order, a cascade of at least 2 stages", 2: "a cascade of at least 3 stages"}[k]
    raise InputError(f"{field}.filter: {_filter_label(model)} has no finite variance of {_DERIVATIVE_NAMES[k]} "
                     f"(paper {DERIVATIVE_EQUATIONS[k]}), which {who} needs; allowed {stages}, or a spectrum "
                     f"used as it is ({field}.spectrum)")
