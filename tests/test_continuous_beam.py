"""Continuous beams of any spans (gwpaper.model.continuous) against the closed-form beams
of one and two spans, an independent finite-element model (the verification study's:
Hermite cubic Euler-Bernoulli elements, consistent mass, scipy.linalg.eigh; nothing of
model.continuous), quadrature and finite differences."""
from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg

from gwpaper.errors import InputError
from gwpaper.model.beam import influence_line, make_beam, support_moment
from gwpaper.model.continuous import (continuous_beam, continuous_influence_line, mode_count,
                                      support_moments)
from gwpaper.studies.verification.structures import fe_model

UNEQUAL = [1.0, 1.25, 1.0]


def fe_modes(spans, per_unit, count):
    K, M, nodes, keep = fe_model(spans, per_unit)
    w2, vec = scipy.linalg.eigh(K, M, subset_by_index=[0, count - 1])
    full = np.zeros((2 * len(nodes), count))
    full[keep] = vec  # mass-normalised: integral phi^2 = 1 (mbar = L = 1)
    return np.sqrt(np.sqrt(w2)), nodes, full[0::2], full[1::2]  # beta_i L, w and w' at the nodes


@pytest.mark.parametrize("spans", [[1.0], [1.0, 1.0]])
def test_one_and_two_equal_spans_are_the_closed_form_beams(spans):
    exact, ref = continuous_beam(spans, 12, 0.02), make_beam(len(spans), 12, 0.02)
    np.testing.assert_allclose(exact.frequencies, ref.frequencies, rtol=1e-10, atol=0)
    np.testing.assert_allclose(exact.damping, ref.damping, rtol=0, atol=0)
    assert exact.beta1_L == pytest.approx(np.pi, rel=1e-12)
    np.testing.assert_array_equal(exact.supports, ref.supports)
    x = np.linspace(-0.05, len(spans) + 0.05, 1201)
    x = np.union1d(x, exact.supports)
    for d in range(4):
        got, want = exact.shapes(x, d), ref.shapes(x, d)
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-10 * np.abs(want).max())


@pytest.mark.parametrize("spans", [UNEQUAL, [1.0, 0.1, 1.0], [1.0, 2.0, 0.5, 1.5]])
def test_frequencies_and_shapes_against_finite_elements(spans):
    """Exact modes within 0.1 % of a converged FE reference (1e-5 measured: refining the
    mesh by 2 moves the FE frequencies by 16x less, as h^4)."""
    n = 10
    exact = continuous_beam(spans, n)
    coarse, *_ = fe_modes(spans, 20, n)
    beta, nodes, w, _ = fe_modes(spans, 40, n)
    err_fine = np.abs(beta / exact.wavenumbers - 1)
    err_coarse = np.abs(coarse / exact.wavenumbers - 1)
    assert err_fine.max() < 1e-5 and np.all(err_fine < err_coarse / 8)
    np.testing.assert_allclose((beta / beta[0]) ** 2, exact.frequencies, rtol=1e-3)
    phi = exact.shapes(nodes)
    for i in range(n):
        sign = np.sign(phi[i] @ w[:, i])
        np.testing.assert_allclose(sign * w[:, i], phi[i], atol=1e-3 * np.abs(phi[i]).max())


def test_wittrick_williams_count_equals_the_finite_element_count():
    """Every natural frequency is counted: the number of FE eigenvalues below a trial
    beta L (converged mesh, trial values away from a root) equals the count."""
    for spans in (UNEQUAL, [1.0, 0.1, 1.0], [1.0, 3.0]):
        beta, *_ = fe_modes(spans, 40, 30)
        trials = 0.5 * (beta[:-1] + beta[1:])  # midway between FE roots
        np.testing.assert_array_equal(mode_count(spans, trials), np.arange(1, 30))
        exact = continuous_beam(spans, 29)
        np.testing.assert_array_equal(mode_count(spans, exact.wavenumbers * (1 - 1e-9)), np.arange(29))


@pytest.mark.parametrize("spans,modes", [(UNEQUAL, 12), ([1.0, 0.1, 1.0], 12), (UNEQUAL, 200)])
def test_modes_orthonormal(spans, modes):
    beam = continuous_beam(spans, modes)
    xq, wq = np.polynomial.legendre.leggauss(int(beam.wavenumbers.max()) + 60)
    gram = np.zeros((modes, modes))
    for a, b in zip(beam.supports[:-1], beam.supports[1:]):  # span by span: phi''' jumps at supports
        x = a + 0.5 * (b - a) * (xq + 1)
        phi = beam.shapes(x)
        gram += 0.5 * (b - a) * (phi * wq) @ phi.T
    np.testing.assert_allclose(gram, np.eye(modes), atol=1e-10)


