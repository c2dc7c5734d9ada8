"""Lag model vs exact lags (Tables V1, V5).

The paper's two- and eight-unit cases at f_v = 0.08 and 0.12 (f_a near f_1 and f_2, its
Tables 3.2 and 3.3), plus one unit (where the lag model is exact: a control), solved
three ways: by moments with the paper's lag model, by the deterministic exact-lag
method (pseudo-excitation, :mod:`gwpaper.methods.exact_lag`) and by exact-lag Monte
Carlo (:mod:`gwpaper.methods.montecarlo`). Table V1 gives the lag model's error of the
maximum over tau of VAR per response, lag / exact - 1, from the deterministic values,
with the Monte Carlo as the check (its value, SE and (MC - exact) / SE). Table V5 checks
the exact-lag variance itself on the two- and eight-unit cases: each beam response at
its own peak, pseudo-excitation against the independent time-domain convolution
(:mod:`gwpaper.methods.convolution`) and against the Monte Carlo at that time.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any, Mapping

import numpy as np
import xarray as xr

from ...io.dataset import write_netcdf
from ...model.case import load_case
from ...solver import solve_case_moments, solve_case_montecarlo
from ..expand import expand_study, merge_case, select
from .common import BEAM, RESPONSE_TEXT, cell, stamp

LAG_QUANTITIES = BEAM + ("body_lead", "body_last")
LAG_FV = (0.08, 0.12)
LAG_VEHICLES = ("two", "eight")
DEFAULT_SAMPLES = 4000
DEFAULT_SEED = 20261213

#: the paper's eight-unit split (config/config.yaml, study axle_count, READING there)
_EIGHT = {"count": 8, "length": 0.5, "mu": 0.05, "eta": 0.025, "f_k1": 0.025, "f_k2": 0.10, "f_c": 0.005}


def lag_cases(config: Mapping[str, Any] | None = None) -> dict[str, dict]:
    """Case dicts of the lag-model study, by name: ``one_fv0.08`` and the axle_count
    study's two/eight units at f_v 0.08 and 0.12 (from the config when it has that study,
    else the same values built in)."""
    config = config or {}
    defaults = config.get("defaults") or {}
    study = (config.get("studies") or {}).get("axle_count")
    out: dict[str, dict] = {}
    one = dict(defaults)
    one = {**one, "vehicles": {**(defaults.get("vehicles") or {}), "count": 1, "length": 0.0}, "f_v": 0.08}
    out["one_fv0.08"] = one
    if study is not None:
        cases = expand_study("axle_count", study, defaults)
        for c in select(cases, {"vehicle": list(LAG_VEHICLES), "fv": list(LAG_FV)}):
            out[c.name] = c.case
    else:
        for veh in LAG_VEHICLES:
            for fv in LAG_FV:
                over = {"f_v": fv} if veh == "two" else {"f_v": fv, "vehicles": dict(_EIGHT)}
                out[f"{veh}_fv{fv:.2f}"] = merge_case(defaults, over)
    return out


def quantity_selection(ds: xr.Dataset, q: str) -> tuple[str, dict]:
    """(variable, selection) of a lag-study quantity in a case dataset."""
    if q in BEAM:
        return "variance", {"response": q}
    return "body_acc_variance", {"vehicle": 0 if q == "body_lead" else ds.sizes["vehicle"] - 1}


def _history(ds: xr.Dataset, q: str, se: bool = False) -> np.ndarray:
    var, sel = quantity_selection(ds, q)
    return ds[var.replace("variance", "variance_se") if se else var].sel(sel).values


def lag_comparison(mc_paths: Mapping[str, str], moment_paths: Mapping[str, str], exact_paths: Mapping[str, str],
                   out_path) -> xr.Dataset:
    """The comparison dataset, dims (case, quantity): max VAR by the three methods, the lag
    model's error lag / exact - 1, and the Monte Carlo's (MC - exact) / SE at the exact peak."""
    names = list(mc_paths)
    shape = (len(names), len(LAG_QUANTITIES))
    arr = {k: np.full(shape, np.nan) for k in ("mom", "exact", "mc", "se", "tau", "estimate")}
    units = []
    for i, name in enumerate(names):
        with xr.open_dataset(mc_paths[name]) as mc, xr.open_dataset(moment_paths[name]) as mo, \
                xr.open_dataset(exact_paths[name]) as ex:
            units.append(int(mc.attrs["vehicles_count"]))
            samples, seed = int(mc.attrs["samples"]), int(mc.attrs["seed"])
            for j, q in enumerate(LAG_QUANTITIES):
                if q == "body_last" and mc.sizes["vehicle"] == 1:
                    continue
                ve = _history(ex, q)
                if np.all(np.isnan(ve)):
                    continue
                k = int(np.nanargmax(ve))  # the Monte Carlo is compared where the exact variance peaks
                arr["mom"][i, j], arr["exact"][i, j] = np.nanmax(_history(mo, q)), ve[k]
                arr["mc"][i, j], arr["se"][i, j] = _history(mc, q)[k], _history(mc, q, se=True)[k]
                arr["tau"][i, j] = float(ex["tau"].values[k])
                arr["estimate"][i, j] = float(ex.attrs["error_estimate"])
    ds = xr.Dataset(
        {
            "max_var_moments": (("case", "quantity"), arr["mom"],
                                {"long_name": "max over tau of VAR, moment solver (the paper's lag model)",
                                 "units": "1"}),
            "max_var_exact": (("case", "quantity"), arr["exact"],
                              {"long_name": "max over tau of VAR, exact lags (pseudo-excitation)", "units": "1"}),
            "exact_error_estimate": (("case", "quantity"), arr["estimate"],
                                     {"long_name": "the exact-lag method's estimated relative error of max VAR",
                                      "units": "1"}),
            "tau_of_max": (("case", "quantity"), arr["tau"],
                           {"long_name": "tau of the exact-lag maximum", "units": "1"}),
            "var_mc": (("case", "quantity"), arr["mc"],
                       {"long_name": "exact-lag Monte Carlo VAR at tau_of_max", "units": "1"}),
            "var_mc_se": (("case", "quantity"), arr["se"],
                          {"long_name": "standard error of var_mc", "units": "1"}),
            "relative_difference": (("case", "quantity"), arr["mom"] / arr["exact"] - 1.0,
                                    {"long_name": "lag-model error of max VAR: lag model / exact lags - 1",
                                     "units": "1"}),
            "z_score": (("case", "quantity"), (arr["mc"] - arr["exact"]) / arr["se"],
                        {"long_name": "(Monte Carlo - exact lags) / SE at tau_of_max", "units": "1"}),
            "units_count": (("case",), np.array(units), {"long_name": "number of 2DOF units", "units": "1"}),
        },
        coords={"case": ("case", names, {"long_name": "case name"}),
                "quantity": ("quantity", list(LAG_QUANTITIES), {"long_name": "response"})},
    )
    stamp(ds, "verification-lag", "gwpaper verification: lag model vs exact lags", samples=samples, seed=seed)
    write_netcdf(ds, out_path)
    return ds


def exact_lag_check(exact_paths: Mapping[str, str], mc_paths: Mapping[str, str], cases: Mapping[str, dict],
                    out_path, points: int = 8000) -> xr.Dataset:
    """Table V5's dataset, dims (case, response): each beam response at its exact-lag peak,
    pseudo-excitation vs the time-domain convolution vs Monte Carlo. The convolution's adjoint
    runs at rtol 1e-8: within 1e-10 (relative) of rtol 1e-10 on these cases, at 0.6 of the cost."""
    from ...methods import convolution
    from ...methods.responses import response_rowset
    from ...model.case import load_case, output_times
    from ...model.system import model_from_case

    names = [n for n in exact_paths if not n.startswith("one_")]
    shape = (len(names), len(BEAM))
    arr = {k: np.full(shape, np.nan) for k in ("pem", "conv", "mc", "se", "tau")}
    for i, name in enumerate(names):
        case = load_case(cases[name])
        model, tau = model_from_case(case), output_times(case)
        rows = response_rowset(model, tau, case["beam"]["response_method"])
        with xr.open_dataset(exact_paths[name]) as ex, xr.open_dataset(mc_paths[name]) as mc:
            samples = int(mc.attrs["samples"])
            for j, q in enumerate(BEAM):
                v = ex["variance"].sel(response=q).values
                if np.all(np.isnan(v)):
                    continue
                k = int(np.nanargmax(v))
                r = rows.names.index(q)
                peak = float(ex["static_peak"].sel(response=q)) if q != "a_mid" else 1.0
                arr["pem"][i, j] = v[k]
                arr["conv"][i, j] = convolution.variance(model, rows.c[k, r], tau[k], points=points, rtol=1e-8)[0] / peak**2
                arr["mc"][i, j] = float(mc["variance"].sel(response=q).values[k])
                arr["se"][i, j] = float(mc["variance_se"].sel(response=q).values[k])
                arr["tau"][i, j] = tau[k]
    var = lambda key, text: (("case", "response"), arr[key], {"long_name": text, "units": "1"})
    ds = xr.Dataset(
        {
            "var_pseudo_excitation": var("pem", "exact-lag VAR at its peak, pseudo-excitation"),
            "var_convolution": var("conv", "exact-lag VAR at the same tau, time-domain convolution"),
            "var_mc": var("mc", "exact-lag VAR at the same tau, Monte Carlo"),
            "var_mc_se": var("se", "standard error of var_mc"),
            "tau_of_peak": var("tau", "tau of the pseudo-excitation peak"),
            "relative_difference": (("case", "response"), arr["conv"] / arr["pem"] - 1.0,
                                    {"long_name": "convolution / pseudo-excitation - 1", "units": "1"}),
            "z_score": (("case", "response"), (arr["mc"] - arr["pem"]) / arr["se"],
                        {"long_name": "(Monte Carlo - pseudo-excitation) / SE", "units": "1"}),
        },
        coords={"case": ("case", names, {"long_name": "case name"}),
                "response": ("response", list(BEAM), {"long_name": "beam response"})},
    )
    stamp(ds, "verification-exact-lag", "gwpaper verification: the exact-lag variance by three methods",
          samples=samples, convolution_points=points)
    write_netcdf(ds, out_path)
    return ds


def _examples(folder: Path) -> tuple[dict, dict, dict, dict]:
    """Small Monte Carlo, lag-model and exact-lag datasets of the one- and two-unit cases."""
    folder = Path(folder)
    mc, mom, ex, cases = {}, {}, {}, {}
    for k, (name, case) in enumerate(lag_cases({}).items()):
        if name in ("one_fv0.08", "two_fv0.08"):
            c = load_case(dict(case, output_points=31, beam={"modes": 2}))
            cases[name] = c
            mc[name] = write_netcdf(solve_case_montecarlo(c, 8, k, progress=False), folder / f"{name}.nc")
            mom[name] = write_netcdf(solve_case_moments(c), folder / f"{name}.moments.nc")
            exact = load_case({**c, "roughness": {**c["roughness"], "lag": "exact"}})
            ex[name] = write_netcdf(solve_case_moments(exact), folder / f"{name}.exact.nc")
    return mc, mom, ex, cases


def example_dataset(folder: Path) -> Path:
    mc, mom, ex, _ = _examples(folder)
    lag_comparison(mc, mom, ex, Path(folder) / "comparison.nc")
    return Path(folder) / "comparison.nc"


def example_check(folder: Path) -> Path:
    mc, _, ex, cases = _examples(folder)
    exact_lag_check(ex, mc, cases, Path(folder) / "exact_check.nc", points=1000)
    return Path(folder) / "exact_check.nc"


def _case_label(name: str) -> str:
    veh, fv = name.split("_fv")
    return f"{veh} unit{'s' if veh != 'one' else ''}, f_v = {fv}"


def table_lag(comparison_path, mc_paths: Mapping[str, str], moment_paths: Mapping[str, str],
              exact_paths: Mapping[str, str], cases: Mapping[str, dict], rule: str = "verification_lag_table") -> dict:
    """Table V1: max VAR per response, lag model vs exact lags (deterministic), and the
    Monte Carlo check at the exact peak (value, SE, (MC - exact) / SE)."""
    study = "verification_lag_model"
    rows = []
    with xr.open_dataset(comparison_path) as cmp:
        names = [str(c) for c in cmp["case"].values]
        present = np.isfinite(cmp["max_var_exact"].values)
        taus = cmp["tau_of_max"].values
    for i, name in enumerate(names):
        with xr.open_dataset(exact_paths[name]) as ex:
            sels = {q: quantity_selection(ex, q) for q in LAG_QUANTITIES}
        for j, q in enumerate(LAG_QUANTITIES):
            if not present[i, j]:
                continue
            var, sel = sels[q]
            at = {**sel, "tau": float(taus[i, j])}
            where = {"case": name, "quantity": q}
            cid = f"table-V1/{name}/{q}"
            c = cases.get(name)
            rows.append({"label": f"{_case_label(name)}: {RESPONSE_TEXT[q]}", "cells": [
                cell(f"{cid}/lag", moment_paths[name], var, sel, "max", ".5f", c, study, rule),
                cell(f"{cid}/exact", exact_paths[name], var, sel, "max", ".5f", c, study, rule),
                cell(f"{cid}/rel", comparison_path, "relative_difference", where, "value", "+.3f", c, study, rule),
                cell(f"{cid}/mc", mc_paths[name], var, at, "value", ".5f", c, study, rule),
                cell(f"{cid}/se", mc_paths[name], var.replace("variance", "variance_se"), at, "value", ".5f", c,
                     study, rule),
                cell(f"{cid}/z", comparison_path, "z_score", where, "value", "+.1f", c, study, rule),
            ]})
    with xr.open_dataset(comparison_path) as cmp:
        samples, seed = int(cmp.attrs["samples"]), int(cmp.attrs["seed"])
    return {
        "id": "table-V1",
        "title": "Lag-model error: maximum variance, the paper's lag model vs exact lags",
        "caption": ("Maximum over the passage of VAR of each response (DAF units squared; beam and body "
                    "accelerations in g^2). 'Lag model' is the paper's method: one first-order filter per unit, "
                    "the filters' white noises correlated at zero time lag only. 'Exact lags' runs every unit "
                    "over one profile with its true lag, solved deterministically by pseudo-excitation (error "
                    "below 1e-4); 'lag/exact - 1' is the lag model's error. The Monte Carlo with exact lags "
                    f"({samples} samples, seed {seed} and up) checks the exact values where they peak: its value, "
                    "its standard error and (MC - exact) / SE. One unit is the control: there the lag model is "
                    "exact."),
        "columns": ["case: response", "VAR lag model", "VAR exact lags", "lag/exact - 1", "VAR Monte Carlo",
                    "SE", "(MC - exact)/SE"],
        "rows": rows,
        "notes": [
            "f_v = 0.08 and 0.12 with l/L = 0.5 put the axle arrival rate f_a = 2 pi f_v / (l/L) near the "
            "first (1.01) and the second (1.51) beam frequency: the paper's Tables 3.2 and 3.3.",
        ],
    }


def table_check(check_path, exact_paths: Mapping[str, str], mc_paths: Mapping[str, str],
                cases: Mapping[str, dict], rule: str = "verification_exact_check") -> dict:
    """Table V5: the exact-lag variance by three methods at each beam response's peak."""
    study = "verification_lag_model"
    rows = []
    with xr.open_dataset(check_path) as chk:
        names = [str(c) for c in chk["case"].values]
        present = np.isfinite(chk["var_pseudo_excitation"].values)
        taus = chk["tau_of_peak"].values
        points = int(chk.attrs["convolution_points"])
    for i, name in enumerate(names):
        for j, q in enumerate(BEAM):
            if not present[i, j]:
                continue
            at = {"response": q, "tau": float(taus[i, j])}
            where = {"case": name, "response": q}
            cid = f"table-V5/{name}/{q}"
            c = cases.get(name)
            rows.append({"label": f"{_case_label(name)}: {RESPONSE_TEXT[q]}", "cells": [
                cell(f"{cid}/pe", exact_paths[name], "variance", {"response": q}, "max", ".6f", c, study, rule),
                cell(f"{cid}/conv", check_path, "var_convolution", where, "value", ".6f", c, study, rule),
                cell(f"{cid}/rel", check_path, "relative_difference", where, "value", "+.1e", c, study, rule),
                cell(f"{cid}/mc", mc_paths[name], "variance", at, "value", ".5f", c, study, rule),
                cell(f"{cid}/se", mc_paths[name], "variance_se", at, "value", ".5f", c, study, rule),
                cell(f"{cid}/z", check_path, "z_score", where, "value", "+.1f", c, study, rule),
            ]})
    return {
        "id": "table-V5",
        "title": "The exact-lag variance by three methods",
        "caption": ("Each beam response of the paper's two- and eight-unit cases at the time of its peak "
                    "variance: the pseudo-excitation method (the project's exact-lag solver), the time-domain "
                    "convolution of the exact-lag kernel (an adjoint DOP853 solution and the exact double "
                    f"integral of the profile covariance, {points} samples per unit of tau; it shares nothing "
                    "with the pseudo-excitation but the model) and the exact-lag Monte Carlo with its standard "
                    "error."),
        "columns": ["case: response", "VAR pseudo-excitation", "VAR convolution", "conv/PE - 1",
                    "VAR Monte Carlo", "SE", "(MC - PE)/SE"],
        "rows": rows,
        "notes": [],
    }
