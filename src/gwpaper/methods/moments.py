"""Mean and covariance of the state (paper eqs 3.5, 3.6): the Magnus recursion and the entry points.

    m' = A(tau) m + C,        P' = A(tau) P + P A(tau)^T + G,   G = B Q B^T.

Two integrators share this interface (:func:`solve_moments`):

``magnus`` (default, fast)
    *Steps.* The time axis is cut at every output time and at every event where A(tau)
    has a kink (a unit entering, crossing the interior support, leaving); each interval
    is split into equal steps no longer than ``max_step`` (with the default 1001 output
    points: one step per output interval). On a step [t0, t0 + h], A is replaced by a
    Magnus generator Omega of the system augmented by the constant forcing column:
    fourth order from two Gauss points, Omega = h/2 (A1 + A2) + sqrt(3)/12 h^2 [A2, A1],
    or sixth order from three (Blanes, Casas & Ros 2000, three commutators). Its
    exponential gives the transition matrix F and the forcing increment gamma
    (m <- F m + gamma); it is exact for constant A, so the fast, lightly damped high
    modes cost nothing in stability or phase. The noise increment is Simpson's rule on
    t0, t0 + h/2, t0 + h with the step's generator, H = exp(Omega/2), G = q0 L L^T:
    Qd = h q0/6 (F L L^T F^T + 4 H L L^T H^T + L L^T), formed for a chunk of steps at
    once from its factor, S S^T with S = sqrt(h q0/6) [F L, 2 H L] (n x 2N), plus the
    constant h q0/6 L L^T on the filter block; the recursion P <- F P F^T + Qd keeps P
    positive semidefinite by construction, and each step is two matrix products.

    *Rooms.* :mod:`gwpaper.methods.magnus` cuts the grid and forms the generators
    (fourth or sixth order by omega_max h), :mod:`gwpaper.methods.expm` computes their
    exponentials in batches, :mod:`gwpaper.methods.propagators` interpolates the step
    propagators between events, and this module runs the recursion over the steps.
    Models that share a time grid (same numbers of units and modes; a sweep over f_v at
    fixed l/L) are solved together (:func:`solve_moments_batch`,
    :func:`response_moments_batch`): their exponentials form one batch, the recursion
    runs once over the stack of covariances.

    *Error control and checks.* The interpolation is error-controlled
    (:mod:`gwpaper.methods.propagators`; its effect on the moments: below 1e-8 of their size, tests/test_fast_solver.py, against
    step-by-step exponentials); the Magnus order by omega_max h; the exponential by its
    remainder bound. Against the ``ode`` integrator at rtol 1e-11 (itself checked
    against Magnus with max_step / 10), benchmarks/bench_solver.py measures the
    largest relative error of max E and max VAR over all responses of the paper's two-
    and eight-unit cases (6 and 12 modes, f_v = 0.08, 0.12): at most 4e-6 (E, the
    midspan acceleration of the eight-unit 6-mode case) and 8e-6 (VAR, set by the
    noise quadrature, O(h^2) with a small constant); tests/test_fast_solver.py checks
    the corners of the response surface (f_v = 0.02 and 0.14) to 1e-5 / 1e-4. A solve
    through :func:`gwpaper.solve` also estimates its own error, by a rerun with twice
    the step, and refines the step to ``solver.rtol`` (:mod:`gwpaper.methods.accuracy`).

``ode`` (reference)
    scipy ``solve_ivp`` (DOP853) on the mean and the upper triangle of P
    (:mod:`gwpaper.methods.ode`). Slow; used to verify the fast path.

Outputs are symmetrised and checked symmetric and positive semidefinite
(:mod:`gwpaper.methods.checks`).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Iterator, Sequence

import numpy as np

from ..model.system import Model
from .checks import PSD_TOLERANCE, CovarianceError, check_covariance, check_outputs
from .magnus import Frame, check_batch, event_times, fine_grid, frame
from .progress import advance
from .propagators import CHUNK_FLOATS, INTERPOLATION_TOLERANCE, Propagators
from .state import Moments, initial_covariance


def magnus_table(frames: Sequence[Frame], tau_out: np.ndarray, max_step: float, interpolate: bool = True,
                 order: int | None = None, tolerance: float = INTERPOLATION_TOLERANCE
                 ) -> tuple[Propagators, np.ndarray]:
    """The step table of a grid (output times and events, steps <= max_step) and the
    index of every output time in it."""
    check_batch(frames)
    events = np.unique(np.concatenate([event_times(f.model) for f in frames]))
    grid, out_index = fine_grid(tau_out, events, max_step)
    return Propagators(frames, grid, events, interpolate, tolerance, order), out_index


def _recursion(table: Propagators, out_index: np.ndarray, m0: np.ndarray, P0: np.ndarray, batch: int = 512
               ) -> Iterator[tuple[slice, np.ndarray, np.ndarray]]:
    """Yield (output slots, means (B, c, n), covariances (B, c, n, n)) chunk by chunk.

    m0 (B, n), P0 (B, n, n). The recursion runs in the balanced coordinates
    Xhat = D^-1 X of the table (D = diag(table.d)) on W = [P ; m^T] (the mean rides along
    as one more row of the first product), and so are the yielded values: balanced and
    not symmetrised (P is symmetric to round-off). They are views, valid until the next
    chunk.
    """
    B, n = m0.shape
    d = table.d  # (B, n)
    steps = len(table.h)
    is_out = np.zeros(steps + 1, dtype=bool)
    is_out[out_index] = True
    slot = np.cumsum(is_out) - 1
    P0 = np.asarray(P0, dtype=float)
    m0h = np.asarray(m0, dtype=float) / d
    P0h = 0.5 * (P0 + np.swapaxes(P0, -1, -2)) / (d[:, :, None] * d[:, None, :])
    yield slice(0, 1), m0h[:, None], P0h[:, None]
    # one model: plain 2-D arrays (numpy's per-call overhead is lower than on stacks).
    # W = [P ; m^T] (rows): W F^T = [P F^T ; (F m)^T] in one product, then F (P F^T); both
    # products have contiguous operands (F^T is made contiguous once per chunk); the
    # noise increments Qd of a chunk come from the table in one batch
    lead = (slice(None),) if B > 1 else (0,)
    W = np.concatenate([P0h, m0h[:, None, :]], axis=-2)[lead]
    P, m = W[..., :n, :], W[..., n, :]
    T = np.empty_like(W)
    Tp, Tm = T[..., :n, :], T[..., n, :]
    K = max(16, min(batch, CHUNK_FLOATS // (B * n * n)))
    every = (slice(None),) + lead
    wm = np.empty((K,) + m.shape)
    wc = np.empty((K,) + P.shape)
    matmul, add = np.matmul, np.add
    for start in range(0, steps, K):
        stop = min(start + K, steps)
        F, gamma, Q = table.chunk(start, stop)
        F, gamma, Q = F[every], gamma[every], (None if Q is None else Q[every])
        FT = np.ascontiguousarray(np.swapaxes(F, -1, -2))
        flags = is_out[start + 1:stop + 1]
        o = 0
        for j, flag in enumerate(flags.tolist()):
            matmul(W, FT[j], out=T)  # [P F^T ; (F m)^T]
            add(Tm, gamma[j], out=m)
            matmul(F[j], Tp, out=P)
            if Q is not None:
                add(P, Q[j], out=P)
            if flag:
                wm[o] = m
                wc[o] = P
                o += 1
        advance(stop - start)
        if o:
            s0 = int(slot[start + 1 + np.flatnonzero(flags)[0]])
            means, covs = (wm[None, :o], wc[None, :o]) if B == 1 else (wm[:o].swapaxes(0, 1), wc[:o].swapaxes(0, 1))
            yield slice(s0, s0 + o), means, covs


def _sym(P: np.ndarray) -> np.ndarray:
    return 0.5 * (P + np.swapaxes(P, -1, -2))


def _finite(*arrays) -> None:
    if not all(np.all(np.isfinite(a)) for a in arrays):
        raise CovarianceError("the moments are not finite: the integration diverged; "
                              "lower solver.max_step or check for an extremely stiff unit")


def _collect(frames, tau_out, m0, P0, max_step, batch, interpolate, check: float | None = None) -> list[Moments]:
    B, n = m0.shape
    table, out_index = magnus_table(frames, tau_out, max_step, interpolate)
    d = table.d
    DD = d[:, None, :, None] * d[:, None, None, :]
    means = np.empty((B, len(tau_out), n))
    covs = np.empty((B, len(tau_out), n, n))
    for slots, mo, Po in _recursion(table, out_index, m0, P0, batch):
        means[:, slots] = mo * d[:, None, :]
        covs[:, slots] = _sym(Po) * DD
        if check is not None:
            check_outputs(slots, covs[:, slots], len(tau_out), check)
    _finite(means, covs)
    return [Moments(tau=tau_out, mean=means[b], covariance=covs[b]) for b in range(B)]


def integrate_magnus(model: Model, tau_out: np.ndarray, m0: np.ndarray, P0: np.ndarray,
                     max_step: float = 0.004, batch: int = 512, interpolate: bool = True) -> Moments:
    """Magnus integration of one model (see the module docstring).

    ``batch`` bounds the steps whose propagators are held at once; ``interpolate=False``
    computes every step's exponential (the check of the interpolated propagators).
    """
    return _collect([frame(model)], np.asarray(tau_out, dtype=float), np.asarray(m0)[None],
                    np.asarray(P0)[None], max_step, batch, interpolate)[0]


def solve_moments(model: Model, tau_out: np.ndarray, approach: str = "smooth", integrator: str = "magnus",
                  max_step: float = 0.004, rtol: float = 1e-9) -> Moments:
    """Mean and covariance of X at the output times, from the static initial state."""
    if integrator == "magnus":
        return solve_moments_batch([model], tau_out, approach=approach, max_step=max_step)[0]
    if integrator != "ode":
        raise ValueError(f"unknown integrator {integrator!r}")
    from .ode import integrate_ode  # the reference only: scipy.integrate is not imported by every job

    res = integrate_ode(model, tau_out, model.initial_mean(), initial_covariance(model, approach), rtol=rtol)
    # The Magnus recursion P <- F P F^T + Qd preserves PSD up to round-off; the
    # reference ODE does not (its local errors are only bounded by atol), so its
    # check is looser.
    check_covariance(res.covariance, max(PSD_TOLERANCE, 1e4 * rtol))
    return res


def _initial_states(frames: Sequence[Frame], approach: str | Sequence[str]) -> tuple[np.ndarray, np.ndarray]:
    """Stacked initial means and covariances; ``approach`` is one for all or one per model
    (the initial state is the only place it enters, so both approaches share a batch)."""
    approaches = [approach] * len(frames) if isinstance(approach, str) else list(approach)
    if len(approaches) != len(frames):
        raise ValueError(f"{len(approaches)} approaches for {len(frames)} models")
    m0 = np.stack([f.model.initial_mean() for f in frames])
    P0 = np.stack([initial_covariance(f.model, a, f.A0) for f, a in zip(frames, approaches)])
    return m0, P0


def solve_moments_batch(models: Sequence[Model], tau_out: np.ndarray, approach: str = "smooth",
                        max_step: float = 0.004, batch: int = 512) -> list[Moments]:
    """:func:`solve_moments` (Magnus) of several models on one time grid, solved together.

    The models must have the same numbers of units and modes (e.g. one vehicle at
    several speeds); events of all of them cut the common grid. Returns one
    :class:`Moments` per model, each checked like :func:`solve_moments`.
    """
    frames = [frame(m) for m in models]
    tau_out = np.asarray(tau_out, dtype=float)
    m0, P0 = _initial_states(frames, approach)
    return _collect(frames, tau_out, m0, P0, max_step, batch, True, check=PSD_TOLERANCE)


def response_moments_batch(models: Sequence[Model], tau_out: np.ndarray, rows: np.ndarray,
                           approach: str | Sequence[str] = "smooth", max_step: float = 0.004,
                           batch: int = 512, order: int | None = None,
                           tolerance: float = INTERPOLATION_TOLERANCE, final: bool = False):
    """c.m and c P c^T of linear responses R = c(tau).X of several models solved together.

    ``approach``: one for every model or a list, one per model. ``final``: also return
    the mean (B, n) and covariance (B, n, n) of the state at the last output time (to
    continue a solution past it, e.g. the beam's free vibration after the last exit).

    ``rows`` is (B, k, r, size) (time-dependent rows) or (B, r, size); returns
    (mean, variance), each (B, r, k), without holding every covariance in memory.
    The offsets d(tau) of R = c.X + d are the caller's. Covariances are checked like
    :func:`solve_moments` before they are projected. ``order`` and ``tolerance``: the
    Magnus order (default by omega_max h) and the interpolation tolerance of the table.
    """
    mean, var, _, last = _projected([frame(m) for m in models], tau_out, rows, approach, max_step, batch, order,
                                    tolerance)
    return (mean, var, last) if final else (mean, var)


@dataclass
class ResponseMoments:
    """E and VAR (k, R) of a model's rows, and the step table's longest step and order."""

    mean: np.ndarray
    variance: np.ndarray
    step: float
    order: int


def response_moments(model: Model, tau_out: np.ndarray, rows: np.ndarray, approach: str = "smooth",
                     max_step: float = 0.004, order: int | None = None) -> ResponseMoments:
    """:func:`response_moments_batch` of one model, rows (k, R, size) -> E, VAR (k, R)."""
    mean, var, table, _ = _projected([frame(model)], tau_out, np.asarray(rows)[None], approach, max_step, 512,
                                     order, INTERPOLATION_TOLERANCE)
    return ResponseMoments(mean[0].T, var[0].T, float(np.max(table.h, initial=0.0)), table.order)


def _projected(frames, tau_out, rows, approach, max_step, batch, order, tolerance):
    tau_out = np.asarray(tau_out, dtype=float)
    rows = np.asarray(rows, dtype=float)
    B, k = len(frames), len(tau_out)
    if rows.ndim == 3:
        rows = rows[:, None]
    m0, P0 = _initial_states(frames, approach)
    table, out_index = magnus_table(frames, tau_out, max_step, order=order, tolerance=tolerance)
    # c X = (c D) Xhat: the balanced moments are projected on the scaled rows; rows that do
    # not change with tau (v, M, S, body accelerations) go through one product per chunk
    fixed = np.all(rows == rows[:, :1], axis=(0, 1, 3))  # (r,)
    d = table.d[:, None, None, :]
    c0 = np.ascontiguousarray(np.swapaxes(rows[:, 0, fixed] * d[:, 0], -1, -2))  # (B, n, r0)
    moving = rows[:, :, ~fixed] * d  # (B, k or 1, r1, n)
    mean = np.empty((B, rows.shape[2], k))
    var = np.empty((B, rows.shape[2], k))
    for slots, mo, Po in _recursion(table, out_index, m0, P0, batch):
        check_outputs(slots, Po, k, PSD_TOLERANCE, symmetrize=True)
        cnt, n = slots.stop - slots.start, Po.shape[-1]
        if c0.shape[-1]:  # (B, c n, n) @ (B, n, r0) -> c_r P: then times c_r, summed over n
            mean[:, fixed, slots] = np.matmul(mo, c0).swapaxes(1, 2)
            Pc = np.matmul(Po.reshape(B, cnt * n, n), c0).reshape(B, cnt, n, -1)
            var[:, fixed, slots] = np.einsum("bknr,bnr->brk", Pc, c0)
        if moving.shape[2]:
            cm = moving[:, slots] if moving.shape[1] > 1 else moving
            mean[:, ~fixed, slots] = np.matmul(cm, mo[..., None])[..., 0].swapaxes(1, 2)
            var[:, ~fixed, slots] = np.sum(np.matmul(cm, Po) * cm, axis=-1).swapaxes(1, 2)
    _finite(mean, var)
    d = table.d  # the state at the last output time, scaled back
    last = (mo[:, -1] * d, _sym(Po[:, -1]) * (d[:, :, None] * d[:, None, :]))
    return mean, var, table, last
