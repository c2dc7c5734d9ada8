"""The decisions this reproduction takes (Methods, "Decisions taken in this reproduction"),
each with the numbers of the configuration in use, the built tables or the installed
package's documentation and constants (:func:`solver_method_text`), never typed in.
"""
from __future__ import annotations

import ast
import math
import re
from pathlib import Path
from typing import Any, Mapping

from ..io.provenance import is_cell
from ..util import get_dotted
from . import facts as F
from .content import number_text


def _rst_plain(text: str) -> str:
    """Module-doc text as plain text: ``code`` and *emphasis* marks dropped, lines joined."""
    text = re.sub(r"``([^`]+)``", r"\1", text)
    text = re.sub(r":[a-z]+:`~?([^`]+)`", r"\1", text)
    text = re.sub(r"(?<![\w*])\*([^*\s][^*]*)\*(?![\w*])", r"\1", text)
    return " ".join(text.split())


def _module_source(relative: str):
    """The parsed source of a module of this package (the report quotes the installed
    solver's documentation and constants without importing the solver)."""
    source = Path(__file__).resolve().parents[1] / relative
    return ast.parse(source.read_text(encoding="utf-8"))


def _module_doc(relative: str) -> str:
    """The docstring of a module of this package, read from its source file."""
    return ast.get_docstring(_module_source(relative), clean=False) or ""


def module_constants(relative: str) -> dict[str, Any]:
    """The module-level constants of a module of this package (``NAME = literal`` and
    ``A, B = literal, literal``), read from its source file."""
    out: dict[str, Any] = {}
    for node in _module_source(relative).body:
        if not isinstance(node, (ast.Assign, ast.AnnAssign)) or node.value is None:
            continue
        try:
            value = ast.literal_eval(node.value)
        except ValueError:
            continue
        for target in (node.targets if isinstance(node, ast.Assign) else [node.target]):
            if isinstance(target, ast.Name):
                out[target.id] = value
            elif isinstance(target, ast.Tuple) and isinstance(value, tuple) and len(value) == len(target.elts):
                out.update({e.id: v for e, v in zip(target.elts, value) if isinstance(e, ast.Name)})
    return out


def solver_method_text(doc: str | None = None) -> list[str]:
    """The moment solver's method, quoted from the ``gwpaper.methods.moments`` module docstring
    (read at build time, so the report says what the installed solver does): the
    default integrator's *Steps.* and *Error.* paragraphs, else its first paragraph."""
    import inspect

    if doc is None:
        doc = _module_doc("methods/moments.py")
    doc = inspect.cleandoc(doc)
    lines = doc.splitlines()
    start = next((i for i, ln in enumerate(lines) if re.match(r"^``magnus``", ln)), None)
    if start is None:
        paras = [p for p in re.split(r"\n\s*\n", doc) if p.strip()]
        return [_rst_plain(paras[0])] if paras else []
    end = next((i for i in range(start + 1, len(lines))
                if lines[i] and not lines[i][0].isspace()), len(lines))
    head = _rst_plain(lines[start])
    paras = [p for p in re.split(r"\n\s*\n", "\n".join(lines[start + 1:end])) if p.strip()]
    named = {}
    for para in paras:
        m = re.match(r"^\s*\*([A-Za-z ]+)\.\*\s*", para)
        if m:
            named[m.group(1).strip().lower()] = _rst_plain(para[m.end():])
    picked = [f"{name.capitalize()}: {named[name]}" for name in ("steps", "error") if name in named]
    if not picked and paras:
        picked = [_rst_plain(paras[0])]
    return [f"Integrator {head}, quoted from the gwpaper.methods.moments module documentation:"] + picked


