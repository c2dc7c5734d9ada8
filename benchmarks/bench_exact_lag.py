"""Benchmark: the exact-lag solve (pseudo-excitation) against the lag-model solve and Monte Carlo.

    python benchmarks/bench_exact_lag.py [--runs 5] [--samples 2000] [--json out.json]

The paper's eight-unit case (6 modes, f_v = 0.08 and 0.12, default 1001 output
points), in one process:

- ``lag``: ``gwpaper.solve(case)``, the paper's lag model (mean + Lyapunov covariance,
  responses, static peaks, dataset);
- ``exact``: ``gwpaper.solve`` of the same case with ``roughness.lag: exact`` (the same
  mean, the pseudo-excitation variance, the same responses and dataset);
- ``mc``: ``gwpaper.solve(case, method="montecarlo")`` with ``--samples`` samples.

Timing: medians of ``--runs`` alternating runs (the order flips each round) and their
ratio. Accuracy: the largest relative error of max VAR over every response (five beam
responses, body acceleration and contact force of every unit) against a reference
summed to 1e-7 (``solver.exact_lag_rtol``); the beam responses of the reference are
checked in turn against the independent time-domain convolution
(:mod:`gwpaper.methods.convolution`), each at its own peak. Monte Carlo at the same
error: its relative standard error of max VAR is measured at ``--samples`` and falls
like 1/sqrt(N), so the samples for the exact solve's error are
N = samples (SE / error)^2 and the time scales with N (the MC cost is linear in the
samples; the extrapolation is stated, not run).

The last line reads
``exact/lag: X.XXx (max Y.YYx) at max rel error VAR a.ae-b; MC at the same error: Z.Ze+Nx slower``.
"""
from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse
import json
import statistics
import time

import numpy as np

import gwpaper
from gwpaper.methods import convolution
from gwpaper.methods.exact_lag import solve_exact_lag
from gwpaper.methods.responses import response_rowset
from gwpaper.model.case import load_case, output_times
from gwpaper.model.system import model_from_case

EIGHT = {"count": 8, "length": 0.5, "mu": 0.05, "eta": 0.025, "f_k1": 0.025, "f_k2": 0.10, "f_c": 0.005}
SPEEDS = (0.08, 0.12)


def peaks(ds) -> np.ndarray:
    beam = ds["variance"].max("tau").values
    veh = [ds[f"{q}_variance"].max("tau").values for q in ("body_acc", "contact_force")]
    return np.concatenate([beam[np.isfinite(beam)], *veh])


def timed(fn, *args, **kw):
    t = time.perf_counter()
    out = fn(*args, **kw)
    return time.perf_counter() - t, out


def alternate(first, second, runs: int):
    """``gwpaper.solve`` of two cases in ``runs`` rounds, the order flipping every round:
    the two lists of wall times and the last dataset of each."""
    times, last = ([], []), [None, None]
    for r in range(runs):
        for i in ((0, 1) if r % 2 == 0 else (1, 0)):
            dt, last[i] = timed(gwpaper.solve, (first, second)[i])
            times[i].append(dt)
    return times, last


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--samples", type=int, default=2000)
    ap.add_argument("--json", type=str, default=None)
    args = ap.parse_args()
    rows_out = []
    for f_v in SPEEDS:
        lag_case = {"vehicles": EIGHT, "f_v": f_v}
        ex_case = {**lag_case, "roughness": {"lag": "exact"}}
        (t_lag, t_ex), (_, exact) = alternate(lag_case, ex_case, args.runs)
        ref = gwpaper.solve({**ex_case, "solver": {"exact_lag_rtol": 1e-7}})
        err = float(np.max(np.abs(peaks(exact) / peaks(ref) - 1.0)))
        # the reference against the independent convolution, each beam response at its peak
        case = load_case(ex_case)
        model, tau = model_from_case(case), output_times(case)
        rows = response_rowset(model, tau)
        res = solve_exact_lag(model, tau, rows.c, tolerance=1e-7)
        conv = 0.0
        for i, name in enumerate(rows.names):
            if isinstance(name, str):
                k = int(np.argmax(res.variance[:, i]))
                conv = max(conv, abs(res.variance[k, i] / convolution.variance(model, rows.c[k, i], tau[k])[0] - 1))
        dt_mc, mc = timed(gwpaper.solve, lag_case, method="montecarlo", samples=args.samples, seed=1)
        v, se = mc["variance"].values, mc["variance_se"].values
        at = [(i, int(np.nanargmax(v[i]))) for i in range(len(v)) if np.isfinite(v[i]).any()]
        rel_se = max(float(se[i, k] / v[i, k]) for i, k in at)  # each beam response at its peak
        samples_needed = args.samples * (rel_se / max(err, 1e-12)) ** 2
        mc_time = dt_mc * samples_needed / args.samples
        m_lag, m_ex = statistics.median(t_lag), statistics.median(t_ex)
        row = {"f_v": f_v, "lag_s": m_lag, "exact_s": m_ex, "ratio": m_ex / m_lag,
               "ratio_max": max(b / a for a, b in zip(t_lag, t_ex)), "error": err, "reference_vs_convolution": conv,
               "frequencies": int(exact.attrs["exact_lag_frequencies"]), "error_estimate": float(exact.attrs["error_estimate"]),
               "mc_samples": args.samples, "mc_s": dt_mc, "mc_rel_se": rel_se, "mc_samples_at_same_error": samples_needed,
               "mc_vs_exact": mc_time / m_ex}
        rows_out.append(row)
        print(f"eight units, 6 modes, f_v={f_v:.2f}: lag {m_lag:.3f} s, exact {m_ex:.3f} s ({row['ratio']:.2f}x, "
              f"{row['frequencies']} frequencies), error of max VAR {err:.1e} (estimate {row['error_estimate']:.1e}; "
              f"reference vs convolution {conv:.1e}); MC {args.samples} samples {dt_mc:.1f} s, SE/VAR {rel_se:.1e}, "
              f"{samples_needed:.2e} samples for the same error: {row['mc_vs_exact']:.1e}x the exact solve")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows_out, f, indent=1)
    ratio = statistics.median(r["ratio"] for r in rows_out)
    print(f"exact/lag: {ratio:.2f}x (max {max(r['ratio'] for r in rows_out):.2f}x) at max rel error VAR "
          f"{max(r['error'] for r in rows_out):.1e}; MC at the same error: "
          f"{min(r['mc_vs_exact'] for r in rows_out):.1e}x slower")


if __name__ == "__main__":
    main()