@pytest.mark.parametrize("spans", [UNEQUAL, [1.0, 0.1, 1.0]])
def test_derivatives_match_finite_differences_and_the_beam_equation(spans):
    beam = continuous_beam(spans, 8)
    x = np.array([0.3, 0.77, 1.05, 1.6, 2.2, beam.length - 0.1])
    x = x[np.all(np.abs(x[:, None] - beam.supports[None, :]) > 0.02, axis=1)]
    h = 1e-5
    for d in (1, 2, 3):
        fd = (beam.shapes(x + h, d - 1) - beam.shapes(x - h, d - 1)) / (2 * h)
        np.testing.assert_allclose(beam.shapes(x, d), fd, rtol=1e-6, atol=1e-6 * np.abs(fd).max())
    d4 = (beam.shapes(x + 1e-4, 3) - beam.shapes(x - 1e-4, 3)) / 2e-4
    np.testing.assert_allclose(d4, beam.wavenumbers[:, None] ** 4 * beam.shapes(x), rtol=1e-5,
                               atol=1e-5 * np.abs(d4).max())
    # pinned supports: phi = 0, phi'' = 0 at the ends, phi' and phi'' continuous across interior ones
    s = beam.supports
    scale = beam.wavenumbers[:, None] ** 2
    np.testing.assert_allclose(beam.shapes(s), 0.0, atol=1e-12)
    np.testing.assert_allclose(beam.shapes(s[[0, -1]], 2) / scale, 0.0, atol=1e-11)
    for d in (1, 2):
        jump = beam.shapes(s[1:-1] + 1e-9, d) - beam.shapes(s[1:-1] - 1e-9, d)
        np.testing.assert_allclose(jump / beam.wavenumbers[:, None] ** d, 0.0, atol=1e-7)


def test_high_modes_stay_finite_and_exact():
    """200 modes: no overflow (exp(-beta (l - x)) forms); the highest still satisfies
    phi'''' = beta^4 phi and the count."""
    beam = continuous_beam(UNEQUAL, 200)
    x = np.linspace(0, beam.length, 5001)
    for d in range(4):
        assert np.isfinite(beam.shapes(x, d)).all()
    assert np.all(np.diff(beam.frequencies) > 0)
    xs = np.array([0.41, 1.73, 2.9])
    h = 1e-6
    d4 = (beam.shapes(xs + h, 3)[-5:] - beam.shapes(xs - h, 3)[-5:]) / (2 * h)
    np.testing.assert_allclose(d4, beam.wavenumbers[-5:, None] ** 4 * beam.shapes(xs)[-5:], rtol=1e-4,
                               atol=1e-4 * np.abs(d4).max())


def fe_static(spans, per_unit):
    K, _, nodes, keep = fe_model(spans, per_unit)
    flex = np.zeros((2 * len(nodes), 2 * len(nodes)))
    flex[np.ix_(keep, keep)] = np.linalg.inv(K)
    return nodes, flex


def test_influence_lines_against_finite_elements():
    """Loads at FE nodes: the Hermite cubic FE statics are exact there (v and the moment
    from the element curvature), so the exact influence lines agree to round-off."""
    spans = UNEQUAL
    nodes, flex = fe_static(spans, 8)
    a = nodes
    for x in (0.5, 1.0, 1.75, 2.25, 3.0):
        i = int(np.argmin(abs(nodes - x)))
        np.testing.assert_allclose(continuous_influence_line(spans, "v", x, a), flex[2 * i, 0::2], atol=1e-12)
    # moment at node i from the element to its left: M = -w'' at its right end
    for x in (0.5, 1.0, 2.25):
        i = int(np.argmin(abs(nodes - x)))
        h = nodes[i] - nodes[i - 1]
        w1, t1, w2, t2 = flex[2 * i - 2], flex[2 * i - 1], flex[2 * i], flex[2 * i + 1]
        curv = (6 * w1 + 2 * h * t1 - 6 * w2 + 4 * h * t2) / h**2
        M = -curv[0::2]
        got = continuous_influence_line(spans, "M", x, a)
        np.testing.assert_allclose(got, M, atol=1e-10)
    # the shear is the moment's slope, with the jump of the load under the station
    a = np.array([0.2, 0.7, 1.6, 2.8])
    for x in (0.4, 1.5, 2.6):
        dM = (continuous_influence_line(spans, "M", x + 1e-6, a)
              - continuous_influence_line(spans, "M", x - 1e-6, a)) / 2e-6
        np.testing.assert_allclose(continuous_influence_line(spans, "S", x, a), dM, rtol=1e-7)


