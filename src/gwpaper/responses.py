"""Responses, static values and dynamic amplification factors (paper Ch. 3.1, 3.3).

Every response is linear in the state, R = c(tau).X + d(tau), so
E[R] = c.m + d, VAR[R] = c P c^T and RMS = sqrt(E^2 + VAR).

Beam responses v(0.5L), M(0.5L), M(L), S(0.95L) are divided by the static response
of largest magnitude over the passage, computed with the same modes (the units'
weights at their positions), so a static peak is +1 and a hogging support moment
gives a positive DAF; variances scale by its square. The midspan acceleration is in g,
vehicle body accelerations in g, and contact forces per unit weight.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize_scalar

from .moments import Moments
from .system import BEAM_RESPONSES, Model

STATIC_GRID_POINTS = 20001


@dataclass
class ResponseMoments:
    mean: np.ndarray  # (..., k)
    variance: np.ndarray


def linear_moments(c: np.ndarray, d: np.ndarray, moments: Moments) -> ResponseMoments:
    """E and VAR of R = c.X + d. c: (k, size) or (k, J, size); d matching without size."""
    if c.ndim == 2:
        mean = np.einsum("ks,ks->k", c, moments.mean) + d
        var = np.einsum("ks,kst,kt->k", c, moments.covariance, c)
    else:
        mean = np.einsum("kjs,ks->jk", c, moments.mean) + d.T
        var = np.einsum("kjs,kst,kjt->jk", c, moments.covariance, c)
    return ResponseMoments(mean=mean, variance=np.maximum(var, 0.0))


def _static_row(model: Model, name: str) -> np.ndarray:
    c = model.beam_response_rows(np.zeros(1))[name][0][0]
    return c[model.block("y")]


def static_history(model: Model, name: str, tau) -> np.ndarray:
    """Static value (same modal truncation) of beam response ``name`` at tau."""
    return model.static_modal_coordinates(np.asarray(tau, dtype=float)) @ _static_row(model, name)


def static_peak(model: Model, name: str) -> float:
    """Static value of largest magnitude over the passage.

    A dense grid (every 1e-4 of tau over the passage) brackets the peak, then a bounded
    scalar search refines it to 1e-12 in tau.
    """
    end = model.units.d[-1] + model.beam.length
    tau = np.linspace(0.0, end, int(end * 1e4) + 1)
    c = _static_row(model, name)
    values = model.static_modal_coordinates(tau) @ c
    i = int(np.argmax(np.abs(values)))
    lo, hi = tau[max(i - 1, 0)], tau[min(i + 1, len(tau) - 1)]
    f = lambda t: model.static_modal_coordinates(np.array([t])) @ c
    res = minimize_scalar(lambda t: -abs(f(t)[0]), bounds=(lo, hi), method="bounded", options={"xatol": 1e-12})
    best = float(f(res.x)[0])
    return best if abs(best) >= abs(values[i]) else float(values[i])


def beam_responses(model: Model, moments: Moments, method: str = "modal") -> dict[str, dict[str, np.ndarray]]:
    """Per beam response: mean, variance, static (DAF units; g for a_mid), and the peak."""
    tau = moments.tau
    rows = model.beam_response_rows(tau)
    out = {}
    for name in BEAM_RESPONSES:
        if name not in rows:
            nan = np.full(tau.shape, np.nan)
            out[name] = {"mean": nan, "variance": nan, "static": nan, "peak": np.nan}
            continue
        c, d = rows[name]
        rm = linear_moments(c, d, moments)
        if name == "a_mid":
            out[name] = {"mean": rm.mean, "variance": rm.variance, "static": np.full(tau.shape, np.nan), "peak": np.nan}
            continue
        peak = static_peak(model, name)
        out[name] = {
            "mean": rm.mean / peak,
            "variance": rm.variance / peak**2,
            "static": static_history(model, name, tau) / peak,
            "peak": peak,
        }
    return out


def vehicle_responses(model: Model, moments: Moments) -> dict[str, ResponseMoments]:
    """Body acceleration / g and contact force / unit weight, shape (N, k)."""
    rows = model.vehicle_response_rows(moments.tau)
    return {name: linear_moments(c, d, moments) for name, (c, d) in rows.items()}
