"""Structures beyond the paper's beams (Table V7): unequal spans, a modal file, a changing speed.

- Unequal spans: the 20-25-20 m viaduct's frequencies, gwpaper's exact continuous beam
  (:func:`gwpaper.model.continuous.continuous_beam`, the transcendental equations of the
  spans) against an independent finite-element model written here (Hermite cubic
  Euler-Bernoulli elements, consistent mass, EI = mbar = L = 1, FE_PER_UNIT elements per
  unit length, scipy.linalg.eigh): f_i / f_1 and beta_1 L.
- A modal file: a single span (4 modes, xi = 0.02) written to a modal file (phi to phi''' at
  201 stations) and solved through the case key ``beam.modes_file`` against the built-in
  single span: two 2DOF units on a rough surface (the paper's lag model), the largest
  difference over tau and responses of E and VAR, relative to each response's peak.
- A changing speed: HSLM-A1 on the paper's two-span bridge (20 m, 7 Hz, 3 modes, xi = 0.01) by
  moving forces through gwpaper.solve (the physical ``acceleration_m_s2``), braking at
  1.5 m/s^2 from 240 km/h and accelerating at 1.5 m/s^2 from 200 km/h (both through the
  resonance f_1 D / 2 = 226.8 km/h), against the modal equations integrated in physical time
  (m_bar L (q'' + 2 xi omega q' + omega^2 q) = sum_j P phi(x_j(t)/L), x_j = V0 t + a t^2/2 -
  offset_j, DOP853 at rtol 1e-10 between the times an axle enters or leaves): the peak
  midspan deflection and deck acceleration while the train is on the bridge.
"""
from __future__ import annotations

import math
import tempfile
from pathlib import Path

import numpy as np
import scipy.linalg
import xarray as xr
from scipy.integrate import solve_ivp

from ...io.dataset import write_netcdf
from ...io.modal import write_modal_file
from ...model import trains
from ...model.beam import make_beam
from ...model.continuous import continuous_beam
from ...model.modal_file import modal_data_from_beam
from ...solver import solve
from .common import cell, stamp

VIADUCT_SPANS = (1.0, 1.25, 1.0)  # 20-25-20 m in units of the first span
FREQUENCY_MODES = 6
FE_PER_UNIT = 40
#: the modal-file check: a single span and two units on a rough surface
FILE_CASE = {"vehicles": {"count": 2, "length": 0.5}, "roughness": {"q0_L3": 1e-6, "dc_L": 2.5},
             "output_points": 201, "f_v": 0.08}
FILE_SPAN = {"span_m": 20.0, "mass_per_m_kg": 15000.0, "f1_hz": 7.0, "modes": 4, "damping": 0.02}
#: the changing-speed check: the design bridge and HSLM-A1, (V0 km/h, a m/s^2)
SPEED_BRIDGE = {"spans": 2, "span_m": 20.0, "f1_hz": 7.0, "mass_per_m_kg": 15000.0, "damping": 0.01}
SPEED_RUNS = {"braking": (240.0, -1.5), "accelerating": (200.0, 1.5)}
SPEED_TRAIN, SPEED_MODES = "HSLM-A1", 3


# ------------------------------------------------------------------------ unequal spans
def fe_model(spans, per_unit: int):
    """Hermite cubic Euler-Bernoulli elements, consistent mass (EI = mbar = 1, lengths in L),
    about ``per_unit`` per unit length, on point supports: (K, M) with the supports'
    deflections removed, the node positions and the index of each kept dof (w, theta)."""
    nodes = [0.0]
    for length in spans:
        n = max(2, int(round(per_unit * length)))
        nodes += list(nodes[-1] + length * np.arange(1, n + 1) / n)
    nodes = np.array(nodes)
    ndof = 2 * len(nodes)
    K, M = np.zeros((ndof, ndof)), np.zeros((ndof, ndof))
    for e in range(len(nodes) - 1):
        h = nodes[e + 1] - nodes[e]
        k = np.array([[12, 6 * h, -12, 6 * h], [6 * h, 4 * h * h, -6 * h, 2 * h * h],
                      [-12, -6 * h, 12, -6 * h], [6 * h, 2 * h * h, -6 * h, 4 * h * h]]) / h**3
        m = h / 420 * np.array([[156, 22 * h, 54, -13 * h], [22 * h, 4 * h * h, 13 * h, -3 * h * h],
                                [54, 13 * h, 156, -22 * h], [-13 * h, -3 * h * h, -22 * h, 4 * h * h]])
        K[2 * e:2 * e + 4, 2 * e:2 * e + 4] += k
        M[2 * e:2 * e + 4, 2 * e:2 * e + 4] += m
    supports = np.concatenate([[0.0], np.cumsum(spans)])
    keep = np.setdiff1d(np.arange(ndof), [2 * int(np.argmin(abs(nodes - s))) for s in supports])
    return K[np.ix_(keep, keep)], M[np.ix_(keep, keep)], nodes, keep