def test_two_equal_spans_statics_are_the_closed_forms():
    a = np.linspace(-0.1, 2.1, 221)
    # standards: interior support moment -a (L^2 - a^2) / (4 L^2) for a load in span 1
    in1 = (a >= 0) & (a <= 1)
    np.testing.assert_allclose(support_moments([1, 1], a)[1][in1], (-a * (1 - a * a) / 4)[in1], atol=1e-15)
    np.testing.assert_allclose(support_moments([1, 1], a)[1], support_moment(a), atol=1e-15)
    for spans in ([1.0], [1.0, 1.0]):
        for response in "vMS":
            for x in (0.3, 0.5, 0.95, 1.0):
                np.testing.assert_allclose(continuous_influence_line(spans, response, x, a),
                                           influence_line(len(spans), response, x, a), atol=1e-15)
    assert continuous_beam([1, 1], 2).influence_line("M", 1.0, 0.5) == pytest.approx(-0.5 * 0.75 / 4)


def test_modal_statics_converge_to_the_exact_influence_lines():
    """sum_i phi_i(x) phi_i(a) / f_i^2 = beta1_L^4 G(x, a): the modes, their scale and the
    statics agree (deflection: the truncation error falls as 1/K^3)."""
    a = np.linspace(0, 3.25, 61)
    for x in (0.5, 1.6, 2.9):
        errors = []
        for modes in (20, 80):
            beam = continuous_beam(UNEQUAL, modes)
            exact = beam.beta1_L**4 * beam.influence_line("v", x, a)
            modal = (beam.shapes(np.array(x)) / beam.frequencies**2) @ beam.shapes(a)
            errors.append(np.abs(modal - exact).max() / np.abs(exact).max())
        assert errors[1] < 2e-5 and errors[1] < 1.5 * (20 / 80) ** 3 * errors[0]


@pytest.mark.parametrize("spans,message", [
    ([], "beam.spans: expected a non-empty list"),
    ([1, -1], "beam.spans[1]: -1 is out of range; allowed > 0"),
    ([1, 0.0], "beam.spans[1]: 0.0 is out of range; allowed > 0"),
    ([1, "a"], "beam.spans[1]: expected a number (> 0), got 'a'"),
    ([1, float("nan")], "beam.spans[1]: expected a number (> 0), got nan"),
    ([1, True], "beam.spans[1]: expected a number (> 0), got True"),
    ("1, 2", "beam.spans: expected a non-empty list"),
    ([2.0, 1.0], "beam.spans[0]: 2.0 is not allowed; allowed 1"),
])
def test_bad_spans_are_refused_naming_the_field(spans, message):
    with pytest.raises(InputError) as err:
        continuous_beam(spans, 4)
    assert str(err.value).startswith(message) and "\n" not in str(err.value)


def test_bad_modes_and_damping_are_refused():
    with pytest.raises(InputError, match=r"^beam.modes: 0 is out of range; allowed an integer >= 1"):
        continuous_beam(UNEQUAL, 0)
    with pytest.raises(InputError, match=r"^beam.damping\[1\]: 1.5 is out of range; allowed 0 <= damping < 1"):
        continuous_beam(UNEQUAL, 2, [0.01, 1.5])
    with pytest.raises(InputError, match=r"^beam.damping: 3 values for 2 modes"):
        continuous_beam(UNEQUAL, 2, [0.01, 0.01, 0.01])
    np.testing.assert_array_equal(continuous_beam(UNEQUAL, 3, [0.01, 0.02, 0.03]).damping, [0.01, 0.02, 0.03])


PHYSICAL = {"vehicle": {"units": [{"offset_m": 0.0, "body_mass_kg": 15500.0, "wheel_mass_kg": 1800.0,
                                   "k_suspension_n_per_m": 3.0e5, "c_suspension_ns_per_m": 2.0e4,
                                   "k_contact_n_per_m": 1.6e8}]},
            "speed_kmh": 200.0, "roughness": {"spectrum": "fra:6"}, "modes": 4}