def _fit_ratios(tables: Mapping[str, Mapping], rail_q0: float | None) -> str:
    """'q0/L^3 of the fitted FRA classes against the paper's rail value', from Table 2-fit."""
    t = tables.get("table-2-fit")
    if not t or not rail_q0:
        return ""
    cells = {c["id"]: c for c in F.table_cells(t)}
    fits = sorted({cid.split("/")[1] for cid in cells if cid.endswith("/case_q0_L3")})  # the rows cases take
    q_case = [cells[f"table-2-fit/{f}/case_q0_L3"]["raw"] for f in fits]
    # the first-order fit's q0/L^3 is its ODE's, q0 = S0_cyc; the paper's eq. 2.15 reads q0 = 2 pi S0_cyc
    q_paper = [2.0 * math.pi * cells[f"table-2-fit/{f}/first_order/q0_L3"]["raw"] for f in fits
               if f"table-2-fit/{f}/first_order/q0_L3" in cells]
    parts = []
    if q_case:
        parts.append(f"the $q_0/L^3$ the fitted cases use is {min(q_case) / rail_q0:.0f} to "
                     f"{max(q_case) / rail_q0:.0f} times the paper's rail value {F.sci(rail_q0)}")
    if q_paper:
        parts.append(f"read as $q_0 = 2 \\pi S_0$ (eq. 2.15) {min(q_paper) / rail_q0:.0f} to "
                     f"{max(q_paper) / rail_q0:.0f} times")
    return (" For the FRA classes in this build (Table 2-fit), " + "; ".join(parts) + ".") if parts else ""


def _roughness_items(config: Mapping[str, Any], tables: Mapping[str, Mapping]) -> list[tuple[str, str]]:
    reading = get_dotted(config, "roughness.case_parameters", "ode")
    how = ("'ode', the filter whose spectrum is the fit: $q_0 = S_0$, $\\Delta_c = d_c/(2 \\pi)$"
           if reading == "ode" else "'paper', $q_0 = 2 \\pi S_0$ and $\\Delta_c = d_c$ (eq. 2.15)")
    units = ("Eq. 2.9 with $r$ in cycles/m (the paper's figures), $S(r) = S_0/(1 + (r d_c)^2)$, and the "
             "filter ODE $\\Delta_c h' + h = W$ with $q_0 = 2 \\pi S_0$ do not describe the same process: in "
             "cycles/m the ODE's PSD is $q_0/(1 + (2 \\pi r \\Delta_c)^2)$, corner $1/(2 \\pi d_c)$ instead of "
             "$1/d_c$ (same variance $q_0/(2 \\Delta_c)$). The paper's own rail and road cases are used as "
             "printed ($q_0 = 2 \\pi S_0$, $\\Delta_c = d_c$); cases fitted to the FRA spectra use "
             f"roughness.case_parameters = {how}.")
    fit = ("The first-order fit ties the filter's total (stationary) variance $\\pi S_0/d_c$ to the "
           "target's variance over the standard's band (a free least-squares fit runs off to "
           "$d_c \\to \\infty$, since both fall as $r^{-2}$)."
           + _fit_ratios(tables, F.default(config, "roughness.q0_L3")))
    return [("Wavenumber units of the roughness", units), ("Roughness fit", fit)]


def eight_units(config: Mapping[str, Any]) -> tuple[int, float, Mapping[str, Any]] | None:
    """(count, l/L, unit parameters) of study axle_count's eight-unit variant, None without it."""
    for axis in get_dotted(config.get("studies") or {}, "axle_count.grid") or []:
        if isinstance(axis, Mapping) and isinstance(axis.get("variants"), Mapping):
            v = get_dotted(axis["variants"].get("eight") or {}, "vehicles")
            if isinstance(v, Mapping):
                return (int(v.get("count", F.default(config, "vehicles.count"))),
                        float(v.get("length", F.default(config, "vehicles.length"))), v)
    return None


_UNIT_SYMBOLS = {"mu": "\\mu", "eta": "\\eta", "f_k1": "f_{k1}", "f_k2": "f_{k2}", "f_c": "f_c"}


