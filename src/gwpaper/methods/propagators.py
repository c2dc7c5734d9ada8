"""Step propagators of the Magnus recursion, Chebyshev-interpolated between events.

Only the unit-beam coupling blocks of A depend on tau, and only through the contact
points s_j = tau - d_j moving through the smooth mode shapes. Between two events the
step's F, gamma and H B are therefore analytic functions of the step's start time (for
a fixed step length; on a uniform output grid nearly every step has the same length).
They are sampled at Chebyshev-Lobatto points of each event interval, degree 7 first,
doubled (nested points: a doubling only adds the new ones) until the estimated
interpolation error of every block (the last two Chebyshev coefficients, extrapolated
by their decay rate) is below ``INTERPOLATION_TOLERANCE`` (1e-9) of the block's size
in the balanced coordinates, or degree 56; then every step of the interval is
evaluated from the interpolant. Groups too short to gain, intervals that do not
converge, and the steps that end at an event are computed one by one
(:func:`gwpaper.methods.magnus.node_values`). The paper's two-unit case needs 91
exponentials instead of 1000, the eight-unit cases 250-280 (events every 0.07).

The interpolation's effect on the moments is below 1e-8 of their size
(tests/test_fast_solver.py, against step-by-step exponentials).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from .magnus import MAGNUS4_LIMIT, Frame, node_values, packed_layout

INTERPOLATION_TOLERANCE = 1e-9  # estimated interpolation error / block size, balanced coordinates
#: Chebyshev degree of a group's first Lobatto points, doubled (nested points) until the
#: estimate converges or MAX_DEGREE; the start only matters for efficiency
START_DEGREE, MAX_DEGREE = 7, 56
#: floats per step-major array in one chunk of the recursion (2 MB): at these matrix
#: sizes a pass over memory costs about as much as a matrix product, so the working set
#: is kept near the caches
CHUNK_FLOATS = 1 << 18


def _lobatto(d: int) -> np.ndarray:
    return np.cos(np.pi * np.arange(d + 1) / d)


def _chebyshev_coefficients(V: np.ndarray, d: int) -> np.ndarray:
    """Coefficients (..., d+1, M) of the interpolant through values at Lobatto points."""
    j = np.arange(d + 1)
    W = np.cos(np.pi * np.outer(j, j) / d) * (2.0 / d)
    W[:, [0, d]] *= 0.5
    W[[0, d], :] *= 0.5
    return np.matmul(W, V)


def _chebyshev_basis(x: np.ndarray, d: int) -> np.ndarray:
    T = np.empty((len(x), d + 1))
    T[:, 0] = 1.0
    if d > 0:
        T[:, 1] = x
    for k in range(2, d + 1):
        T[:, k] = 2.0 * x * T[:, k - 1] - T[:, k - 2]
    return T


def magnus_order(model, h: float) -> int:
    """4 or 6: the Magnus generator's order for steps up to h. The fourth-order
    generator's error on the fastest mode grows like (omega_max h)^5 (a_mid, measured:
    2e-7 at omega h = 0.4, 1e-4 at 1.5); above MAGNUS4_LIMIT the sixth-order one is used
    (8e-7 at 1.5). omega_max is the fastest rate of the system, beam modes and units on
    rigid ground (:meth:`gwpaper.model.system.Model.fastest_rate`)."""
    return 4 if model.fastest_rate * h <= MAGNUS4_LIMIT else 6


@dataclass
class _Interpolant:
    lo: float
    hi: float
    h: float
    coef: np.ndarray  # (B, d+1, M)


class Propagators:
    """F, gamma and the noise terms of every step of a grid, for a batch of models,
    chunk by chunk, in the balanced coordinates X = D Xhat of each model.

    Steps are grouped by event interval and step length; a group's packed values are
    Chebyshev-interpolated in the step's start time when that converges and saves work
    (see the module docstring), otherwise computed step by step.
    """

    def __init__(self, frames: Sequence[Frame], grid: np.ndarray, events: np.ndarray,
                 interpolate: bool = True, tolerance: float = INTERPOLATION_TOLERANCE, order: int | None = None):
        self.frames = frames
        model = frames[0].model
        self.n, self.N = model.size, model.N
        self.layout = packed_layout(self.n, self.N)
        self.t0 = grid[:-1]
        self.h = np.diff(grid)
        self.group = np.full(len(self.h), -1)  # interpolant index, -1: step by step
        self.interpolants: list[_Interpolant] = []
        self.exponentials = 0  # exponentials computed: interpolation nodes + direct steps
        self.noisy = any(f.q0 > 0.0 for f in frames)
        scale = np.stack([f.scale for f in frames])  # (B, n+1)
        self.d = scale[:, :self.n]
        self.gamma_scale = 1.0 / scale[:, self.n:]  # gamma of Xhat = gammahat / d_aug
        self.h_block = model.block("h")
        # the lag model's noise factor B R (R R^T = rho), balanced, on the filter block
        self.R = np.stack([f.R for f in frames])  # (B, N, N)
        self.L_h = (np.stack([f.B for f in frames]) / self.d[:, :, None])[:, self.h_block] @ self.R
        self.LL_h = self.L_h @ np.swapaxes(self.L_h, -1, -2)  # (B, N, N)
        self.q0 = np.array([f.q0 for f in frames])
        # (``order`` given: the caller's, e.g. one order for all segments of a run)
        self.order = order or max(magnus_order(f.model, float(np.max(self.h, initial=0.0))) for f in frames)
        if interpolate and len(self.h):
            self._build(events, tolerance)
        direct = np.flatnonzero(self.group < 0)
        self.exponentials += len(direct)
        # the steps computed one by one (those at events, few) in one batch, if small
        self.direct, self.direct_slot = None, None
        if len(direct) and len(direct) * len(frames) * self.layout["HB"].stop <= CHUNK_FLOATS * 16:
            self.direct = node_values(frames, self.t0[direct], self.h[direct], self.order)
            self.direct_slot = np.zeros(len(self.h), dtype=int)
            self.direct_slot[direct] = np.arange(len(direct))

    def _build(self, events: np.ndarray, tolerance: float) -> None:
        interval = np.searchsorted(events, self.t0, side="right")
        hkey = np.round(self.h / float(np.max(self.h)) * 1e10).astype(np.int64)
        _, inverse, counts = np.unique(np.stack([interval, hkey], axis=1), axis=0,
                                       return_inverse=True, return_counts=True)
        inverse = inverse.ravel()
        groups = []  # [steps, lo, hi, h, degree, values]
        for g in np.flatnonzero(counts > START_DEGREE + 1):
            idx = np.flatnonzero(inverse == g)
            lo, hi = float(self.t0[idx[0]]), float(self.t0[idx[-1]])
            if hi > lo:
                groups.append([idx, lo, hi, float(np.mean(self.h[idx])), START_DEGREE, None])
        # all groups are refined together, one batch of exponentials per level
        active = list(range(len(groups)))
        while active:
            taus, hs = [], []
            for g in active:
                idx, lo, hi, h, d, V = groups[g]
                x = _lobatto(d) if V is None else _lobatto(2 * d)[1::2]
                taus.append(lo + 0.5 * (x + 1.0) * (hi - lo))
                hs.append(np.full(len(x), h))
            values = node_values(self.frames, np.concatenate(taus), np.concatenate(hs), self.order)
            self.exponentials += values.shape[1]
            start, still = 0, []
            for g, t in zip(active, taus):
                new = values[:, start:start + len(t)]
                start += len(t)
                grp = groups[g]
                if grp[5] is None:
                    grp[5] = new
                else:  # nested doubling: the new Lobatto points are the odd ones of degree 2d
                    d, V = grp[4], grp[5]
                    V2 = np.empty((V.shape[0], 2 * d + 1, V.shape[2]))
                    V2[:, 0::2], V2[:, 1::2] = V, new
                    grp[4], grp[5] = 2 * d, V2
                idx, lo, hi, h, d, V = grp
                coef = _chebyshev_coefficients(V, d)
                if self._converged(V, coef, d, tolerance):
                    self.group[idx] = len(self.interpolants)
                    self.interpolants.append(_Interpolant(lo, hi, h, coef))
                elif 2 * d <= MAX_DEGREE and 2 * d + 1 < len(idx):
                    still.append(g)
                # else: not converged, or no cheaper than stepping: step by step
            active = still

    def _converged(self, V: np.ndarray, coef: np.ndarray, d: int, tolerance: float) -> bool:
        """Estimated interpolation error of every block below tolerance x block size.

        The error of a Chebyshev interpolant of an analytic function is about the size
        of the first neglected coefficients. With t the largest of the last two
        coefficients and r^2 = t / (largest of the two before), the neglected ones sum
        to about t r / (1 - r) if they decay (r < 1/2); otherwise t itself is taken.
        All blocks are judged, noise factor included, whatever q0 is: the choice of
        degree must not depend on q0 (variances scale exactly with it, and the mean of a
        smooth and of a rough surface must be the same).
        """
        for blk in self.layout.values():
            if blk.stop == blk.start:  # no units: no input block
                continue
            size = np.max(np.abs(V[..., blk]))
            c = np.abs(coef[..., blk])
            tail = np.max(c[:, d - 1:])
            prev = np.max(c[:, d - 3:d - 1])
            r = math.sqrt(tail / prev) if prev > 0 else 1.0
            estimate = tail * r / (1.0 - r) if r < 0.5 else tail
            if estimate > tolerance * size:
                return False
        return True

    def packed(self, i0: int, i1: int) -> np.ndarray:
        """Packed balanced [F, gamma, H B] of steps i0..i1, (B, i1 - i0, M)."""
        B = len(self.frames)
        out = np.empty((B, i1 - i0, self.n * self.n + self.n + self.n * self.N))
        grp = self.group[i0:i1]
        direct = np.flatnonzero(grp < 0)
        if len(direct):
            if self.direct is not None:
                out[:, direct] = self.direct[:, self.direct_slot[i0 + direct]]
            else:
                out[:, direct] = node_values(self.frames, self.t0[i0:i1][direct], self.h[i0:i1][direct],
                                              self.order)
        for g in np.unique(grp[grp >= 0]):
            sel = np.flatnonzero(grp == g)  # a group's steps are consecutive
            a, b = int(sel[0]), int(sel[-1]) + 1
            it = self.interpolants[g]
            x = np.clip(2.0 * (self.t0[i0 + a:i0 + b] - it.lo) / (it.hi - it.lo) - 1.0, -1.0, 1.0)
            np.matmul(_chebyshev_basis(x, it.coef.shape[1] - 1), it.coef, out=out[:, a:b])
        return out

    def chunk(self, i0: int, i1: int):
        """Balanced, step-major Fhat (K, B, n, n), gammahat (K, B, n) and the noise increment.

        The noise increment is Simpson's rule with the step's nodes F, H = exp(Omega/2)
        and I, Qd = w (F L L^T F^T + 4 H L L^T H^T + L L^T), w = h q0 / 6 and L = B R
        the lag model's noise factor (the table holds H B, shared with the exact-lag
        method, :mod:`gwpaper.methods.exact_lag`). It is formed from its factor
        S = sqrt(w) [F L, 2 H L] as S S^T, plus w L L^T, which lives on the filter block
        (K, B, n, n); so it is positive semidefinite by construction. None on a smooth
        surface.
        """
        n, N, lay, hb = self.n, self.N, self.layout, self.h_block
        V = np.ascontiguousarray(np.swapaxes(self.packed(i0, i1), 0, 1))  # (K, B, M)
        K, B = V.shape[:2]
        F = V[..., lay["F"]].reshape(K, B, n, n)
        gamma = V[..., lay["gamma"]] * self.gamma_scale
        if not self.noisy:
            return F, gamma, None
        w = self.q0[None, :] * self.h[i0:i1, None] / 6.0  # (K, B)
        S = np.empty((K, B, n, 2 * N))
        np.matmul(F[..., hb], self.L_h, out=S[..., :N])  # F L: L lives on the filter rows
        np.matmul(V[..., lay["HB"]].reshape(K, B, n, N), 2.0 * self.R, out=S[..., N:])
        S *= np.sqrt(w)[..., None, None]
        Qd = np.matmul(S, np.swapaxes(S, -1, -2))
        Qd[..., hb, hb] += w[..., None, None] * self.LL_h
        return F, gamma, Qd
