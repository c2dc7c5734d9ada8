"""Shaping filters (paper eqs 2.1-2.17) and the domain scalings (eqs 2.18-2.34).

Every expected value is independent of the code under test: numerical integration or
Fourier transforms of the PSD (scipy.integrate.quad), the filter ODE solved
algebraically, a simulation of the ODE, or arithmetic done by hand here.
"""
import math

import numpy as np
import pytest
from scipy import integrate, signal

from gwpaper.roughness import domains, filters

S0 = 8e-5  # m^3, the paper's value (Ch. 2.3.1)


# --- transfer functions ------------------------------------------------------------

def test_transfer_functions_solve_the_filter_odes():
    """Substituting h = H e^{i r x} into eqs 2.1 and 2.6 gives (1 + i u) H = 1 and
    (1 - u^2 + 2 i xi u) H = 1 with u = r/r_f; the derivative output is (i u) H."""
    r_f, xi = 0.03, 0.2
    r = np.linspace(-0.3, 0.3, 61)
    u = r / r_f
    H1 = filters.transfer_first_order(r, r_f)
    np.testing.assert_allclose((1 + 1j * u) * H1, 1.0, atol=1e-14)
    np.testing.assert_allclose(filters.transfer_first_order_derivative(r, r_f), 1j * u * H1, atol=1e-14)
    H2 = filters.transfer_second_order(r, r_f, xi)
    np.testing.assert_allclose((1 - u**2 + 2j * xi * u) * H2, 1.0, atol=1e-13)
    # |H|^2 of eqs 2.3, 2.5, 2.8 are the moduli of those complex H
    np.testing.assert_allclose(filters.abs2_first_order(r, r_f), np.abs(H1) ** 2, rtol=1e-13)
    np.testing.assert_allclose(filters.abs2_first_order_derivative(r, r_f), np.abs(1j * u * H1) ** 2, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(filters.abs2_second_order(r, r_f, xi), np.abs(H2) ** 2, rtol=1e-12)


def test_abs2_values_the_paper_quotes():
    # Ch. 2.2: "r_f is the wavenumber at which |H|^2 = 0.5"; at r/r_f = 1, |H|^2 = 1/(2 xi)^2
    assert filters.abs2_first_order(0.02, 0.02) == pytest.approx(0.5, rel=1e-15)
    assert filters.abs2_first_order_derivative(0.02, 0.02) == pytest.approx(0.5, rel=1e-15)
    assert filters.abs2_second_order(0.02, 0.02, 0.1) == pytest.approx(25.0, rel=1e-13)


@pytest.mark.parametrize("xi", [0.1, 0.3, 0.6, 0.8, 1.2])
def test_second_order_peak_moves_to_low_wavenumber(xi):
    """Fig. 2.3 text: for large xi_f the peak shifts from r/r_f = 1 to lower r. The maximum
    of 1/((1-u^2)^2 + 4 xi^2 u^2) is at u^2 = 1 - 2 xi^2 (calculus), or u = 0 if xi^2 >= 1/2."""
    u = np.linspace(0.0, 2.0, 200001)
    u_peak = u[np.argmax(filters.abs2_second_order(u, 1.0, xi))]
    expected = math.sqrt(1 - 2 * xi**2) if xi**2 < 0.5 else 0.0
    assert u_peak == pytest.approx(expected, abs=2e-5)


# --- variances (eqs 2.10-2.12) ---------------------------------------------------

def _quad_line(f):
    return integrate.quad(f, -np.inf, np.inf, limit=400, epsabs=0, epsrel=1e-11)[0]


@pytest.mark.parametrize("r_f", [0.02, 0.03, 0.04])
def test_first_order_variance_by_integration(r_f):
    var = _quad_line(lambda r: S0 * filters.abs2_first_order(r, r_f))  # eq 2.10
    closed = filters.filter_variances(1, S0, r_f)
    assert closed[0] == pytest.approx(var, rel=1e-9)
    # eq 2.16: q0/(2 Delta_c) with q0 = 2 pi S0 (eq 2.15), Delta_c = 1/r_f
    assert filters.first_order_variance(2 * math.pi * S0, 1 / r_f) == pytest.approx(var, rel=1e-9)
    assert math.isinf(closed[1]) and math.isinf(closed[2])


@pytest.mark.parametrize("xi", [0.05, 0.3, 1.0])
def test_second_order_variances_by_integration(xi):
    r_f = 0.05
    var_h = _quad_line(lambda r: S0 * filters.abs2_second_order(r, r_f, xi))                # eq 2.10
    var_dh = _quad_line(lambda r: r**2 * S0 * filters.abs2_second_order(r, r_f, xi))       # eq 2.11
    closed = filters.filter_variances(2, S0, r_f, xi)
    assert closed[0] == pytest.approx(var_h, rel=1e-7)
    assert closed[1] == pytest.approx(var_dh, rel=1e-7)
    assert math.isinf(closed[2])


def _partial(f, R, r_f):
    """2 int_0^R f, split at 10 r_f so quad resolves the peak and the tail."""
    return 2 * (integrate.quad(f, 0, 10 * r_f, limit=400)[0] + integrate.quad(f, 10 * r_f, R, limit=400)[0])


def test_nonexistent_derivatives_have_divergent_integrals():
    """h' of eq 2.1 and h'' of eq 2.6 do not exist: the truncated integrals of eqs 2.11/2.12
    grow linearly with the cut-off R (integrand tends to a constant); the finite one converges."""
    r_f, xi = 0.03, 0.3
    f1 = lambda r: r**2 * S0 * filters.abs2_first_order(r, r_f)           # eq 2.11, first order
    f2 = lambda r: r**4 * S0 * filters.abs2_second_order(r, r_f, xi)      # eq 2.12, second order
    g = lambda r: r**2 * S0 * filters.abs2_second_order(r, r_f, xi)       # eq 2.11, second order
    for f in (f1, f2):  # equal increments per unit of R: I(4R) - I(2R) = 2 (I(2R) - I(R))
        a, b, c = (_partial(f, m * 1e3 * r_f, r_f) for m in (1, 2, 4))
        assert (c - b) / (b - a) == pytest.approx(2.0, rel=1e-4)
    a, b = _partial(g, 1e3 * r_f, r_f), _partial(g, 2e3 * r_f, r_f)
    assert b / a == pytest.approx(1.0, abs=2e-3)


# --- autocovariance and autocorrelation (eqs 2.14-2.17) -------------------------------

@pytest.mark.parametrize("Delta_c", [25.0, 50.0])
def test_autocovariance_is_fourier_transform_of_psd(Delta_c):
    """R(lag) = int S0/(1+(k Delta_c)^2) e^{i k lag} dk (k rad/m) must equal eq 2.14."""
    q0 = 2 * math.pi * S0
    for lag in (0.0, 10.0, 37.0, 120.0):
        if lag == 0.0:
            R = _quad_line(lambda k: S0 / (1 + (k * Delta_c) ** 2))
        else:
            R = 2 * integrate.quad(lambda k: S0 / (1 + (k * Delta_c) ** 2), 0, np.inf, weight="cos", wvar=lag)[0]
        assert filters.first_order_autocovariance(lag, q0, Delta_c) == pytest.approx(R, rel=1e-7)
        assert filters.first_order_autocorrelation(lag, Delta_c) == pytest.approx(R / (math.pi * S0 / Delta_c), rel=1e-7)
    # Delta_c is the lag where rho = e^-1 (Ch. 2.3.1)
    assert filters.first_order_autocorrelation(-Delta_c, Delta_c) == pytest.approx(math.exp(-1), rel=1e-15)


def test_strength_intensity_and_simulated_ode():
    """Euler-Maruyama of Delta_c dh = -h dx + dB, E[dB^2] = q0 dx (no closed form used):
    variance -> q0/(2 Delta_c) (eq 2.16) and correlation e^-1 at lag Delta_c (eq 2.17);
    its Welch PSD in cycles/m is q0/(1+(2 pi r Delta_c)^2), not S0/(1+(r Delta_c)^2)."""
    q0 = filters.strength_from_intensity(S0)
    assert q0 == pytest.approx(5.026548245743669e-4, rel=1e-15)  # 2 pi 8e-5 by hand
    assert filters.intensity_from_strength(q0) == pytest.approx(S0, rel=1e-15)
    Delta_c, dx, n = 50.0, 0.5, 2_000_000
    rng = np.random.default_rng(1)
    dB = rng.normal(0.0, math.sqrt(q0 * dx), n)
    h = signal.lfilter([1.0 / Delta_c], [1.0, -(1.0 - dx / Delta_c)], dB)[5000:]
    assert np.var(h) == pytest.approx(filters.first_order_variance(q0, Delta_c), rel=0.05)
    lagn = int(Delta_c / dx)
    rho = np.mean(h[:-lagn] * h[lagn:]) / np.var(h)
    assert rho == pytest.approx(math.exp(-1), abs=0.03)
    f, P = signal.welch(h, fs=1 / dx, nperseg=8192)
    sel = (f > 0.003) & (f < 0.2)
    ratio = (P[sel] / 2) / domains.cyclic_psd_of_ode(f[sel], q0, Delta_c)
    assert np.median(ratio) == pytest.approx(1.0, abs=0.1)
    naive = (P[sel] / 2) / filters.first_order_psd(f[sel], S0, 1 / Delta_c)
    assert abs(math.log10(np.median(naive))) > 0.5  # the 2 pi trap: off by more than 3x


# --- domains (eqs 2.13-2.34) --------------------------------------------------------

def test_scalings_by_hand():
    q0 = 2 * math.pi * 8e-5                       # 5.0265e-4 m^3
    V, L, Dc = 20.0, 30.0, 50.0
    assert domains.strength(8e-5) == pytest.approx(q0, rel=1e-15)
    assert domains.intensity(q0) == pytest.approx(8e-5, rel=1e-15)
    assert domains.temporal_intensity(8e-5, V) == pytest.approx(4e-6, rel=1e-15)           # 8e-5/20
    assert domains.temporal_strength(q0, V) == pytest.approx(2.5132741e-5, rel=1e-7)       # q0/20
    assert domains.correlation_time(Dc, V) == pytest.approx(2.5, rel=1e-15)                # 50/20 s
    assert domains.nondim_temporal_strength(q0, V, L) == pytest.approx(2.7925268e-8, rel=1e-7)  # q0/(20*900)
    assert domains.nondim_temporal_intensity(8e-5, V, L) == pytest.approx(4.4444444e-9, rel=1e-7)
    assert domains.nondim_strength(q0, L) == pytest.approx(1.8616845e-8, rel=1e-7)         # q0/27000
    assert domains.nondim_intensity(8e-5, L) == pytest.approx(2.962963e-9, rel=1e-6)       # paper: "3e-9"
    assert domains.nondim_correlation_time(Dc, L) == pytest.approx(5 / 3, rel=1e-15)
    assert domains.nondim_time(1.5, V, L) == pytest.approx(1.0, rel=1e-15)                 # 20*1.5/30
    # Ch. 2.3.4: r_f = 0.02, 0.03, 0.04 at L = 30 m give Delta_c/L = 1.67, 1.11, 0.83
    # (the paper prints 1.7, 1.0, 0.8; its 1.0 is 1/(0.03*30) = 1.11 rounded down).
    got = [domains.nondim_correlation_time(1 / rf, 30.0) for rf in (0.02, 0.03, 0.04)]
    np.testing.assert_allclose(got, [1.6666667, 1.1111111, 0.8333333], rtol=1e-7)


@pytest.mark.parametrize("V", [10.0, 40.0, 80.0])
def test_variance_preserved_across_domains(V):
    """Integrate each domain's PSD numerically: temporal = spatial (eq 2.20),
    nondimensional = spatial / L^2 (eqs 2.25, 2.32), each equal to the paper's closed form."""
    L = 30.0
    p = domains.FirstOrderRoughness(S0, 50.0)
    v_sp = _quad_line(p.spatial_psd)
    v_t = _quad_line(lambda w: p.temporal_psd(w, V))
    v_nt = _quad_line(lambda w: p.nondim_temporal_psd(w, V, L))
    v_n = _quad_line(lambda w: p.nondim_psd(w, L))
    assert v_sp == pytest.approx(math.pi * S0 / 50.0, rel=1e-9)
    assert v_t == pytest.approx(v_sp, rel=1e-9)
    assert v_nt == pytest.approx(v_sp / L**2, rel=1e-9)
    assert v_n == pytest.approx(v_sp / L**2, rel=1e-9)
    assert p.spatial_variance() == pytest.approx(v_sp, rel=1e-9)
    assert p.temporal_variance(V) == pytest.approx(v_t, rel=1e-9)
    assert p.nondim_temporal_variance(V, L) == pytest.approx(v_nt, rel=1e-9)
    assert p.nondim_variance(L) == pytest.approx(v_n, rel=1e-9)


def test_lags_map_between_domains():
    """Spatial lag Delta = V tau_d = L tau; the covariances agree after dividing by L^2."""
    V, L = 40.0, 30.0
    p = domains.FirstOrderRoughness(S0, 50.0)
    tau = np.array([0.0, 0.4, 1.3, 3.0])
    tau_d = tau * L / V
    spatial = p.spatial_autocovariance(tau * L)
    np.testing.assert_allclose(p.temporal_autocovariance(tau_d, V), spatial, rtol=1e-13)
    np.testing.assert_allclose(p.nondim_temporal_autocovariance(tau_d, V, L), spatial / L**2, rtol=1e-13)
    np.testing.assert_allclose(p.nondim_autocovariance(tau, L), spatial / L**2, rtol=1e-13)
    np.testing.assert_allclose(p.nondim_autocorrelation(tau, L), np.exp(-tau * L / 50.0), rtol=1e-13)
    np.testing.assert_allclose(p.temporal_autocorrelation(tau_d, V), np.exp(-tau_d * V / 50.0), rtol=1e-13)
    assert p.solver_parameters(L) == pytest.approx({"q0_L3": 2 * math.pi * S0 / 27000, "dc_L": 50 / 30})


def test_cyclic_fit_to_ode_parameters():
    """A cycles/m PSD S0/(1+(r dc)^2) is the ODE with q0 = S0, Delta_c = dc/(2 pi):
    its autocovariance (numerical cosine transform in cycles/m) is q0/(2 Delta_c) e^{-|lag|/Delta_c}."""
    S0c, dc = 3e-4, 60.0
    q0, Dc = domains.ode_parameters_from_cyclic_fit(S0c, dc)
    assert (q0, Dc) == pytest.approx((3e-4, 60.0 / (2 * math.pi)))
    for lag in (0.0, 5.0, 20.0):
        if lag == 0.0:
            R = _quad_line(lambda r: S0c / (1 + (r * dc) ** 2))
        else:
            R = 2 * integrate.quad(lambda r: S0c / (1 + (r * dc) ** 2), 0, np.inf, weight="cos", wvar=2 * math.pi * lag)[0]
        assert filters.first_order_autocovariance(lag, q0, Dc) == pytest.approx(R, rel=1e-7)
    r = np.logspace(-4, 1, 50)
    np.testing.assert_allclose(domains.cyclic_psd_of_ode(r, q0, Dc), S0c / (1 + (r * dc) ** 2), rtol=1e-13)
    assert domains.cyclic_fit_from_ode_parameters(q0, Dc) == pytest.approx((S0c, dc))