def _vehicle_items(config: Mapping[str, Any]) -> list[tuple[str, str]]:
    items = []
    eight = eight_units(config)
    if eight:
        n, length, v = eight
        keys = [k for k in _UNIT_SYMBOLS if k in v]
        items.append(("Eight-unit vehicle",
                      f"{n} units over $\\ell/L$ = {number_text(length)} "
                      f"($d_j = j \\cdot {number_text(length)}/{n - 1}$), "
                      "each with " + ", ".join(f"${_UNIT_SYMBOLS[k]}$ = {number_text(v[k])}" for k in keys)
                      + f" against the {F.default(config, 'vehicles.count')}-unit vehicle's "
                      + ", ".join(f"${_UNIT_SYMBOLS[k]}$ = {number_text(F.default(config, 'vehicles.' + k))}"
                                  for k in keys)
                      + ": the same total weight, springs and dashpots and the same unit frequencies. "
                      f"The paper only says the {n} units span the wheelbase (config READING, studies.axle_count)."))
    items.append(("Unsprung mass",
                  f"$\\eta = m/(\\bar m L)$ = {number_text(F.default(config, 'vehicles.eta'))} per unit "
                  "(Chapter 3), not the conference papers' '$\\eta = 0.1 \\mu$'."))
    return items


def _modes_item(config: Mapping[str, Any], verification_built: bool) -> tuple[str, str]:
    modes, method = F.default(config, "beam.modes"), F.default(config, "beam.response_method")
    conv = get_dotted(config.get("studies") or {}, "axle_count_converged.base.beam") or {}
    text = (f"{number_text(modes)} beam modes (not stated in the paper) and "
            f"{'plain modal summation' if method == 'modal' else method.replace('_', ' ')} for every "
            "paper-method value (all figures, and the columns compared with the paper).")
    if conv:
        text += (f" The 'converged' columns of Tables 3.2 and 3.3 use {number_text(conv.get('modes', modes))} modes "
                 f"with {str(conv.get('response_method', 'modal')).replace('_', ' ')} "
                 "(study axle_count_converged): the static correction of the mode-acceleration method "
                 "supplies the quasi-static response the truncated modes miss, so bending moments and "
                 "shears converge with few modes")
        text += " (Verification, Table V2)." if verification_built else "."
    return ("Number of modes", text)


def _approach_item(config: Mapping[str, Any]) -> tuple[str, str]:
    approach = F.default(config, "approach")
    if approach != "smooth":
        return ("Rough approach", f"approach: {approach}: every unit arrives in stationary random motion.")
    return ("Smooth approach",
            "approach: smooth: at $\\tau$ = 0, when the lead unit enters the beam, every unit is in static "
            "equilibrium with zero variance, and every unit's roughness filter is already stationary. From "
            "$\\tau$ = 0 every unit, also one still on the approach behind the lead unit, rides on the "
            "stationary random surface; the vehicle variances start from zero and overshoot before they settle.")


def _arrival_item(config: Mapping[str, Any]) -> tuple[str, str]:
    text = ("$f_a = 2 \\pi f_v/(\\ell/L)$ with $\\ell$ the distance from the first to the last contact point "
            "(this reproduces Table 3.1).")
    eight = eight_units(config)
    if eight:
        n, length, _ = eight
        text += (f" For the {n}-unit vehicle over $\\ell/L$ = {number_text(length)} the same $f_a$ is quoted; its "
                 f"adjacent contact points, {number_text(length)}/{n - 1} apart, arrive {n - 1} times as often.")
    return ("Axle arrival rate", text)


def _lag_item(config: Mapping[str, Any], verification_built: bool) -> tuple[str, str]:
    text = ("The lag model gives each unit its own first-order filter and correlates the filters' "
            "white noises at zero time lag only ($\\rho = \\exp(-|d_j - d_k|/(\\Delta_c/L))$, paper eqs "
            "2.69-2.72); the true input of unit $j$ is the lead unit's profile, delayed by $d_j$ in $\\tau$ "
            "($d_j L/V$ in time). ")
    if not verification_built:
        return ("Lag model vs exact lags",
                text + "The exact-lag checks were not built (no verification section in the config).")
    samples = get_dotted(config.get("verification") or {}, "samples")
    return ("Lag model vs exact lags", text + (
        "The verification solves the same cases with exact lags and by Monte Carlo"
        + (f" ({number_text(samples)} samples per case, config verification)" if samples else "")
        + ", every unit running over one sampled profile with its exact lag. The lag-model error (Table V1) "
        "is lag model / exact lags - 1 of the maximum variance, from the deterministic values: an error of the "
        "paper's roughness model, not of the solver (with one unit, where the lag model is exact, the two "
        "agree). The Monte Carlo checks the exact values, and Table V5 checks them against an independent "
        "time-domain convolution. Expected values are not affected."))


