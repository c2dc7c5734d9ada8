"""Exact-lag Monte Carlo: agreement with the moment solver where the lag model
is exact (one unit), the deterministic limit, the step check and the profile sampler.

How strict the agreement tests are (one unit on two spans, default case otherwise):
N = 20000 samples, so SE(VAR)/VAR = sqrt(2/N) = 1.0% and 3 SE = 3% of the variance at
every output time, and SE(E) is about 0.1% of the maximum DAF. The check is made at the
6 output times tau = 0, 0.5, ..., 2.5 (entry, midspan 1, interior support, midspan 2,
exit, free vibration) for all five beam responses: 25 compared values (tau = 0 is
deterministic). For a correct solver the chance that at least one of them falls
outside 3 SE is about 3% (smooth) and 5% (rough), measured over 100 seeds; the seeds
below were fixed before the first run and not searched. Denser output grids raise that
family-wise false-alarm rate (about 10% at 11 times), not the strictness.
"""
import numpy as np
import pytest

from gwpaper.methods.montecarlo import simulate, step_convergence
from gwpaper.methods.sample_paths import ProfileStream, burn_in_length
from gwpaper.model.case import load_case, output_times
from gwpaper.model.system import model_from_case
from gwpaper.solver import solve_case_moments, solve_case_montecarlo

BEAM = ["v_mid", "M_mid", "M_sup", "S_095", "a_mid"]
SAMPLES = 20000


def _agreement(mc, mo):
    for r in BEAM:
        E_mc, E_mo = mc["mean"].sel(response=r).values, mo["mean"].sel(response=r).values
        k = int(np.argmax(E_mo))
        se = float(mc["mean_se"].sel(response=r).values[k])
        assert abs(E_mc.max() - E_mo.max()) <= 3 * se, r
        v_mc = mc["variance"].sel(response=r).values
        v_mo = mo["variance"].sel(response=r).values
        se_v = mc["variance_se"].sel(response=r).values
        on = v_mo > 0
        assert np.all(np.abs(v_mc[on] - v_mo[on]) <= 3 * se_v[on]), (r, (v_mc - v_mo) / se_v)
        # where the moment solver says deterministic (beam at rest at tau = 0), so does MC
        np.testing.assert_allclose(v_mc[~on], 0.0, atol=1e-20)
        # the strictness claimed in the module docstring
        assert np.all(se_v[on] / v_mo[on] < 0.012)


@pytest.mark.parametrize("approach,seed", [("smooth", 20261213), ("rough", 20261214)])
def test_one_unit_monte_carlo_agrees_with_moments(approach, seed):
    case = load_case({"vehicles": {"count": 1}, "approach": approach, "output_points": 6})
    mc = solve_case_montecarlo(case, SAMPLES, seed, progress=False)
    mo = solve_case_moments(case)
    assert mc.attrs["samples"] == SAMPLES and mc.attrs["seed"] == seed
    _agreement(mc, mo)
    if approach == "rough":
        # vehicles start in stationary random motion: the body acceleration variance at tau = 0
        v0 = float(mc["body_acc_variance"].isel(tau=0, vehicle=0))
        m0 = float(mo["body_acc_variance"].isel(tau=0, vehicle=0))
        se0 = float(mc["body_acc_variance_se"].isel(tau=0, vehicle=0))
        assert m0 > 0 and abs(v0 - m0) <= 3 * se0


def test_burn_in_start_agrees_with_joint_draw():
    """The multi-unit rough start (burn-in on the rigid rough approach) gives the same
    statistics as the exact joint draw where the latter is exact (one unit)."""
    case = load_case({"vehicles": {"count": 1}, "approach": "rough", "output_points": 6})
    model = model_from_case(case)
    tau = output_times(case)
    T = burn_in_length(model)
    assert 5.0 < T < 60.0
    rows, mean, var, se_m, se_v, scheme = simulate(model, tau, 4000, 7, approach="rough", burn_in=T)
    assert scheme.burn_in == T and scheme.grid[0] == pytest.approx(-T)
    mo = solve_case_moments(case)
    i = rows.names.index("v_mid")
    on = mo["variance"].sel(response="v_mid").values > 0
    assert np.all(np.abs(var[i][on] - mo["variance"].sel(response="v_mid").values[on]) <= 3 * se_v[i][on])
    b = rows.names.index(("body_acc", 0))
    assert abs(var[b][0] - float(mo["body_acc_variance"].isel(tau=0, vehicle=0))) <= 3 * se_v[b][0]


