"""The tapered sum (methods.tapered_sum) against a different method: the first-order filter's
own exact frequency sum (methods.exact_lag: its kernel's periodic images removed in closed
form). The same model passed as a 'cascade' of one stage takes the tapered path; both must
give the same variances to their tolerance, for the smooth approach, the rough approach (the
arrival statistics of methods.arrival: joint Lyapunov, Chebyshev cross-covariances) and units
tracked on the beam."""
import dataclasses

import numpy as np
import pytest

from gwpaper.methods import tapered_sum
from gwpaper.methods.exact_lag import solve_exact_lag, solve_on_beam
from gwpaper.methods.responses import response_rowset
from gwpaper.model.case import load_case, output_times
from gwpaper.model.system import model_from_case
from gwpaper.roughness.models import RoughnessModel

TOLERANCE = 1e-5


def _tapered(model):
    """The same first-order filter, declared a one-stage cascade: the tapered path."""
    r = model.roughness
    return dataclasses.replace(model, roughness=RoughnessModel("cascade", r.q0_L3, r.A, r.b, r.c, name="one stage"))


def _relative(a, b):
    return float(np.nanmax(np.nanmax(np.abs(a - b), axis=0) / np.nanmax(np.abs(b), axis=0)))


@pytest.mark.parametrize("approach", ["smooth", "rough"])
def test_every_unit_tracked_agrees_with_the_first_orders_exact_sum(approach):
    case = load_case({"output_points": 101, "roughness": {"lag": "exact"}, "beam": {"modes": 4},
                      "approach": approach})
    model, tau = model_from_case(case), output_times(case)
    rows = response_rowset(model, tau).c
    ref = solve_exact_lag(model, tau, rows, approach, tolerance=TOLERANCE)
    new = solve_exact_lag(_tapered(model), tau, rows, approach, tolerance=TOLERANCE)
    assert _relative(new.variance, ref.variance) < 5 * TOLERANCE
    np.testing.assert_allclose(new.mean, ref.mean, rtol=0, atol=1e-12)


def test_units_tracked_on_the_beam_agree_with_the_first_orders_exact_sum():
    case = load_case({"output_points": 151, "roughness": {"lag": "exact"}, "beam": {"modes": 4}, "approach": "rough",
                      "vehicles": {"count": 4, "length": 1.5}, "solver": {"tracking": "on_beam"}})
    model, tau = model_from_case(case), output_times(case)
    _, ref = solve_on_beam(model, tau, tolerance=TOLERANCE)
    _, new = solve_on_beam(_tapered(model), tau, tolerance=TOLERANCE)
    assert _relative(new.variance, ref.variance) < 5 * TOLERANCE


def test_a_period_too_short_for_the_taper_is_wrong(monkeypatch):
    """The check can fail: at the first order's own period (1.05 windows) the tapered kernel's
    images overlap the window and the variances move by far more than the tolerance."""
    monkeypatch.setattr(tapered_sum, "PERIOD", 1.05)
    case = load_case({"output_points": 61, "roughness": {"lag": "exact"}, "beam": {"modes": 4}})
    model, tau = model_from_case(case), output_times(case)
    rows = response_rowset(model, tau).c
    ref = solve_exact_lag(model, tau, rows, "smooth", tolerance=TOLERANCE)
    new = solve_exact_lag(_tapered(model), tau, rows, "smooth", tolerance=TOLERANCE)
    assert _relative(new.variance, ref.variance) > 1e-3


def test_the_taper_is_one_on_the_window_and_smooth():
    t = np.linspace(-0.5, 1.5, 2001)
    s = tapered_sum._smooth_step(t)
    assert np.all(s[t <= 0] == 0.0) and np.all(s[t >= 1] == 1.0)
    assert np.all(np.diff(s) >= 0.0) and abs(tapered_sum._smooth_step(np.array([0.5]))[0] - 0.5) < 1e-15