def test_physical_continuous_bridge_converts_and_keeps_the_two_span_numbers():
    """bridge.spans_m: EI <-> f_1 by omega_1 = (beta_1/L)^2 sqrt(EI/mbar) both ways; the
    nondimensional beam entry is the continuous beam; spans_m [20, 20] gives the two-span
    form's statics (closed forms) and EI."""
    from gwpaper.model import physical as phys
    from gwpaper.model.structure import beam_from_case

    EI, m = 1.75e11, 20000.0
    p = phys.read_physical({**PHYSICAL, "bridge": {"spans_m": [20, 25, 20], "EI_N_m2": EI, "mass_per_m_kg": m}})
    beta1 = continuous_beam(UNEQUAL, 1).beta1_L
    assert p.f1_hz == pytest.approx((beta1 / 20) ** 2 * np.sqrt(EI / m) / (2 * np.pi), rel=1e-14)
    assert p.EI == pytest.approx(EI, rel=1e-12) and p.length == 3.25 and p.spans == 3
    q = phys.read_physical({**PHYSICAL, "bridge": {"spans_m": [20, 25, 20], "f1_hz": p.f1_hz, "mass_per_m_kg": m}})
    assert q.EI == pytest.approx(EI, rel=1e-12)
    case, lines = phys.nondimensional(p, 200.0, {"q0_L3": 1e-7, "dc_L": 2.5}, 10.0)
    assert case["beam"]["spans"] == UNEQUAL and "beta_1 L" in lines[1]
    np.testing.assert_allclose(beam_from_case(case["beam"]).frequencies, continuous_beam(UNEQUAL, 4).frequencies)
    two = {"span_m": 20.0, "f1_hz": 7.0, "mass_per_m_kg": 15000.0}
    old = phys.read_physical({**PHYSICAL, "bridge": {"spans": 2, **two}})
    new = phys.read_physical({**PHYSICAL, "bridge": {"spans_m": [20.0, 20.0], "f1_hz": 7.0, "mass_per_m_kg": 15000.0}})
    assert new.EI == pytest.approx(old.EI, rel=1e-12)
    tau = np.linspace(0, 2, 41)
    for response in ("v_mid", "M_mid", "M_sup", "S_095"):
        np.testing.assert_allclose(phys.static_si(new, response, tau), phys.static_si(old, response, tau),
                                   rtol=1e-10, atol=1e-12 * np.abs(phys.static_si(old, response, tau)).max())
    assert phys.static_peak_si(new, "M_sup") == pytest.approx(phys.static_peak_si(old, "M_sup"), rel=1e-9)


@pytest.mark.parametrize("bridge,message", [
    ({"spans_m": [20, 25], "mass_per_m_kg": 1.0}, "bridge.f1_hz: give either f1_hz or EI_N_m2 with spans_m, not neither"),
    ({"spans_m": [20, 25], "mass_per_m_kg": 1.0, "f1_hz": 3.0, "EI_N_m2": 1.0}, "bridge.f1_hz: give either"),
    ({"spans_m": [20, -25], "mass_per_m_kg": 1.0, "f1_hz": 3.0}, "bridge.spans_m[1]: -25 is out of range; allowed > 0 m"),
    ({"spans_m": [20, 25], "span_m": 20, "mass_per_m_kg": 1.0, "f1_hz": 3.0}, "bridge.span_m: not with spans_m"),
    ({"spans_m": [20, 25], "spans": 2, "mass_per_m_kg": 1.0, "f1_hz": 3.0}, "bridge.spans_m: give one of"),
    ({"spans": 2, "span_m": 20, "mass_per_m_kg": 1.0, "f1_hz": 3.0, "EI_N_m2": 1.0}, "bridge.EI_N_m2: only with"),
    ({"spans_m": [20, 25], "mass_per_m_kg": 1.0, "f1_hz": 3.0, "damping": [0.01, 2.0]},
     "bridge.damping[1]: 2.0 is out of range"),
])
def test_physical_bridge_refused_naming_the_field(bridge, message):
    from gwpaper.model import physical as phys

    with pytest.raises(InputError) as err:
        phys.read_physical({**PHYSICAL, "bridge": bridge})
    assert str(err.value).startswith(message), str(err.value)
