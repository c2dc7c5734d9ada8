"""Checks of computed covariances: symmetric and positive semidefinite beyond round-off.

Positive semidefiniteness is judged on the correlation-scaled covariance
D^-1/2 P D^-1/2 (states differ by many orders of magnitude; :func:`check_covariance`).
The Magnus path runs the same criterion as a Cholesky factorisation of P with its
diagonal raised by the factor 1 + tolerance (:func:`assert_psd`: congruent to
R + tolerance I, which is positive definite exactly when the smallest eigenvalue of R
exceeds -tolerance), at every output time for systems of up to
``PSD_FULL_CHECK_STATES`` (32) states and at every ``PSD_STRIDE``-th (4th) output time
and the last above that (:func:`check_outputs`): its recursion keeps P positive
semidefinite by construction, the check guards round-off, and one factorisation per
output would cost as much as the recursion itself.
"""
from __future__ import annotations

import numpy as np
from scipy.linalg.lapack import dpotrf

from ..errors import SolverError

PSD_TOLERANCE = 1e-8  # min eigenvalue of the correlation matrix allowed below zero
#: above this many states the PSD check runs on every PSD_STRIDE-th output time (and the
#: last): the Magnus recursion keeps P positive semidefinite by construction, the check
#: only guards round-off, and a Cholesky factorisation per output would cost as much
#: as the recursion
PSD_FULL_CHECK_STATES, PSD_STRIDE = 32, 4


class CovarianceError(SolverError):
    """The covariance lost symmetry or positive semidefiniteness beyond round-off."""


def _correlation(P: np.ndarray) -> np.ndarray:
    """D^-1/2 P D^-1/2 with an identity row for states of zero variance; raises on
    asymmetry or a negative variance."""
    scale = max(float(np.max(np.abs(P))), 1e-300)
    asym = np.max(np.abs(P - np.swapaxes(P, 1, 2))) / scale
    if asym > 1e-12:
        raise CovarianceError(f"covariance is not symmetric (relative asymmetry {asym:.2e})")
    d = np.diagonal(P, axis1=1, axis2=2)
    dmax = np.max(np.abs(d), axis=1, keepdims=True)
    if np.any(d < -1e-12 * np.maximum(dmax, 1e-300)):
        raise CovarianceError("covariance has a negative variance")
    keep = d > 1e-14 * np.maximum(dmax, 1e-300)
    s = np.where(keep, 1.0 / np.sqrt(np.where(keep, d, 1.0)), 0.0)
    R = P * s[:, :, None]
    R *= s[:, None, :]
    i = np.arange(P.shape[1])
    R[:, i, i] = np.where(keep, R[:, i, i], 1.0)
    return R


def check_covariance(P: np.ndarray, tolerance: float = PSD_TOLERANCE) -> float:
    """Check a stack of covariances (k, n, n) is symmetric and PSD; return the worst eigenvalue.

    PSD is judged on the correlation matrix D^-1/2 P D^-1/2 (states differ by many
    orders of magnitude); states with zero variance are replaced by an identity row.
    Raises CovarianceError.
    """
    R = _correlation(P)
    worst = float(np.min(np.linalg.eigvalsh(R)[:, 0])) if len(R) else 0.0
    if worst < -tolerance:
        raise CovarianceError(f"covariance is not positive semidefinite (min correlation eigenvalue {worst:.2e})")
    return min(worst, 0.0)


def assert_psd(P: np.ndarray, tolerance: float) -> None:
    """The criterion of :func:`check_covariance` for symmetrised P, without eigenvalues.

    R + tolerance I (R the correlation matrix) is positive definite exactly when
    min eig(R) > -tolerance; it is congruent, by the positive diagonal D^1/2, to P with
    its diagonal raised by the factor 1 + tolerance (rows of zero variance replaced by
    identity rows as in R). So one batched Cholesky factorisation of that matrix decides,
    without forming R; Cholesky's rounding is invariant under diagonal scaling.
    """
    if not len(P):
        return
    d = np.diagonal(P, axis1=1, axis2=2)
    dmax = np.maximum(np.max(np.abs(d), axis=1, keepdims=True), 1e-300)
    if np.any(d < -1e-12 * dmax):
        check_covariance(P)  # raises: negative variance
    keep = d > 1e-14 * dmax
    i = np.arange(P.shape[1])
    if keep.all():
        Q = P.copy()
        Q[:, i, i] *= 1.0 + tolerance
    else:
        Q = np.where(keep[:, :, None] & keep[:, None, :], P, 0.0)
        Q[:, i, i] = np.where(keep, d * (1.0 + tolerance), 1.0)
    if P.shape[1] <= 32:
        try:
            np.linalg.cholesky(Q)
            return
        except np.linalg.LinAlgError:
            pass
    else:
        # LAPACK on the Fortran-ordered transpose of each (symmetric) matrix, in place:
        # no copies, and cheaper than numpy's batched wrapper at these sizes
        if all(dpotrf(q.T, lower=1, clean=0, overwrite_a=1)[1] == 0 for q in Q):
            return
    check_covariance(P, tolerance)  # raises with the worst eigenvalue


def check_outputs(slots: slice, covs: np.ndarray, count: int, tolerance: float, symmetrize: bool = False) -> None:
    """PSD check of one chunk's outputs (B, c, n, n): all of them for small systems,
    else every PSD_STRIDE-th output time and the last (see PSD_FULL_CHECK_STATES);
    ``symmetrize``: the outputs are symmetric only to round-off (a failure is judged
    again on their mean with the transpose)."""
    n = covs.shape[-1]
    if n > PSD_FULL_CHECK_STATES:
        index = np.arange(slots.start, slots.stop)
        covs = covs[:, (index % PSD_STRIDE == 0) | (index == count - 1)]
    covs = covs.reshape(-1, n, n)
    if not symmetrize:
        assert_psd(covs, tolerance)
        return
    try:  # the factorisation reads one triangle: round-off asymmetry cannot change its verdict
        assert_psd(covs, tolerance)
    except CovarianceError:  # the verdict's message, on the mean with the transpose
        assert_psd(0.5 * (covs + np.swapaxes(covs, -1, -2)), tolerance)
