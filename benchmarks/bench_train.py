"""Benchmark: a 16-coach train (72 axles) at one speed against the paper's eight-unit case,
both with exact lags, in one process.

    python benchmarks/bench_train.py [--runs 3] [--modes 6] [--json out.json]

- ``eight``: ``gwpaper.solve`` of the paper's eight-unit case (Ch. 3: eight units over
  l/L = 0.5, 6 modes, f_v = 0.08) with ``roughness.lag: exact`` (every unit tracked, the
  solver's defaults: max_step 0.004, exact_lag_rtol 1e-4, 1001 outputs);
- ``train``: ``gwpaper.solve`` of a physical case file: a conventional 16-coach train,
  two power cars (axles at 0, 3, 14, 17 m) and 16 coaches of 25 m with two bogies each
  (bogie centres 17.5 m apart, axle spacing 2.5 m), 72 axles of 170 kN with the HSLM
  suspension per axle (gwpaper.model.trains), 436 m from the first axle to the last, at 250 km/h (f_v = 0.079) on the
  paper's 20 m / 7 Hz two-span bridge (15 t/m) and FRA class 6 track, with a physical
  case's defaults (gwpaper.model.physical): exact lags, units tracked only on the bridge,
  max_step 0.008, exact-lag tolerance 3e-3, >= 8 outputs per period of the fastest mode
  (4141 here), SI values.

Timing: medians of ``--runs`` alternating runs (the order flips each round), their ratio.
Accuracy of the train case: its peaks (deck acceleration E + 3 sigma in m/s^2, the midspan
deflection's peak variance) against a reference solved with the tolerance 1e-4, a quarter
of the step and twice the outputs.

The last line reads ``train/eight: X.XXx (72 axles, 250 km/h, M modes; limit 5x) at ...``.
"""
from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse
import json
import statistics

import numpy as np

import gwpaper
from gwpaper.model.trains import DEFAULT_SUSPENSION

from bench_exact_lag import EIGHT as EIGHT_UNITS, alternate  # the paper's eight units, one timer

EIGHT = {"vehicles": EIGHT_UNITS, "f_v": 0.08, "roughness": {"lag": "exact"}}


def sixteen_coaches() -> list[float]:
    """Axle offsets (m): power car, 16 coaches of 25 m (bogie centres 17.5 m, axles 2.5 m), power car."""
    axles = [0.0, 3.0, 14.0, 17.0]
    start = 17.0 + 3.525 + 1.25  # first coach's first bogie centre (the HSLM power-car gap)
    for c in range(16):
        for centre in (start + 25.0 * c, start + 25.0 * c + 17.5):
            axles += [centre - 1.25, centre + 1.25]
    last = axles[-1] + 3.525
    return axles + [last, last + 3.0, last + 14.0, last + 17.0]


def train_case(modes: int, **solver) -> dict:
    wheel = DEFAULT_SUSPENSION["wheel_mass_kg"]
    units = [{"offset_m": x, "body_mass_kg": 170e3 / 9.81 - wheel, **DEFAULT_SUSPENSION} for x in sixteen_coaches()]
    return {"bridge": {"spans": 2, "span_m": 20.0, "f1_hz": 7.0, "mass_per_m_kg": 15000.0, "damping": 0.01},
            "vehicle": {"units": units}, "speed_kmh": 250.0, "roughness": {"spectrum": "fra:6"}, "modes": modes,
            **({"solver": solver} if solver else {})}


def peaks(ds) -> tuple[float, float]:
    a = np.abs(ds["a_mid_si_mean"].values) + 3.0 * ds["a_mid_si_std"].values
    return float(np.max(a)), float(ds["variance"].sel(response="v_mid").max())


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--modes", type=int, default=6)
    ap.add_argument("--json", type=str, default=None)
    args = ap.parse_args()
    train = train_case(args.modes)
    (t_eight, t_train), (_, ds) = alternate(EIGHT, train, args.runs)
    eight, trn = statistics.median(t_eight), statistics.median(t_train)
    axles = ds.sizes["vehicle"]
    print(f"eight units, exact lags: median {eight:.3f} s of {args.runs}")
    print(f"train ({axles} axles, {ds.attrs['vehicles_length'] * 20:.1f} m, {ds.sizes['tau']} outputs, "
          f"{ds.attrs['exact_lag_frequencies']} frequencies, error estimate {ds.attrs['error_estimate']:.1e}): "
          f"median {trn:.3f} s")
    ref = gwpaper.solve(train_case(args.modes, exact_lag_rtol=1e-4, max_step=0.002,
                                   output_points=2 * ds.sizes["tau"] - 1))
    (d, v), (d_ref, v_ref) = peaks(ds), peaks(ref)
    err_d, err_v = abs(d / d_ref - 1), abs(v / v_ref - 1)
    print(f"train peaks: deck E + 3 sigma {d:.4g} m/s^2 (reference {d_ref:.4g}), max VAR v(0.5L) {v:.4g} "
          f"(reference {v_ref:.4g})")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"eight_s": t_eight, "train_s": t_train, "axles": axles, "modes": args.modes,
                       "ratio": trn / eight, "error_deck": err_d, "error_var": err_v}, fh, indent=1)
    print(f"train/eight: {trn / eight:.2f}x ({axles} axles, 250 km/h, {args.modes} modes; limit 5x) at rel. error "
          f"{max(err_d, err_v):.1e} of the peaks against a tight reference")


if __name__ == "__main__":
    main()