@pytest.mark.parametrize("spectrum", ["fra:6", "iso:C", "german:low"])
def test_the_tapered_spectrum_of_a_band_limited_spectrum_is_its_integral(spectrum):
    """S~(omega) = (1/pi) int_0^reach R_h(u) T(u) cos(omega u) du on its trapezoid nodes against
    another rule: Gauss-Legendre with 4000 nodes (about four times as many) on the same integrand."""
    from scipy.special import roots_legendre

    model = model_from_case(load_case({"roughness": {"spectrum": spectrum, "span_m": 20.0, "lag": "exact"}}))
    T = tapered_sum.TaperedSpectrum(model, 3.0)
    omega = np.linspace(0.0, 200.0, 401)
    got = T(omega)
    x, g = roots_legendre(4000)
    u, w = 0.5 * T.reach * (x + 1.0), 0.5 * T.reach * g
    taper = 1.0 - tapered_sum._smooth_step((u - T.width) / (tapered_sum.TAPER * T.width))
    ref = np.cos(np.multiply.outer(omega, u)) @ (w * model.roughness.covariance(u) * taper) / np.pi
    assert np.max(np.abs(got - ref)) < 1e-10 * np.max(np.abs(ref))


# ------------------------------------------------------------------ an analytic spectrum's band rule
def _spectrum_model(spectrum, **case):
    return model_from_case(load_case({**case, "roughness": {"spectrum": spectrum, "span_m": 20.0, "lag": "exact"}}))


@pytest.mark.parametrize("spectrum", ["fra:6", "iso:C", "german:high"])
def test_the_band_rule_integrates_the_spectrum_against_every_kernel_of_the_window(spectrum):
    """int S_h cos(u omega) d omega over the band = R_h(u) / 2 for |u| <= W: the band rule against
    the roughness model's own covariance (composite 16-point Gauss-Legendre on 1/20-decade
    panels, roughness.models), at lags across the window; beyond it the rule is not held to it."""
    rough = _spectrum_model(spectrum).roughness
    width = 3.5
    omega, w, error = tapered_sum.band_rule(rough, width)
    assert error <= tapered_sum.BAND_TARGET
    u = np.linspace(0.0, width, 36)
    got = 2.0 * (np.cos(np.outer(u, omega)) @ (w * rough.spectrum(omega)))
    ref = rough.covariance(u)
    assert np.max(np.abs(got - ref)) < 10 * tapered_sum.BAND_TARGET * ref[0], np.max(np.abs(got - ref)) / ref[0]


def test_the_band_rule_needs_its_points():
    """A panel's points are the fewest that hold the kernel's error to the target: two fewer
    and the kernel at the window's edge is missed by over ten times it."""
    k = np.pi * tapered_sum.BAND_PANEL_CYCLES  # the widest panel's half-width times W
    n = tapered_sum._kernel_points(round(k, 6), tapered_sum.BAND_TARGET)
    assert tapered_sum.kernel_error(n, k) <= tapered_sum.BAND_TARGET
    assert tapered_sum.kernel_error(n - 2, k) > 10 * tapered_sum.BAND_TARGET


@pytest.mark.parametrize("spectrum, case, tracking", [
    ("fra:6", {"beam": {"modes": 4}, "vehicles": {"count": 2, "length": 0.5}, "f_v": 0.08}, "all"),
    ("german:low", {"vehicles": {"count": 8, "length": 0.5, "mu": 0.05, "eta": 0.025, "f_k1": 0.025,
                                 "f_k2": 0.10, "f_c": 0.005}, "f_v": 0.08}, "all"),
    ("iso:C", {"beam": {"modes": 3}, "vehicles": {"count": 2, "length": 0.5}, "f_v": 0.12}, "on_beam"),
])
def test_the_band_rule_equals_the_tapered_trapezoid(spectrum, case, tracking):
    """Units starting at rest on an analytic spectrum: the band rule (Gauss-Legendre on the band)
    against the tapered trapezoid, exact by Poisson's formula (the same spectrum declared not
    analytic takes that path), in fewer frequencies."""
    model = _spectrum_model(spectrum, **case)
    trapezoid = dataclasses.replace(model, roughness=dataclasses.replace(model.roughness, analytic=False))
    c = load_case({**case, "roughness": {"spectrum": spectrum, "span_m": 20.0, "lag": "exact"}})
    tau = output_times(c)[::4]
    if tracking == "all":
        rows = response_rowset(model, tau, "modal").c
        band = solve_exact_lag(model, tau, rows, "smooth", tolerance=1e-7)
        ref = solve_exact_lag(trapezoid, tau, rows, "smooth", tolerance=1e-7)
    else:
        band = solve_on_beam(model, tau, approach="smooth", tolerance=1e-7)[1]
        ref = solve_on_beam(trapezoid, tau, approach="smooth", tolerance=1e-7)[1]
    assert _relative(band.variance, ref.variance) < 1e-7
    assert band.error <= tapered_sum.BAND_TARGET and band.frequencies < ref.frequencies