def decision_items(config: Mapping[str, Any], tables: Mapping[str, Mapping] | None = None,
                   verification_built: bool = False) -> list[tuple[str, str]]:
    """The decisions this reproduction takes, as (topic, text with ``$...$`` math), with the
    numbers read from the configuration in use, the built tables and the package's constants."""
    tables = tables or {}
    items = _roughness_items(config, tables) + _vehicle_items(config)
    items += [_modes_item(config, verification_built), _approach_item(config),
              ("Moment solver", " ".join(solver_method_text())), _arrival_item(config),
              ("Exact lags (pseudo-excitation)", exact_lag_text(config)), _lag_item(config, verification_built)]
    if "table-A-iri" in tables:
        items.append(("International Roughness Index", iri_text(config, tables["table-A-iri"])))
    return items


def iri_text(config: Mapping[str, Any], table: Mapping[str, Any]) -> str:
    """How Appendix A's IRIs are computed: the Golden Car, the sources, the bands and the readings
    of q0, with the numbers of the installed gwpaper.roughness.iri and of Table A-iri."""
    from ..roughness import iri
    from ..roughness.spectra import FRA_BAND_M, ISO_BAND_CPM

    car = iri.GOLDEN_CAR
    segment = get_dotted(config, "iri.segment_m", iri.DEFAULT_SEGMENT_M)
    example = ""
    for row in table.get("rows", []):  # the first model rated in both readings
        by_kind = {c["id"].rsplit("/", 1)[1]: c for c in row.get("cells", []) if is_cell(c)}
        if "iri" in by_kind and "iri_ode" in by_kind:
            paper, ode = by_kind["iri"], by_kind["iri_ode"]
            example = (f"; {row['label'].split(':')[0]}: {paper['value']} against {ode['value']} m/km "
                       f"({paper['raw'] / ode['raw']:.2f} times)")
            break
    return (
        "IRI in m/km (= mm/m) by the reference quarter car, the Golden Car (Sayers 1995; World Bank Technical "
        f"Paper 46; ASTM E1926): per unit sprung mass, tyre stiffness $k_1$ = {car.k1:g} s$^{{-2}}$, suspension "
        f"stiffness $k_2$ = {car.k2:g} s$^{{-2}}$, damping $c$ = {car.c:g} s$^{{-1}}$ and unsprung mass "
        f"$\\mu$ = {car.mu:g}, driven at {iri.IRI_SPEED_KMH:g} km/h over the profile smoothed by a "
        f"{iri.MOVING_AVERAGE_BASE_M:g} m moving average; the IRI is its rectified suspension stroke per distance "
        "travelled (the parameters reproduce the state-transition matrices Sayers tabulates; tests). Sources: a "
        "profile (Figure A-iri-profile, last row of Table A-iri) by Sayers' simulation, the car started on the "
        f"slope of the first {iri.INITIALISATION_LENGTH_M:g} m, per {number_text(segment)} m segment and over the "
        "whole profile; a roughness model (Table A-iri) by its expected IRI in closed form, "
        "$1000 \\sqrt{2/\\pi}$ times the RMS stroke slope, the integral of $|H(n)|^2 G(n)$ over the band (a "
        "Gaussian road gives a Gaussian stroke; checked against simulated roads in the tests). Bands: ISO 8608 "
        f"classes on the standard's {ISO_BAND_CPM[0]:g}-{ISO_BAND_CPM[1]:g} cycles/m, US FRA classes on "
        f"wavelengths {FRA_BAND_M[0]:g}-{FRA_BAND_M[1]:g} m, first-order filters (fits, case parameters) on all "
        "wavenumbers. Reading of $q_0$: the package reads the case parameters as the paper's eq. 2.15, "
        "$q_0 = 2 \\pi S_0$ and $d_c = \\Delta_c$ in $S_0/(1 + (r d_c)^2)$ with $r$ in cycles/m; the filter "
        "equation the solver integrates, $\\Delta_c h' + h = W$ with $E[W W] = q_0 \\delta$, implies the PSD "
        "$q_0/(1 + (2 \\pi r \\Delta_c)^2)$ instead (the same variance, $2 \\pi$ less power at the wavelengths "
        f"the IRI weighs), so about $\\sqrt{{2 \\pi}}$ = {math.sqrt(2 * math.pi):.2f} times less IRI{example}. "
        "Table A-iri gives both. The road paper's Table 1 is read in m/km, although its text says mm/km "
        "(Table A1).")


