"""The pseudo-excitation recursion: harmonic profiles as the columns of one recursion.

For each column (a frequency omega, a shift x0 and an amplitude a), unit j's contact
meets the deterministic profile a e^{i omega (x - x0)}, i.e. h_j(tau) =
a e^{i omega (tau - d_j - x0)}, and the time-varying system is solved for the complex
pseudo-state x(tau) (:mod:`gwpaper.methods.exact_lag` turns the columns into variances).
The filter states are the harmonics themselves, so only x = [z, u, z', u', y, y'] is
propagated, on the moment solver's own step table
(:class:`gwpaper.methods.propagators.Propagators`: the same F and gamma, so the mean,
which rides along, is the lag model's to round-off). Per step, on the demodulated
Y = x e^{-i omega tau} in the table's balanced coordinates,

    Y <- (F_xx Y + F_xh Y_h + h (w0 F_xh B W + w1 (H B)_x W)) e^{-i omega h}:

a matrix product, no exponential. The input increment is the Filon-Simpson rule
int_0^h g(s) e^{i omega s} ds ~ h (w0 g(0) + w1 g(h/2) + w2 g(h)) for
g(s) = Phi(t1, t0 + s) B (the step's Simpson nodes F B, H B, B; B has no x rows, so
w2 drops out): exact in the oscillation for any omega h, with the error of the
quadratic interpolation of g, which grows like (omega_max h)^3 on the fastest beam
mode (midspan acceleration, 6 modes, f_v = 0.02: about 1e-4 (omega_max h)^3 of its peak
variance); so the step keeps omega_max h below ``MAX_OMEGA_H`` = 1 for the default
tolerance 1e-4, and below (tolerance / 1e-4)^(1/3), at most ``MAX_OMEGA_H_LOOSE``, for a
looser one (:func:`step_limit`).

Which units are tracked. ``all``: every unit from tau = 0 to the end (one segment; the
paper's cases). ``on_beam``: each unit only while it is on the beam, from its arrival to
its exit (a long train: the cost then grows with the units on the beam, not with the
train's length). The time axis is cut into segments at every arrival and exit; each
segment has its own model (the units on the beam) and step table, and at a segment's
start the state is carried over (beam modes and the units that stay), entering units
get their arrival state (``arrive``) and leaving units are dropped.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..model.system import Model
from .magnus import event_times, fine_grid, frame
from .progress import advance
from .propagators import Propagators, magnus_order

#: largest omega_max h of a pseudo-excitation step (Filon-Simpson input quadrature) at
#: the default tolerance 1e-4, and for any looser one
MAX_OMEGA_H, MAX_OMEGA_H_LOOSE = 1.0, 2.5
#: floats of packed step values kept between passes (200 MB)
PACKED_CACHE_FLOATS = 25_000_000
TRACKING = ("all", "on_beam")
_SERIES_TERMS = 24


def filon_weights(theta) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """w0, w1, w2 with int_0^1 g(s) e^{i theta s} ds = w0 g(0) + w1 g(1/2) + w2 g(1), g quadratic.

    The moments mu_k = int_0^1 s^k e^{i theta s} ds by their recurrence, or by the power
    series below |theta| = 1, where the recurrence loses digits; theta may be complex.
    """
    t = np.asarray(theta, dtype=complex)
    small = np.abs(t) < 1.0
    it = 1j * np.where(small, 1.0, t)
    e = np.exp(it)
    mu0 = (e - 1.0) / it
    mu1 = (e - mu0) / it
    mu2 = (e - 2.0 * mu1) / it
    if np.any(small):
        # mu_m = sum_k c_k z^k, z = i theta, c_k = 1 / (k! (k + m + 1)): Horner's rule
        z = 1j * t[small]
        for m, mu in enumerate((mu0, mu1, mu2)):
            c = [1.0 / (math.factorial(k) * (k + m + 1)) for k in range(_SERIES_TERMS)]
            acc = np.full(z.shape, c[-1], dtype=complex)
            for ck in reversed(c[:-1]):
                acc = acc * z + ck
            mu[small] = acc
    return 2.0 * mu2 - 3.0 * mu1 + mu0, 4.0 * (mu1 - mu2), 2.0 * mu2 - mu1


def filter_harmonics(model: Model, omega) -> tuple[np.ndarray, np.ndarray]:
    """(ghat (n_f, K), 1/H(i omega) (K,)): the filter's state g = ghat e^{i omega x} whose profile
    h = c . g is e^{i omega x}, driven by W = e^{i omega x} / H(i omega) (first order: ghat = 1,
    1/H = 1 + i omega dc_L). omega may be complex (profiles e^{-x/dc})."""
    f = model.filter
    omega = np.asarray(omega, dtype=complex)
    if f.kind == "first_order":  # closed form, also at the pole omega = i/dc (the image columns: W = 0)
        return np.ones((1, len(omega)), complex), 1.0 + 1j * omega * model.dc_L
    M = 1j * omega[:, None, None] * np.eye(f.states) - f.A
    g = np.linalg.solve(M, np.broadcast_to(f.b, omega.shape + (f.states,))[..., None])[..., 0]  # (K, n_f)
    H = g @ f.c
    return (g / H[:, None]).T, 1.0 / H


def stages(ghat: np.ndarray, per_unit: np.ndarray) -> np.ndarray:
    """Stage-major filter states (n_f N, K) from stage factors (n_f, K) and unit factors (N, K)."""
    n_f, K = ghat.shape[0], per_unit.shape[-1]
    return (ghat[:, None, :] * per_unit[None, :, :]).reshape(n_f * per_unit.shape[0], K)


def step_limit(model: Model, max_step: float, tolerance: float = 1e-4) -> float:
    """The step of the pseudo-excitation recursion: max_step, and omega_max h below
    MAX_OMEGA_H (tolerance / 1e-4)^(1/3), at most MAX_OMEGA_H_LOOSE (module docstring)."""
    limit = min(MAX_OMEGA_H_LOOSE, MAX_OMEGA_H * max(tolerance / 1e-4, 1.0) ** (1.0 / 3.0))
    return min(max_step, limit / float(np.max(model.omega)))


def sub_model(model: Model, units: np.ndarray) -> Model:
    """The model with only the units ``units`` (their offsets and parameters kept)."""
    return model.with_units(model.units.pick(units))


@dataclass(frozen=True)
class _Drive:
    """The columns of one run: each unit's phase e^{-i omega (d_j + shift)} amplitude (N, K),
    the filter's state harmonic ghat (n_f, K) and drive W = phase / H(i omega) (N, K)
    (:func:`filter_harmonics`), and the Filon weights and demodulation of every step length."""

    omega: np.ndarray
    phase: np.ndarray
    ghat: np.ndarray
    drive: np.ndarray
    weights: dict

    @property
    def K(self) -> int:
        return len(self.omega)

    @classmethod
    def of(cls, model: Model, grid: np.ndarray, omega, shift, amplitude) -> "_Drive":
        omega = np.asarray(omega, dtype=complex)
        shift = np.broadcast_to(np.asarray(shift, dtype=float), omega.shape)
        amplitude = np.broadcast_to(np.asarray(amplitude, dtype=float), omega.shape)
        phase = amplitude * np.exp(-1j * (model.units.d[:, None] + shift[None, :]) * omega)  # (N, K)
        ghat, inverse = filter_harmonics(model, omega)
        # the Filon weights and demodulation of every step length of the grid, in one call
        lengths = np.diff(grid)
        keys_all = np.round(lengths * 1e13).astype(np.int64)
        uniq, first_of = np.unique(keys_all, return_index=True)
        hh = lengths[first_of][:, None]
        w0, w1, _ = filon_weights(omega[None, :] * hh)
        weights = {int(key): (hh[i] * w0[i], hh[i] * w1[i], np.exp(-1j * omega * hh[i])) for i, key in enumerate(uniq)}
        return cls(omega, phase, ghat, inverse[None, :] * phase, weights)


@dataclass
class Segment:
    """A stretch of time with a fixed set of tracked units."""

    model: Model  # the tracked units (global offsets) on the beam
    units: np.ndarray  # their indices in the whole vehicle
    i0: int  # grid nodes of the segment's start and end
    i1: int
    table: Propagators
    d: np.ndarray  # the table's balancing
    packed: np.ndarray | None  # its step values, kept when they fit
    key: tuple | None = None  # its geometry relative to its start (equal keys: equal tables and rows)


def _segments(model: Model, grid: np.ndarray, tracking: str, order: int | None = None) -> list[Segment]:
    d = model.units.d
    order = order or magnus_order(model, float(np.max(np.diff(grid))))  # one order for every segment
    if tracking == "all":
        cuts = [0.0, grid[-1]]
        active = lambda a, b: np.arange(model.N)
    else:
        arrive, leave = d, d + model.beam.length
        inside = np.concatenate([arrive, leave])
        cuts = np.unique(np.concatenate([[0.0, grid[-1]], inside[(inside > 0.0) & (inside < grid[-1])]]))
        active = lambda a, b: np.flatnonzero((arrive <= a + 1e-12) & (leave >= b - 1e-12))
    out = []
    seen: dict[tuple, tuple] = {}  # a segment's geometry relative to its start -> its table
    u = model.units
    kind = np.round(np.stack([u.mu, u.eta, u.f_k1, u.f_k2, u.f_c, u.f_c2, u.eta_c], axis=1), 12)
    for a, b in zip(cuts[:-1], cuts[1:]):
        i0, i1 = int(np.searchsorted(grid, a - 1e-12)), int(np.searchsorted(grid, b - 1e-12))
        if i1 <= i0:
            continue
        units = active(a, b)
        sub = model if tracking == "all" else sub_model(model, units)
        # a train's segments repeat with its coaches: the same units at the same places on the
        # beam over the same steps (relative to the segment's start) have the same table (not so
        # under a changing speed, whose rates depend on the place)
        key = None if model.acceleration else (
            tuple(map(tuple, kind[units])), tuple(np.round(u.d[units] - grid[i0], 9)),
            tuple(np.round(grid[i0:i1 + 1] - grid[i0], 9)))
        if key is None or key not in seen:
            table = Propagators([frame(sub)], grid[i0:i1 + 1], event_times(sub), order=order)
            M = table.layout["HB"].stop
            packed = table.packed(0, i1 - i0)[0] if (i1 - i0) * M <= PACKED_CACHE_FLOATS else None
            if key is not None:
                seen[key] = (table, packed)
        else:
            table, packed = seen[key]
        out.append(Segment(sub, units, i0, i1, table, table.d[0], packed, key))
    return out


class PseudoExcitation:
    """The pseudo-states of one vehicle on the beam, harmonic profiles as columns."""

    def __init__(self, model: Model, tau_out: np.ndarray, max_step: float, tracking: str = "all",
                 tolerance: float = 1e-4, step: float | None = None, order: int | None = None):
        """``step``, ``order``: the grid's step limit and the Magnus order, if not
        :func:`step_limit` and the order for the grid's longest step (the accuracy check
        runs the same order on twice the step, :mod:`gwpaper.methods.accuracy`)."""
        if tracking not in TRACKING:
            raise ValueError(f"tracking {tracking!r}; allowed {TRACKING}")
        self.model = model
        self.tau = np.asarray(tau_out, dtype=float)
        self.tracking = tracking
        d = model.units.d
        events = np.unique(np.concatenate([event_times(model), d, d + model.beam.length]))
        self.grid, out_index = fine_grid(self.tau, events,
                                         step_limit(model, max_step, tolerance) if step is None else step)
        self.is_out = np.zeros(len(self.grid), dtype=bool)
        self.is_out[out_index] = True
        self.slot = np.cumsum(self.is_out) - 1
        self.segments = _segments(model, self.grid, tracking, order)
        self.passes = 0
        self._rows: dict[int, np.ndarray] = {}

    def run(self, omega, rows_for, consume, shift=0.0, amplitude=1.0, arrive=None, mean: bool = False,
            chunk: int = 32) -> None:
        """Solve the columns ``omega`` (profiles amplitude e^{i omega (x - shift)}, per column).

        ``rows_for(segment, ks)`` gives the response rows (c, R, size of the segment's model)
        at the outputs ks (asked once per segment: rows must not change between runs);
        ``consume(segment, ks, rows, A, F, E)`` receives, output chunk by output chunk, those
        rows, the demodulated responses of the states A = c_x Y and of the feedthrough
        F = c_h Y_h, both (c, R, K), and with ``mean`` also E = c_x m (c, R), the rows on the
        mean (offsets d not included; else E = None). ``arrive(segment, units, phase, omega)``
        gives the pseudo-states (z, u, z', u' blocks, (4 n, K)) of units as they start being
        tracked (default: at rest). Every unit starts being tracked in static equilibrium
        (the mean). ``chunk``: steps (and outputs) handled together; 32 keeps the chunk's
        arrays small enough that the allocator reuses them (128 cost a quarter more on the
        paper's eight units, most of it page faults: benchmarks/bench_roughness.py).
        """
        drive = _Drive.of(self.model, self.grid, omega, shift, amplitude)
        prev = None  # the unbalanced state of the previous segment: (units, x blocks, m blocks)
        for si, seg in enumerate(self.segments):
            X, m = self._enter(seg, prev, arrive, drive)
            last = si == len(self.segments) - 1
            x, mu = self._march(si, seg, X, m, last, rows_for, consume, drive, mean, chunk)
            blocks = lambda v: ([v[seg.model.block(b)] for b in ("z", "u", "zd", "ud")],
                                (v[seg.model.block("y")], v[seg.model.block("yd")]))
            prev = (seg.units, blocks(x), blocks(mu))
        self.passes += 1

    def _enter(self, seg, prev, arrive, drive) -> tuple[np.ndarray, np.ndarray]:
        """The pseudo-state (nx, K) and the mean (nx,) at a segment's start: the beam modes and
        the units that stay carried over, arriving units at their arrival state and in static
        equilibrium."""
        sub = seg.model
        nx = sub.block("h").start
        X = np.zeros((nx, drive.K), complex)
        m = np.zeros(nx)
        static_z, static_u = self.model.units.static_equilibrium(self.model.f_g)
        stay = np.zeros(len(seg.units), dtype=bool)
        if prev is not None:
            units, (xv, xb), (mv, mb) = prev
            X[sub.block("y")], X[sub.block("yd")] = xb
            m[sub.block("y")], m[sub.block("yd")] = mb
            stay = np.isin(seg.units, units)
            if np.any(stay):
                where = np.searchsorted(units, seg.units[stay])
                for b, name in enumerate(("z", "u", "zd", "ud")):
                    X[sub.block(name).start + np.flatnonzero(stay)] = xv[b][where]
                    m[sub.block(name).start + np.flatnonzero(stay)] = mv[b][where]
        new = np.flatnonzero(~stay)
        if len(new):
            if arrive is not None:
                init = arrive(seg, seg.units[new], drive.phase[seg.units[new]], drive.omega)  # (4 len(new), K)
                for b, name in enumerate(("z", "u", "zd", "ud")):
                    X[sub.block(name).start + new] = init[b * len(new):(b + 1) * len(new)]
            m[sub.block("z").start + new] = static_z[seg.units[new]]
            m[sub.block("u").start + new] = static_u[seg.units[new]]
        return X, m

    def _march(self, si, seg, X, m, last, rows_for, consume, drive, record, chunk):
        """Step one segment's pseudo-states (and the mean) over its grid, handing every output
        to ``consume``; returns the unbalanced state and mean at its end."""
        sub = seg.model
        n, N = sub.size, sub.N
        hb, d = sub.block("h"), seg.d
        nx = hb.start
        lay = seg.table.layout
        phase, W = drive.phase[seg.units], drive.drive[seg.units]
        Y = np.ascontiguousarray(X / d[:nx, None])
        Yr = Y.view(np.float64)  # (nx, 2K), real and imaginary parts interleaved
        T = np.empty_like(Yr)
        m = m / d[:nx]
        harm = stages(drive.ghat, phase)  # the filter states' harmonics, (n_f N, K), stage-major
        Yh = harm / d[hb, None]
        BW = stages(sub.filter.b[:, None], W) / d[hb, None]  # D^-1 B W on the filter rows
        # the segment's outputs and their rows, once
        nodes = np.arange(seg.i0 + (0 if self.is_out[seg.i0] else 1), seg.i1 + (1 if last else 0))
        nodes = nodes[self.is_out[nodes]]
        first_k = int(self.slot[nodes[0]]) if len(nodes) else 0
        if si not in self._rows:  # the rows do not depend on the columns: once per segment
            self._rows[si] = rows_for(seg, self.slot[nodes]) if len(nodes) else None
        seg_rows = self._rows[si]
        if self.is_out[seg.i0]:  # an output at a segment's start: after the carry-over
            self._emit(seg, [first_k], Yr[None], m[None] if record else None, seg_rows[:1], consume, harm)
        cache: dict[int, tuple] = {}
        buf = np.empty((chunk, nx, 2 * drive.K))
        mbuf = np.empty((chunk, nx))
        U = np.empty((chunk, nx, 2 * drive.K))  # the chunk's inputs, allocated once
        for s0 in range(seg.i0, seg.i1, chunk):
            s1 = min(s0 + chunk, seg.i1)
            c = s1 - s0
            V = (seg.packed[s0 - seg.i0:s1 - seg.i0] if seg.packed is not None
                 else seg.table.packed(s0 - seg.i0, s1 - seg.i0)[0])
            F = V[:, lay["F"]].reshape(c, n, n)
            Fxx = np.ascontiguousarray(F[:, :nx, :nx])
            HBx = V[:, lay["HB"]].reshape(c, n, N)[:, :nx]
            keys = np.round((self.grid[s0 + 1:s1 + 1] - self.grid[s0:s1]) * 1e13).astype(np.int64)
            for key in np.unique(keys):
                sel = np.flatnonzero(keys == key)
                if key not in cache:
                    w0, w1, rot = drive.weights[key]
                    cache[key] = (np.ascontiguousarray((Yh + w0 * BW).view(np.float64)),
                                  np.ascontiguousarray((w1 * W).view(np.float64)), rot)
                u0, u1, _ = cache[key]
                U[sel] = F[sel][:, :nx, hb] @ u0  # F_xh (Y_h + h w0 B W), node 0
                U[sel] += HBx[sel] @ u1  # (H B)_x, the midpoint; B has no x rows
            gamma = (V[:, lay["gamma"]] * seg.table.gamma_scale[0])[:, :nx] if record else None
            outs = []
            for j in range(c):
                np.matmul(Fxx[j], Yr, out=T)
                T += U[j]
                np.multiply(T.view(complex), cache[keys[j]][2], out=Y)
                if record:
                    m = Fxx[j] @ m + gamma[j]
                node = s0 + j + 1
                # an output at a segment's end belongs to the next segment (its start)
                if self.is_out[node] and (last or node < seg.i1):
                    buf[len(outs)] = Yr
                    if record:
                        mbuf[len(outs)] = m
                    outs.append(int(self.slot[node]))
            if outs:
                self._emit(seg, outs, buf[:len(outs)], mbuf[:len(outs)] if record else None,
                           seg_rows[outs[0] - first_k:outs[-1] - first_k + 1], consume, harm)
            advance(c)
        return Y * d[:nx, None], m * d[:nx]

    @staticmethod
    def _emit(seg, ks, Ybuf, mbuf, rows, consume, harm):
        ks = np.asarray(ks)  # rows: (c, R, size of the segment's model) at these outputs
        hb = seg.model.block("h")
        nx = hb.start
        rows_x = rows[..., :nx] * seg.d[:nx]  # c x = (c D) xhat
        A = np.matmul(rows_x, Ybuf).view(complex)
        E = None if mbuf is None else np.matmul(rows_x, mbuf[:, :, None])[..., 0]
        consume(seg, ks, rows, A, rows[..., hb] @ harm, E)