def fe_frequencies(spans, per_unit: int, count: int) -> np.ndarray:
    """beta_i L (omega_i = (beta_i L)^2 with EI = mbar = L = 1) of the lowest ``count`` modes of
    :func:`fe_model`."""
    K, M, _, _ = fe_model(spans, per_unit)
    w2 = scipy.linalg.eigh(K, M, eigvals_only=True, subset_by_index=[0, count - 1])
    return np.sqrt(np.sqrt(w2))


# --------------------------------------------------------------------------- modal file
def modal_file_differences(folder: Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(largest |file - built-in| / peak over tau and responses, the largest peak of the
    built-in, that of the file) for E and VAR of every response, beam and vehicles (module
    docstring)."""
    s = FILE_SPAN
    data = modal_data_from_beam(make_beam(1, s["modes"], s["damping"]), s["span_m"], s["mass_per_m_kg"], s["f1_hz"],
                                200, derivatives=3)
    path = write_modal_file(Path(folder) / "span.nc", data)
    builtin = solve({**FILE_CASE, "beam": {"spans": 1, "modes": s["modes"], "damping": s["damping"],
                                           "static_peak": "modes"}})
    filed = solve({**FILE_CASE, "beam": {"modes_file": str(path), "reference_mass_kg": s["mass_per_m_kg"] * s["span_m"],
                                         "static_peak": "modes"}})
    diff, peak, peak_file = np.zeros(2), np.zeros(2), np.zeros(2)
    for k, stat in enumerate(("mean", "variance")):
        for var in (stat, f"body_acc_{stat}", f"contact_force_{stat}"):
            a, b = filed[var].values, builtin[var].values
            rows = ~np.isnan(b).all(axis=-1)  # M_sup: no interior support
            a, b = a[rows], b[rows]
            scale = np.abs(b).max(axis=-1, keepdims=True)
            diff[k] = max(diff[k], float(np.max(np.abs(a - b) / np.where(scale > 0, scale, 1.0))))
            peak[k] = max(peak[k], float(scale.max()))
            peak_file[k] = max(peak_file[k], float(np.abs(a).max()))
    return diff, peak, peak_file


# ------------------------------------------------------------------------- changing speed
def physical_time_peaks(V0: float, a: float, until: float) -> tuple[float, float]:
    """(peak |v(L/2)| in m, peak |a(L/2)| in m/s^2) up to t = ``until`` s of HSLM-A1 on
    SPEED_BRIDGE by the modal equations in physical time (module docstring)."""
    b = SPEED_BRIDGE
    L, mL, w1, xi = b["span_m"], b["mass_per_m_kg"] * b["span_m"], 2.0 * math.pi * b["f1_hz"], b["damping"]
    beam = make_beam(b["spans"], SPEED_MODES, xi)
    train = trains.hslm(SPEED_TRAIN)
    offsets, P = np.array(train.offsets_m, dtype=float), float(train.axle_load_n)
    omega, n = beam.frequencies * w1, SPEED_MODES
    force = lambda t: P * beam.shapes(((V0 * t + 0.5 * a * t**2) - offsets) / L).sum(axis=1) / mL
    rhs = lambda t, s: np.concatenate([s[n:], force(t) - 2.0 * xi * omega * s[n:] - omega**2 * s[:n]])
    when = lambda x: 2.0 * x / (V0 + np.sqrt(V0**2 + 2.0 * a * x))  # lead axle at x m: the root reached first
    marks = np.unique(np.concatenate([when(offsets), when(offsets + beam.length * L)]))
    knots = np.unique(np.append(marks[marks < until], until))
    state, t0, v_peak, a_peak = np.zeros(2 * n), 0.0, 0.0, 0.0
    mid = beam.shapes(np.array(0.5))
    period = 2.0 * math.pi / float(omega.max())
    for t1 in knots[knots > 0.0]:
        sol = solve_ivp(rhs, (t0, t1), state, method="DOP853", rtol=1e-10, atol=1e-14, dense_output=True)
        t = np.linspace(t0, t1, max(3, int((t1 - t0) / period * 400)))
        S = sol.sol(t)
        acc = np.stack([force(s) for s in t], axis=1) - 2.0 * xi * omega[:, None] * S[n:] - (omega**2)[:, None] * S[:n]
        v_peak = max(v_peak, float(np.abs(mid @ S[:n]).max()))
        a_peak = max(a_peak, float(np.abs(mid @ acc).max()))
        state, t0 = sol.y[:, -1], t1
    return v_peak, a_peak


def speed_peaks(V0_kmh: float, a: float) -> tuple[np.ndarray, np.ndarray]:
    """([engine, reference] peak |v(L/2)| (m), the same for |a(L/2)| (m/s^2)): gwpaper.solve's
    moving forces (each peak refined by the parabola through its neighbours) and
    :func:`physical_time_peaks` over the same time."""
    from ..design import refined_max

    case = {"bridge": dict(SPEED_BRIDGE), "vehicle": {"train": SPEED_TRAIN, "model": "forces"}, "speed_kmh": V0_kmh,
            "acceleration_m_s2": a, "roughness": {"spectrum": "fra:6"}, "modes": SPEED_MODES}
    ds = solve(case)
    L = SPEED_BRIDGE["span_m"]
    v = ds["mean"].sel(response="v_mid").values * float(ds["static_peak"].sel(response="v_mid")) * L
    acc = ds["a_mid_si_mean"].values
    engine = [max(refined_max(x), refined_max(-x)) for x in (v, acc)]
    ref = physical_time_peaks(V0_kmh / 3.6, a, float(ds["elapsed"].values[-1]))
    return np.array([engine[0], ref[0]]), np.array([engine[1], ref[1]])


# ------------------------------------------------------------------------------ the study
def structures_study(out_path, per_unit: int = FE_PER_UNIT, runs=tuple(SPEED_RUNS)) -> xr.Dataset:
    """The three checks (module docstring) into one dataset (kind verification-structures)."""
    exact = continuous_beam(list(VIADUCT_SPANS), FREQUENCY_MODES)
    beta_exact = exact.beta1_L * np.sqrt(exact.frequencies)
    beta_fe = fe_frequencies(VIADUCT_SPANS, per_unit, FREQUENCY_MODES)
    with tempfile.TemporaryDirectory() as tmp:
        file_diff, file_peak, file_peak_file = modal_file_differences(Path(tmp))
    peaks = np.array([np.stack(speed_peaks(*SPEED_RUNS[r])) for r in runs])  # (run, quantity, [engine, reference])
    one = {"units": "1"}
    ds = xr.Dataset(
        {
            "frequency_ratio_exact": (("mode",), exact.frequencies,
                                      {**one, "long_name": "f_i / f_1, exact continuous beam (gwpaper)"}),
            "frequency_ratio_fe": (("mode",), (beta_fe / beta_fe[0]) ** 2,
                                   {**one, "long_name": "f_i / f_1, Hermite cubic finite elements"}),
            "beta_L_exact": (("mode",), beta_exact, {**one, "long_name": "beta_i L, exact continuous beam (gwpaper)"}),
            "beta_L_fe": (("mode",), beta_fe, {**one, "long_name": "beta_i L, Hermite cubic finite elements"}),
            "frequency_relative_error": (("mode",), (beta_exact / beta_fe) ** 2 - 1.0,
                                         {**one, "long_name": "omega_i exact / omega_i finite elements - 1"}),
            "modal_file_difference": (("statistic",), file_diff,
                                      {**one, "long_name": "largest |modal file - built-in| / peak over tau and "
                                                           "responses (single span through beam.modes_file)"}),
            "modal_file_peak": (("statistic",), file_peak,
                                {**one, "long_name": "largest peak of the built-in single span's responses"}),
            "modal_file_peak_file": (("statistic",), file_peak_file,
                                     {**one, "long_name": "largest peak of the modal file's responses"}),
            "peak_engine": (("run", "quantity"), peaks[:, :, 0],
                            {"units": "1", "long_name": "peak of the moving-force engine (gwpaper.solve), SI value "
                                                        "in the quantity's unit (m, m s-2)"}),
            "peak_reference": (("run", "quantity"), peaks[:, :, 1],
                               {"units": "1", "long_name": "peak of the modal equations integrated in physical "
                                                           "time, SI value in the quantity's unit (m, m s-2)"}),
            "peak_relative_error": (("run", "quantity"), peaks[:, :, 0] / peaks[:, :, 1] - 1.0,
                                    {**one, "long_name": "engine / physical-time integration - 1"}),
        },
        coords={"mode": ("mode", np.arange(1, FREQUENCY_MODES + 1), {"long_name": "mode number", "units": "1"}),
                "statistic": ("statistic", ["mean", "variance"]),
                "run": ("run", list(runs)),
                "quantity": ("quantity", ["v_mid", "a_mid"])},
    )
    stamp(ds, "verification-structures", "gwpaper verification: unequal spans, a modal file, a changing speed",
          viaduct_spans=list(VIADUCT_SPANS), fe_elements_per_unit=per_unit, file_case=FILE_CASE, file_span=FILE_SPAN,
          speed_bridge=SPEED_BRIDGE, speed_train=SPEED_TRAIN,
          speed_runs={r: list(SPEED_RUNS[r]) for r in runs})
    write_netcdf(ds, out_path)
    return ds


def example_dataset(folder: Path) -> Path:
    structures_study(Path(folder) / "structures.nc", per_unit=10, runs=("braking",))
    return Path(folder) / "structures.nc"


def table_structures(path, rule: str = "verification_structures") -> dict:
    """Table V7: each check's reference, gwpaper's value and their relative difference."""
    study = "verification_structures"
    rows = []
    with xr.open_dataset(path) as ds:
        modes = [int(m) for m in ds["mode"].values]
        runs = [str(r) for r in ds["run"].values]
    for m in modes:
        sel = {"mode": m}
        rows.append({"label": f"20-25-20 m: f_{m}/f_1", "cells": [
            cell(f"table-V7/mode{m}/fe", path, "frequency_ratio_fe", sel, "value", ".6f", None, study, rule),
            cell(f"table-V7/mode{m}/exact", path, "frequency_ratio_exact", sel, "value", ".6f", None, study, rule),
            cell(f"table-V7/mode{m}/err", path, "frequency_relative_error", sel, "value", ".1e", None, study, rule)]})
    for stat in ("mean", "variance"):
        sel = {"statistic": stat}
        rows.append({"label": f"modal file vs built-in span: {stat}", "cells": [
            cell(f"table-V7/file/{stat}/peak", path, "modal_file_peak", sel, "value", ".4f", None, study, rule),
            cell(f"table-V7/file/{stat}/file", path, "modal_file_peak_file", sel, "value", ".4f", None, study, rule),
            cell(f"table-V7/file/{stat}/err", path, "modal_file_difference", sel, "value", ".1e", None, study, rule)]})
    text = {"v_mid": "peak v(0.5L) (m)", "a_mid": "peak deck acceleration (m/s^2)"}
    for r in runs:
        for q in ("v_mid", "a_mid"):
            sel, fmt = {"run": r, "quantity": q}, (".4e" if q == "v_mid" else ".4f")
            rows.append({"label": f"HSLM-A1 {r}: {text[q]}", "cells": [
                cell(f"table-V7/{r}/{q}/reference", path, "peak_reference", sel, "value", fmt, None, study, rule),
                cell(f"table-V7/{r}/{q}/engine", path, "peak_engine", sel, "value", fmt, None, study, rule),
                cell(f"table-V7/{r}/{q}/err", path, "peak_relative_error", sel, "value", ".1e", None, study, rule)]})
    return {
        "id": "table-V7",
        "title": "Structures: unequal spans, a modal file and a changing speed against independent references",
        "caption": ("The 20-25-20 m three-span beam's frequency ratios: independent Hermite cubic finite elements "
                    f"({FE_PER_UNIT} per 20 m) against gwpaper's exact continuous beam. A single span written to a "
                    "modal file and solved through beam.modes_file against the built-in span (two units, rough "
                    "surface): the largest peak of E or VAR (DAF, g, unit weight) of each, and the largest difference of E or VAR over "
                    "tau and responses relative to each response's peak. HSLM-A1 on the paper's bridge by moving "
                    "forces, braking at 1.5 m/s^2 from 240 km/h and accelerating at 1.5 m/s^2 from 200 km/h: the "
                    "modal equations integrated in physical time against gwpaper.solve."),
        "columns": ["check", "reference", "gwpaper", "rel. difference"],
        "rows": rows,
        "notes": ["Frequency rows: the rel. difference is omega_i exact / omega_i finite elements - 1 (the finite "
                  "elements lie above the exact frequencies and converge to them as h^4: the differences are theirs).",
                  "Modal-file rows: the largest difference over tau and responses relative to each response's peak."],
    }