def test_smooth_surface_reproduces_deterministic_mean_exactly():
    """q0_L3 = 0: every sample is the deterministic path (variance and standard errors
    zero to round-off: the samples run as columns of one product, the reference path as
    a single column, so they may differ in the last bit, and a deviation of 1e-12 of the
    DAF would give 1e-24), and that path is the moment solver's mean up to the step error of the
    MC's fourth-order Magnus steps (about 2e-7 of the DAF; the moment solver itself is
    within 3e-8 of the DOP853 reference at rtol 1e-11)."""
    base = {"roughness": {"q0_L3": 0.0}, "output_points": 101, "vehicles": {"count": 3, "mu": [0.3, 0.2, 0.2]}}
    case = load_case(base)
    mc = solve_case_montecarlo(case, 5, 1, progress=False)
    mo = solve_case_moments(case)
    for name in ("variance", "mean_se", "variance_se", "body_acc_variance", "contact_force_variance"):
        assert float(np.nanmax(np.abs(mc[name]))) <= 1e-24, name
    for name in ("static", "static_peak"):
        np.testing.assert_array_equal(mc[name].values, mo[name].values)
    for name in ("mean", "body_acc_mean", "contact_force_mean"):
        np.testing.assert_allclose(mc[name].values, mo[name].values, rtol=0, atol=1e-6, err_msg=name)


def test_dataset_contract_and_determinism():
    case = load_case({"output_points": 21})
    a = solve_case_montecarlo(case, 50, 3, batch=20, progress=False)
    b = solve_case_montecarlo(case, 50, 3, batch=20, progress=False)
    c = solve_case_montecarlo(case, 50, 4, batch=20, progress=False)
    mo = solve_case_moments(case)
    assert set(mo.data_vars) <= set(a.data_vars)
    for name in ("mean_se", "variance_se", "body_acc_mean_se", "body_acc_variance_se",
                 "contact_force_mean_se", "contact_force_variance_se"):
        assert "units" in a[name].attrs and "long_name" in a[name].attrs
    assert a.attrs["method"] == "montecarlo" and a.attrs["samples"] == 50 and a.attrs["seed"] == 3
    np.testing.assert_array_equal(a["variance"].values, b["variance"].values)
    assert not np.array_equal(a["variance"].values, c["variance"].values)
    np.testing.assert_allclose(a["rms"], np.sqrt(a["mean"] ** 2 + a["variance"]))


def test_step_halving_changes_variances_little():
    """Pathwise: the same profiles with the MC step and half of it (module doc)."""
    case = load_case({"output_points": 26})
    model = model_from_case(case)
    change = step_convergence(model, output_times(case), 200, 11)
    for r in ("v_mid", "M_mid", "M_sup", "S_095"):
        assert change[r] < 4e-3, (r, change[r])
    assert change["a_mid"] < 8e-3


def test_profile_sampler_is_the_stationary_first_order_process():
    """Exact OU sampling on an irregular grid: variance q0/(2 dc), correlation exp(-|dx|/dc)."""
    q0, dc = 1e-6, 0.7
    rng = np.random.default_rng(5)
    x = np.sort(np.concatenate([[0.0], rng.uniform(0.0, 3.0, 40)]))
    stream = ProfileStream(x, q0 / (2 * dc), dc, np.random.default_rng(6), 40000)
    h = stream.window(0, len(x) - 1)
    var = q0 / (2 * dc)
    n = h.shape[1]
    np.testing.assert_allclose(h.var(axis=1), var, rtol=4 * np.sqrt(2 / n))
    for i, j in ((0, 5), (3, 30), (10, 11)):
        rho = np.mean(h[i] * h[j]) / var
        assert rho == pytest.approx(np.exp(-abs(x[j] - x[i]) / dc), abs=4 / np.sqrt(n))
    # streaming in windows gives the same numbers as one window
    s2 = ProfileStream(x, var, dc, np.random.default_rng(6), 40000)
    parts = [s2.window(0, 10)[-1].copy(), s2.window(8, 25)[-1].copy(), s2.window(25, len(x) - 1)[-1].copy()]
    np.testing.assert_array_equal(parts[0], h[10])
    np.testing.assert_array_equal(parts[1], h[25])
    np.testing.assert_array_equal(parts[2], h[-1])


def test_two_nearly_coincident_units_behave_like_the_lag_model():
    """Multi-unit path: with the trailing unit 0.0005 behind, exact lag and lag model
    coincide (rho = 0.9998; phase lag omega d <= 0.07 rad up to the sixth beam mode,
    omega = f_6 / f_v = 132), so the two solvers must agree within 3 SE; a wrong lag or
    unit-to-profile mapping would not. (At 0.004 behind, the midspan acceleration, which
    the high modes carry, already shows the lag model's excess coherence: about +4%.)"""
    case = load_case({"vehicles": {"count": 2, "positions": [0.0, 0.0005]}, "output_points": 6})
    mc = solve_case_montecarlo(case, SAMPLES, 20261215, progress=False)
    _agreement(mc, solve_case_moments(case))