def exact_lag_text(config: Mapping[str, Any]) -> str:
    """Exact lags by pseudo-excitation (gwpaper.methods.exact_lag, the tapered sum for any other
    roughness model): the constants of the installed solver, the tolerance of the configuration."""
    k = module_constants("methods/exact_lag.py")
    ts = module_constants("methods/tapered_sum.py")
    taper = ts["TAPER"]
    rtol = F.default(config, "solver.exact_lag_rtol")
    return (
        "Case key roughness.lag: exact. One profile $h(x)$ ($x/L$) with $(\\Delta_c/L) h' + h = W$, "
        "$E[W(x) W(x')] = (q_0/L^3) \\delta(x - x')$, two-sided spectrum per rad of $x/L$ "
        "$S_h(\\omega) = (q_0/L^3)/(2 \\pi (1 + \\omega^2 (\\Delta_c/L)^2))$; unit $j$ meets $h(\\tau - d_j)$. "
        "Pseudo-excitation (Lin Jiahao; with wheel lags for train-bridge systems, Zhang, Lin et al. 2010): for "
        "each frequency $\\omega$ the units ride the deterministic profile $\\exp(i \\omega x)$; the time-varying "
        "system is solved for the complex pseudo-state $x_\\omega(\\tau)$, and the variance of a response $R$ is "
        "the integral over $\\omega$ of $S_h(\\omega) |c(\\tau) x_\\omega(\\tau)|^2$. Every frequency is one "
        "column of one recursion on the moment solver's own Magnus step table (a matrix product per step; the "
        "input over a step by the Filon-Simpson rule, exact in the oscillation), so the mean is the lag model's "
        "to round-off. Quadrature: a response depends on the profile over a window of width $W$ "
        "($\\tau_{end} + d_{last}$ for the smooth approach); by Poisson's summation formula the trapezoid rule of "
        f"spacing $2 \\pi/P$, $P$ = {k['PERIOD_MARGIN']:g} $W$, is then exact up to the periodic images of the "
        "kernel $\\exp(-|u|/(\\Delta_c/L))$, which two columns at the imaginary frequencies "
        "$\\pm i/(\\Delta_c/L)$ remove exactly (any other roughness model: its kernel tapered to zero over "
        f"{taper:g} $W$ beyond the window, methods.tapered_sum; a standard's spectrum, analytic on its band, "
        "under units starting at rest: no taper, composite Gauss-Legendre on the band, panels growing by "
        f"{ts['BAND_RATIO']:g} from its low end up to {ts['BAND_PANEL_CYCLES']:g} periods of $\\cos(W \\omega)$, each "
        "with the fewest points that integrate every $\\cos(u \\omega)$, $|u| \\le W$, and the spectrum to "
        f"{F.sci(ts['BAND_TARGET'])}); the direct feedthrough "
        "of $h$ into the accelerations and contact forces is summed in closed form. The sum starts at "
        f"{k['CUTOFF_FACTOR']:g} times the fastest system frequency and is extended by bands of "
        f"{k['BAND_FACTOR']:g} times that frequency until a band changes every peak variance by less than "
        f"solver.exact_lag_rtol ({F.sci(rtol)}), including a bound on the tail beyond the last frequency "
        f"($\\omega^{{-3}}$ decay, a margin of {k['TAIL_MARGIN']:g}); that estimate is written to each dataset "
        "(error_estimate). Approach rough: the units start from rest on the rigid rough approach a burn-in "
        f"distance before $\\tau$ = 0 (the transient below {F.sci(k['BURN_IN_TOLERANCE'])}), in closed form. "
        "Independent checks: the same variance by time-domain convolution of the exact-lag kernel "
        "(methods.convolution) and by exact-lag Monte Carlo (Verification, Table V5).")
