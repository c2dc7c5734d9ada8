"""The exact-lag frequency sum of any roughness model: a tapered kernel makes it exact.

The pseudo-excitation (:mod:`gwpaper.methods.pseudo_excitation`) gives, for each frequency
omega, the response alpha^(omega)(tau) of every row to the profile e^{i omega x}; a
response at tau is a linear functional R = int alpha(x) h(x) dx of the profile over a
window of width W (units at rest where they start being tracked), so

    VAR[R] = int S_h |alpha^|^2 d omega = int_{-W}^{W} R_h(u) rho_alpha(u) du,

rho_alpha the autocorrelation of alpha, zero beyond |u| = W. Only R_h on [-W, W] matters:
the autocovariance R_h is replaced by the tapered R~ = R_h T, T = 1 on |u| <= W, falling
smoothly (C-infinity) to 0 at |u| = (1 + TAPER) W, whose spectrum S~ (a smoothing of S_h)
gives the same variance. The trapezoid rule of spacing 2 pi / L on S~ |alpha^|^2 is then
*exact* by Poisson's summation formula for L > (2 + TAPER) W: the periodic images of the
kernel do not reach the window. This holds for every model, a spectrum used as it is as
well as any filter (the first-order filter's images have a closed form instead, at less
cost: :mod:`gwpaper.methods.exact_lag`). What remains is the truncation at the cutoff,
handled as for the first order: the feedthrough's own variance exact (the rows' direct
part on h, h', h'' of each unit, with the profile's covariances at the units' lags,
:meth:`gwpaper.roughness.models.RoughnessModel.covariance`), the sum of the rest over
bands until a band moves no peak variance by more than the tolerance, tail bound included;
a band-limited spectrum stops where its tapered spectrum has vanished.

Units arriving in stationary random motion (approach ``rough``): each group g of units
that starts with one state X_g (:func:`gwpaper.methods.arrival.starters`) contributes
through Psi_g(tau), the response to the group arriving with state e_k (real columns),

    VAR = VAR_window + 2 sum_g Psi_g int alpha(x) kappa_g(x) dx + sum_gg' Psi_g P_gg' Psi_g'^T,

P the arrival covariance and kappa_g(x) = E[X_g h(x)] (:mod:`gwpaper.methods.arrival`).
The cross integral needs kappa only on the window, where alpha lives: kappa times a taper
that is 1 on the window and falls smoothly to 0 over TAPER W beyond each end has the same
integral against alpha and a fast-decaying transform, and its cross-correlation with alpha
lies within |u| <= (1 + TAPER) W < L, so the same trapezoid is exact for it; the
feedthrough's part sum_j e_j kappa_g^(a)(x_j) is in closed form.

A standard's spectrum (FRA, ISO 8608, German: analytic inside its band) under units that
start at rest needs no taper at all: VAR = int over the band of S_h |alpha^|^2 d omega
exactly, S_h analytic there and |alpha^(omega)|^2 entire of exponential type W (alpha lives
on a window of width W), so composite Gauss-Legendre on the band converges spectrally
(:func:`band_rule`): panels growing by BAND_RATIO from the band's low end (where S_h is
steepest) up to BAND_PANEL_CYCLES periods of cos(W omega), each with the fewest points
that integrate every cos(u omega), |u| <= W, over the panel, and S_h itself (against
twice the points), to BAND_TARGET. That is about 1/pi points per unit of omega W where
the trapezoid's period needs 2.625 / (2 pi): 0.76 of the columns, and no tapered spectrum
to compute. The largest of those panel errors is the sum's error estimate.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from ..errors import SolverError


class NonFiniteSum(SolverError):
    """The frequency sum met a non-finite value (the method's own check)."""


from ..model.system import Model
from . import arrival

#: the taper's fall (a fraction of the window) and the period over the window it needs
TAPER = 0.5
PERIOD = 1.05 * (2.0 + TAPER)
#: the first cutoff and the bands, in units of the fastest system frequency (as exact_lag)
CUTOFF_FACTOR, BAND_FACTOR = 1.5, 0.25
TAIL_MARGIN = 2.0
MAX_COLUMNS = 20000
#: a band-limited spectrum whose tapered spectrum vanishes within this many first cutoffs is
#: summed in one pass (no band test: nothing lies beyond)
ONE_PASS = 3.0
#: a band-limited spectrum's tapered spectrum is negligible beyond its band by this many
#: radians of the taper's fall (|T^| < 1e-14 of its peak there)
SPILL_RADIANS = 60.0


#: the Gauss-Legendre band rule (module docstring): panel growth from the band's low end, the
#: widest panel in periods of cos(W omega), the error each panel is held to
BAND_RATIO = 8.0
BAND_PANEL_CYCLES = 40.0
BAND_TARGET = 1e-11


@functools.lru_cache(maxsize=None)
def _legendre(n: int) -> tuple[np.ndarray, np.ndarray]:
    return np.polynomial.legendre.leggauss(n)


@functools.lru_cache(maxsize=None)
def kernel_error(n: int, k: float) -> float:
    """max over 0 <= k' <= k of |GL_n(cos k' x) - 2 sin(k')/k'| / 2 on [-1, 1]: the n-point
    rule's relative error on the kernel cos(u omega) of a panel of half-width k / |u|."""
    x, w = _legendre(n)
    ks = np.linspace(0.0, k, 64 + int(8 * k))
    return float(np.max(np.abs(np.cos(np.outer(ks, x)) @ w - 2.0 * np.sinc(ks / math.pi))) / 2.0)


@functools.lru_cache(maxsize=None)
def _kernel_points(k: float, target: float) -> int:
    n = max(4, int(0.5 * k))
    while kernel_error(n, k) > target:
        n += 1
    return n


def _density_points(S, a: float, b: float, target: float) -> tuple[int, float]:
    """The fewest points (even, >= 4) whose rule on [a, b] integrates S within ``target`` of
    the rule of twice as many points, and that relative difference."""
    mid, half = 0.5 * (a + b), 0.5 * (b - a)

    def rule(n):
        x, w = _legendre(n)
        return half * float(w @ S(mid + half * x))

    n = 4
    while True:
        ref = rule(2 * n)
        diff = abs(rule(n) - ref) / max(abs(ref), 1e-300)
        if diff <= target or n >= 256:
            return n, diff
        n += 2


def band_rule(rough, width: float) -> tuple[np.ndarray, np.ndarray, float]:
    """Nodes and weights of composite Gauss-Legendre on the band of an analytic spectrum
    for a window of ``width`` (module docstring), and the rule's error estimate."""
    lo, hi = rough.band
    cap = 2.0 * math.pi * BAND_PANEL_CYCLES / width
    edges = [lo]
    while edges[-1] < hi:
        step = edges[-1] * (BAND_RATIO - 1.0)
        if step >= cap:  # equal panels of at most the cap to the top of the band
            m = math.ceil((hi - edges[-1]) / cap)
            edges += list(np.linspace(edges[-1], hi, m + 1)[1:])
            break
        edges.append(min(edges[-1] + step, hi))
    nodes, weights, error = [], [], 0.0
    for a, b in zip(edges[:-1], edges[1:]):
        half = 0.5 * (b - a)
        k = round(half * width, 6)  # rounded: the kernel's points and error are cached by it
        n_s, err_s = _density_points(rough.spectrum, a, b, BAND_TARGET)
        n = max(_kernel_points(k, BAND_TARGET), n_s)
        x, w = _legendre(n)
        nodes.append(0.5 * (a + b) + half * x)
        weights.append(half * w)
        error = max(error, kernel_error(n, k), err_s)
    return np.concatenate(nodes), np.concatenate(weights), error


def _smooth_step(t: np.ndarray) -> np.ndarray:
    """C-infinity step from 0 (t <= 0) to 1 (t >= 1)."""
    t = np.clip(t, 0.0, 1.0)
    with np.errstate(divide="ignore", over="ignore"):
        a = np.where(t > 0.0, np.exp(-1.0 / np.where(t > 0.0, t, 1.0)), 0.0)
        b = np.where(t < 1.0, np.exp(-1.0 / np.where(t < 1.0, 1.0 - t, 1.0)), 0.0)
    return a / (a + b)


class TaperedSpectrum:
    """S~(omega) = (1/pi) int_0^{(1+TAPER) W} R_h(u) T(u) cos(omega u) du (module docstring)."""

    def __init__(self, model: Model, width: float):
        self.rough = model.roughness
        self.width = width
        self.reach = (1.0 + TAPER) * width
        self._nodes = None
        self._omega_max = 0.0

    def _prepare(self, omega_max: float) -> None:
        content = self.rough.band[1] if self.rough.kind == "spectrum" else 0.0
        n = int(math.ceil((omega_max + content) * self.reach / math.pi * 1.2)) + 200
        if self.rough.kind == "spectrum":
            # a band-limited spectrum's R_h is entire and even, and the taper ends it smoothly:
            # R_h T cos is a smooth even function vanishing with every derivative at the ends,
            # for which the trapezoid rule (half weight at u = 0) converges spectrally
            u = np.linspace(0.0, self.reach, n + 1)
            w = np.full(n + 1, self.reach / n)
            w[0] *= 0.5
        else:  # a filter's R_h has a kink in some odd derivative at u = 0: Gauss-Legendre
            from scipy.special import roots_legendre

            x, g = roots_legendre(n)
            u, w = 0.5 * self.reach * (x + 1.0), 0.5 * self.reach * g
        taper = 1.0 - _smooth_step((u - self.width) / (TAPER * self.width))
        self._nodes = (u, w * self.rough.covariance(u) * taper / math.pi)
        self._omega_max = omega_max

    def __call__(self, omega: np.ndarray) -> np.ndarray:
        omega = np.asarray(omega, dtype=float)
        if self._nodes is None or np.max(omega, initial=0.0) > self._omega_max:
            self._prepare(2.0 * max(float(np.max(omega, initial=0.0)), 1.0))
        u, w = self._nodes
        return np.cos(np.multiply.outer(omega, u)) @ w

    def negligible_beyond(self) -> float:
        """A band-limited spectrum: the omega beyond which S~ vanishes (inf for a filter)."""
        if self.rough.kind != "spectrum":
            return math.inf
        return self.rough.band[1] + SPILL_RADIANS / (TAPER * self.width)


@dataclass
class FrequencySum:
    """The exact-lag sum of one solve (``mean`` and ``variance`` (k, R); NaN where a row's
    unit is not tracked) and how it was got."""

    mean: np.ndarray
    variance: np.ndarray
    error: float  # last band's change plus the tail bound, relative to the peak variances
    tail: float
    columns: int
    cutoff: float
    spacing: float


def _lag_covariance(model: Model, reach: float = math.inf) -> tuple[np.ndarray, np.ndarray]:
    """(Q (n_f N, n_f N), O^-1 (n_f, n_f)): the filter states' covariance between the units
    with exact lags, Q[(a, j), (b, k)] = E[g_a(x_j) g_b(x_k)], x_k - x_j = d_j - d_k, and the
    map from a unit's stage coefficients to its coefficients on h, h', ... (e = c_g O^-1).
    Only pairs of units within ``reach`` of each other (the beam, for units tracked on it: no
    other pair is ever tracked at once) are computed, each distinct lag once; the rest is 0."""
    f, rough = model.filter, model.roughness
    n_f, N, d = model.n_f, model.N, model.units.d
    O = np.stack([f.output_row(a) for a in range(n_f)])
    Oinv = np.linalg.inv(O)
    lags = d[:, None] - d[None, :]  # x_k - x_j for (j, k)
    near = np.abs(lags) <= reach * (1.0 + 1e-12)
    distinct, where = np.unique(np.round(lags[near], 12), return_inverse=True)
    R = np.zeros((n_f, n_f, N, N))
    for a in range(n_f):
        for b in range(n_f):
            R[a, b][near] = rough.covariance(distinct, a, b)[where.ravel()]
    # E[g_j g_k^T] = O^-1 E[r_j r_k^T] O^-T with r = (h, h', ...)
    Q = np.einsum("pa,abjk,qb->pjqk", Oinv, R, Oinv).reshape(n_f * N, n_f * N)
    return 0.5 * (Q + Q.T), Oinv


class _Accumulator:
    """What the passes add up, output by output (k, R): the means, the exact feedthrough,
    the sums of the band below the split, of the band and of its last quarter, and for the
    arrivals the Psi columns and the cross sums."""

    def __init__(self, k: int, n_rows: int, groups: int):
        self.mean = np.full((k, n_rows), np.nan)
        self.feed = np.zeros((k, n_rows))
        self.tracked = np.zeros((k, n_rows), dtype=bool)
        self.below = np.zeros((k, n_rows))
        self.psi = np.zeros((k, n_rows, 4 * groups))
        self.cross = np.zeros((k, n_rows, 4 * groups))  # int alpha kappa: feedthrough part + sums below
        self.cross_band = np.zeros((k, n_rows, 4 * groups))


def tapered_sum(model: Model, pseudo, rows_for, index_for, n_rows: int, tolerance: float,
                window: tuple[float, float], tracking: str, approach: str, growth: float = 0.0,
                cutoff: float | None = None, cache: dict | None = None) -> FrequencySum:
    """The exact-lag mean and variance of the rows by the tapered sum (module docstring).

    ``rows_for(seg, ks)``, ``index_for(seg)``: the rows of a segment at its outputs and where
    they go among the ``n_rows``; ``window`` = (x_lo, x_hi) the profile the responses see
    after the units start being tracked; ``approach`` smooth (units start at rest) or rough
    (in stationary motion); ``growth``, ``cutoff``: as :func:`gwpaper.methods.exact_lag`'s;
    ``cache``: a dict the caller keeps between solves of the same model (the error estimate's
    rerun), holding the arrival statistics so that they are computed once.
    """
    tau = pseudo.tau
    k = len(tau)
    width = window[1] - window[0]
    if model.roughness.kind == "spectrum" and model.roughness.analytic and approach == "smooth":
        return _band_sum(model, pseudo, rows_for, index_for, n_rows, width, tracking)
    spacing = 2.0 * math.pi / (PERIOD * width)
    weight_of = TaperedSpectrum(model, width)
    omega_sys = model.fastest_rate
    stop = weight_of.negligible_beyond()
    start = arrival.starters(model, tracking) if approach == "rough" else None
    groups = 0 if start is None else len(start.unit)
    acc = _Accumulator(k, n_rows, groups)
    Q, Oinv = _lag_covariance(model, window[1] - window[0] if tracking == "on_beam" else math.inf)
    derivs = model.n_f - 1
    bands = _Bands(spacing, omega_sys, stop, growth, cutoff)
    stats = None
    resolved = 0.0  # the highest frequency the arrival statistics resolve
    columns = 0
    var = None
    change = tail = 0.0
    while True:
        first = columns == 0
        omega = bands.omega()
        if start is not None and omega[-1] > resolved:
            resolved = max(bands.reach(), float(omega[-1]))
            margin = TAPER * width
            key = (window, resolved, derivs)
            if cache is not None and cache.get("arrival", (None,))[0] == key:
                stats = cache["arrival"][1]
            else:
                stats = arrival.statistics(model, start, (window[0] - margin, window[1] + margin), resolved, derivs)
                if cache is not None:
                    cache["arrival"] = (key, stats)
        kappa = None if stats is None else _window_transform(stats, window, omega)
        n_arr = 4 * groups if first else 0
        consume = _consumer(model, acc, index_for, first, n_arr, omega, spacing, weight_of(omega),
                            bands.split_count(), Q, Oinv, stats, kappa, tau)
        cols = np.concatenate([np.zeros(n_arr), omega])
        amplitude = np.concatenate([np.zeros(n_arr), np.ones(len(omega))])
        arrive = _arrive(start, n_arr) if first and start is not None else None
        pseudo.run(cols, rows_for, consume, amplitude=amplitude, arrive=arrive, mean=first)
        columns += len(cols)
        var, change, tail = _assemble(acc, stats, consume, omega, bands)
        if not (np.all(np.isfinite(var[acc.tracked])) and np.isfinite(change + tail)):
            raise NonFiniteSum("the exact-lag variances are not finite: a frequency's pseudo-state diverged; lower "
                               "solver.max_step or check for an extremely stiff unit or a very short roughness.dc_L")
        if change + tail < tolerance or cutoff is not None or bands.done():
            break
        if columns > MAX_COLUMNS:
            raise SolverError(f"exact-lag frequency sum not converged after {columns} frequencies (cutoff "
                              f"{bands.hi:.4g}): last band changed the peak variances by {change:.1e}, tail bound "
                              f"{tail:.1e}, tolerance {tolerance:.0e}; raise solver.exact_lag_rtol")
        bands.next()
    variance = np.where(acc.tracked, np.maximum(var, 0.0), np.nan)
    return FrequencySum(acc.mean, variance, change + tail, tail, columns, bands.hi, spacing)


def _band_sum(model: Model, pseudo, rows_for, index_for, n_rows: int, width: float, tracking: str) -> FrequencySum:
    """The sum over an analytic spectrum's band by :func:`band_rule`, units starting at rest: one
    pass, the feedthrough exact as in the tapered sum. Its cutoff is the band's top, its
    spacing the widest gap between nodes."""
    omega, w, error = band_rule(model.roughness, width)
    acc = _Accumulator(len(pseudo.tau), n_rows, 0)
    Q, Oinv = _lag_covariance(model, width if tracking == "on_beam" else math.inf)
    consume = _consumer(model, acc, index_for, True, 0, omega, 1.0, w * model.roughness.spectrum(omega), len(omega),
                        Q, Oinv, None, None, pseudo.tau)
    pseudo.run(omega, rows_for, consume, amplitude=np.ones(len(omega)), arrive=None, mean=True)
    var = acc.feed + acc.below
    if not np.all(np.isfinite(var[acc.tracked])):
        raise NonFiniteSum("the exact-lag variances are not finite: a frequency's pseudo-state diverged; lower "
                           "solver.max_step or check for an extremely stiff unit")
    variance = np.where(acc.tracked, np.maximum(var, 0.0), np.nan)
    return FrequencySum(acc.mean, variance, error, 0.0, len(omega), float(model.roughness.band[1]),
                        float(np.max(np.diff(omega))))


class _Bands:
    """The frequencies of each pass: 0 to the first cutoff, then bands above it (or the given
    cutoff in one pass), up to where the tapered spectrum has vanished."""

    def __init__(self, spacing: float, omega_sys: float, stop: float, growth: float, cutoff: float | None):
        self.spacing, self.omega_sys, self.stop, self.growth = spacing, omega_sys, stop, growth
        self.fixed = cutoff is not None
        self.m_lo = 0
        if cutoff is not None:  # one pass over another solve's frequencies, all "below"
            self.m_hi = self.m_split = int(round(cutoff / spacing))
            return
        first = CUTOFF_FACTOR * omega_sys
        if stop <= ONE_PASS * first:  # a band-limited spectrum within reach: all of it in one pass
            self.m_hi = self.m_split = max(2, int(math.ceil(stop / spacing)))
            return
        self.m_split = int(math.ceil(min(first, stop) / spacing))
        top = min((CUTOFF_FACTOR + BAND_FACTOR) * omega_sys, stop)
        self.m_hi = max(self.m_split + 2, int(math.ceil(top / spacing)))

    @property
    def hi(self) -> float:
        return self.m_hi * self.spacing

    def omega(self) -> np.ndarray:
        return np.arange(self.m_lo, self.m_hi + 1) * self.spacing

    def reach(self) -> float:
        """The highest frequency the sum may need soon (the arrival's window transform is resolved
        to it; a later band beyond it resolves more)."""
        return min(2.0 * self.hi, self.stop)

    def split_count(self) -> int:
        return int(np.count_nonzero(np.arange(self.m_lo, self.m_hi + 1) <= self.m_split))

    def done(self) -> bool:
        return self.hi >= self.stop

    def next(self) -> None:
        wide = max(BAND_FACTOR * self.omega_sys, self.growth * self.hi)
        self.m_lo, self.m_hi = self.m_hi + 1, max(self.m_hi + 2, int(math.ceil((self.hi + wide) / self.spacing)))
        self.m_split = self.m_lo - 1


def clenshaw_curtis(n: int) -> np.ndarray:
    """Weights of the n Chebyshev points cos(pi j / (n - 1)) on [-1, 1] (Waldvogel 2006)."""
    N = n - 1
    theta = np.pi * np.arange(n) / N
    w = np.ones(n)
    for k in range(1, N // 2 + 1):
        b = 1.0 if 2 * k == N else 2.0
        w -= b / (4 * k * k - 1) * np.cos(2 * k * theta)
    c = np.full(n, 2.0)
    c[[0, -1]] = 1.0
    return c * w / N


def _window_transform(stats: arrival.ArrivalStatistics, window: tuple[float, float], omega: np.ndarray) -> np.ndarray:
    """int kappa(x) T(x) e^{i omega x} dx (K, 4 G), T = 1 on the window and falling smoothly to 0
    over the statistics' margins (module docstring): Clenshaw-Curtis on their Chebyshev points."""
    x = stats.nodes
    return np.exp(1j * np.outer(omega, x)) @ _tapered_weights(stats, window)


def _tapered_weights(stats: arrival.ArrivalStatistics, window: tuple[float, float]) -> np.ndarray:
    """Clenshaw-Curtis weights times the window's taper times kappa (n, 4 G), once per statistics."""
    cached = getattr(stats, "_tapered", None)
    if cached is not None and cached[0] == window:
        return cached[1]
    lo, hi = stats.interval
    x = stats.nodes
    margin = window[0] - lo
    taper = (1.0 - _smooth_step((window[0] - x) / margin)) * (1.0 - _smooth_step((x - window[1]) / margin))
    w = clenshaw_curtis(len(x)) * 0.5 * (hi - lo) * taper
    out = w[:, None] * stats.kappa[0]
    stats._tapered = (window, out)
    return out


def _arrive(start, n_arr: int):
    """The first pass's arrival columns: the group of a newly tracked unit starts with e_k."""
    def init(seg, units, phase, omega):
        out = np.zeros((4 * len(units), len(omega)), complex)
        for i, j in enumerate(units):
            g = start.group[j]
            for b in range(4):
                out[b * len(units) + i, 4 * g + b] = 1.0
        return out
    return init


def _consumer(model, acc, index_for, first, n_arr, omega, spacing, S_tilde, split, Q, Oinv, stats, kappa, tau):
    """The ``consume`` of one pass (see PseudoExcitation.run): accumulates into ``acc`` and
    into the pass's own band sums (its attributes ``band``, ``last``)."""
    weight = 2.0 * spacing * S_tilde
    cross_weight = spacing / math.pi * np.ones(len(omega))
    if omega[0] == 0.0:
        weight[0] *= 0.5
        cross_weight[0] *= 0.5
    quarter = max(2, (len(omega) - split) // 4)
    k, R = acc.below.shape

    def consume(seg, ks, rows_seg, A, F, E):
        idx = index_for(seg)
        sub = seg.model
        if first:
            acc.tracked[ks[:, None], idx] = True
            acc.mean[ks[:, None], idx] = E
            ch = rows_seg[..., sub.block("h")]  # (c, R_seg, n_f N_seg)
            sel = _stage_units(model, seg.units)
            acc.feed[ks[:, None], idx] = np.einsum("cra,ab,crb->cr", ch, Q[np.ix_(sel, sel)], ch)
            if n_arr:
                acc.psi[ks[:, None], idx] = A[..., :n_arr].real
                acc.cross[ks[:, None], idx] += _feed_cross(model, seg, ks, ch, Oinv, stats, tau)
        A, F = A[..., n_arr:], F[..., n_arr:]
        integrand = A.real * (A.real + 2.0 * F.real) + A.imag * (A.imag + 2.0 * F.imag)
        acc.below[ks[:, None], idx] += integrand[..., :split] @ weight[:split]
        consume.band[ks[:, None], idx] = integrand[..., split:] @ weight[split:]
        consume.last[ks[:, None], idx] = np.abs(integrand[..., -quarter:]) @ np.abs(weight[-quarter:])
        if kappa is not None:
            true = A * np.exp(1j * np.outer(tau[ks], omega))[:, None, :]  # modulated back to alpha^
            wk = np.conj(kappa) * cross_weight[:, None]  # (K, 4 G)
            acc.cross[ks[:, None], idx] += np.real(true[..., :split] @ wk[:split])
            acc.cross_band[ks[:, None], idx] = np.real(true[..., split:] @ wk[split:])

    consume.band = np.zeros((k, R))
    consume.last = np.zeros((k, R))
    consume.quarter = quarter
    return consume


def _stage_units(model: Model, units: np.ndarray) -> np.ndarray:
    """Indices (into the whole train's filter block) of the stages of ``units``, stage-major."""
    return (np.arange(model.n_f)[:, None] * model.N + np.asarray(units)[None, :]).ravel()


def _feed_cross(model, seg, ks, ch, Oinv, stats, tau) -> np.ndarray:
    """sum_j e_j . kappa^(a)(x_j(tau)): the feedthrough's part of the cross integral (c, R, 4 G)."""
    n_f, n_seg = model.n_f, len(seg.units)
    coef = ch.reshape(ch.shape[:2] + (n_f, n_seg))  # (c, R, stage, unit)
    e = np.einsum("crsj,sa->craj", coef, Oinv)  # on h^(a) of each unit
    x = tau[ks][:, None] - model.units.d[seg.units][None, :]  # (c, units)
    out = 0.0
    for a in range(n_f):
        kap = stats.cross(x, a)  # (c, units, 4 G)
        out = out + np.einsum("crj,cjs->crs", e[:, :, a], kap)
    return out


def _assemble(acc, stats, consume, omega, bands):
    """The variance after this pass, the change of its peaks over the pass's band and the
    tail bound (as exact_lag's band test)."""
    def total(band_part, cross_band):
        var = acc.feed + acc.below + band_part
        if stats is not None:
            P = stats.covariance
            var = var + np.einsum("krs,st,krt->kr", acc.psi, P, acc.psi)
            var = var + 2.0 * np.einsum("krs,krs->kr", acc.psi, acc.cross + cross_band)
        return np.where(acc.tracked, var, np.nan)

    band, last = consume.band, consume.last
    without = total(0.0, 0.0)
    var = total(band, acc.cross_band)
    peak_before = np.nanmax(np.where(acc.tracked, without, -np.inf), axis=0, initial=0.0)
    peak = np.nanmax(np.where(acc.tracked, var, -np.inf), axis=0, initial=0.0)
    scale = np.where(peak > 0.0, peak, 1.0)
    change = float(np.max(np.abs(peak - peak_before) / scale, initial=0.0))
    w_lo, w_hi = omega[-consume.quarter], omega[-1]
    at_peak = np.argmax(np.where(acc.tracked, var, -np.inf), axis=0), np.arange(var.shape[1])
    tail = 0.0 if bands.done() else TAIL_MARGIN * float(np.max(last[at_peak] / scale)) * w_lo**2 / max(
        w_hi**2 - w_lo**2, 1e-300)
    # the band now counts as below
    acc.below += band
    acc.cross += acc.cross_band
    acc.cross_band[...] = 0.0
    return var, change, tail
