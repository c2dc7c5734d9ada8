"""Benchmark: the project's moment solver against a naive baseline.

    /opt/gwenv/bin/python benchmarks/bench_solver.py [--runs 5] [--json out.json]

One process solves the paper's cases (two units with 6 modes; eight units with 6 and
with 12 modes; f_v = 0.08 and 0.12; default 1001 output points) with

- the project: :func:`gwpaper.methods.moments.solve_moments` (integrator "magnus", default
  ``max_step``; its PSD check included), and
- the baseline written here: scipy ``solve_ivp`` (DOP853, rtol 1e-8, atol scaled like
  the project's reference) on the mean and the full flattened covariance, integrated
  straight through the events, with A(tau), C and G assembled from scratch at every
  right-hand-side call.

Timing: ``--runs`` alternating runs of each (the order flips every round), median wall
time of each and the ratio of the medians. Peak memory: ``tracemalloc`` peak of one
extra, untimed run of each (numpy reports its buffers to tracemalloc). ``exps``: the
matrix exponentials the project's solver computes for the case (one per step would be
``steps``). The last block times the speeds of one vehicle solved together
(:func:`gwpaper.methods.moments.solve_moments_batch`), per case.

Accuracy: both results go through the project's response code
(:func:`gwpaper.methods.responses.beam_responses`, :func:`~gwpaper.methods.responses.vehicle_responses`),
and for every response (five beam responses; body acceleration and contact force of
every unit) the maxima over tau of E and VAR are compared with a reference:
``|max E - max E_ref| / max |E_ref|`` and ``|max VAR - max VAR_ref| / max VAR_ref``;
the table gives the largest over all responses. The reference is the project's ``ode``
integrator (DOP853 on the upper triangle of P, cut at the events) at rtol 1e-11; a
second reference, Magnus with max_step / 10, must agree with it (column ``ref-ref``),
which shows the reference is converged.

End to end: ``gwpaper.solve`` of the eight-unit case (6 modes, f_v = 0.12, 1001 outputs:
case validation, the resource estimate, the moments with their error estimate (the
rerun at twice the step, :mod:`gwpaper.methods.accuracy`), the responses, the static
peaks and the dataset) against the same baseline, alternating in one process; the
split of its time (the solve proper, the error estimate's rerun, the rest) comes from
the same runs without the rerun. The line after it is the floor of the algorithm on this
machine: the matrix products the solve computes, counted as it runs, at the rate this
process measures for one product of their size (:func:`product_floor`).

The last lines read
``median speedup: X.Xx (min Y.Yx) at max rel error E a.ae-b, VAR c.ce-d``
(median and minimum over the cases of the speed-up of the moment solver, largest error
of the project's solver over all cases and responses) and
``end to end (eight units, 6 modes, f_v 0.12): gwpaper.solve A ms, baseline B s: R.Rx``.
"""
from __future__ import annotations

import os

# Small matrices (22..65 states): BLAS threads only add synchronisation, and on a busy
# 2-core machine they slow both solvers down several times. Export another value to
# override (it must be set before numpy is imported).
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse
import json
import platform
import statistics
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

from gwpaper.methods.magnus import event_times, fine_grid, frame
from gwpaper.methods.moments import integrate_magnus, solve_moments, solve_moments_batch
from gwpaper.methods.ode import integrate_ode
from gwpaper.methods.propagators import Propagators
from gwpaper.methods.responses import beam_responses, vehicle_responses
from gwpaper.methods.state import Moments, initial_covariance
from gwpaper.model.case import load_case, output_times
from gwpaper.model.system import model_from_case

#: the project's reading of the paper's eight-unit vehicle (same totals, same unit frequencies)
EIGHT = {"count": 8, "length": 0.5, "mu": 0.05, "eta": 0.025, "f_k1": 0.025, "f_k2": 0.10, "f_c": 0.005}
VEHICLES = {
    "two units, 6 modes": {"beam": {"modes": 6}},
    "eight units, 6 modes": {"vehicles": EIGHT, "beam": {"modes": 6}},
    "eight units, 12 modes": {"vehicles": EIGHT, "beam": {"modes": 12}},
}
SPEEDS = (0.08, 0.12)
BASELINE_RTOL = 1e-8
REFERENCE_RTOL = 1e-11


def cases() -> list[tuple[str, dict]]:
    return [(f"{name}, f_v={f_v:.2f}", load_case({**over, "f_v": f_v}))
            for name, over in VEHICLES.items() for f_v in SPEEDS]


# --------------------------------------------------------------------------- baseline
def baseline(model, tau: np.ndarray, approach: str = "smooth", rtol: float = BASELINE_RTOL) -> Moments:
    """Naive: DOP853 on [m, vec(P)] (full n x n), everything rebuilt at every call."""
    n = model.size

    def rhs(t, x):
        A = model.state_matrix(np.array(t))  # constant part rebuilt too (A0=None)
        C = model.forcing()
        G = model.noise_matrix()
        P = x[n:].reshape(n, n)
        return np.concatenate([A @ x[:n] + C, (A @ P + P @ A.T + G).ravel()])

    m0 = model.initial_mean()
    P0 = initial_covariance(model, approach)
    x0 = np.concatenate([m0, P0.ravel()])
    # absolute tolerances scaled like the project's reference integrator
    atol_m = rtol * 1e-3 * max(np.max(np.abs(m0)), 1e-300)
    atol_P = rtol * 1e-3 * max(np.max(np.abs(P0)), model.q0_L3 / (2 * model.dc_L), 1e-300)
    atol = np.concatenate([np.full(n, atol_m), np.full(n * n, atol_P)])
    sol = solve_ivp(rhs, (tau[0], tau[-1]), x0, method="DOP853", rtol=rtol, atol=atol, t_eval=tau)
    if not sol.success:
        raise RuntimeError(f"baseline failed: {sol.message}")
    P = sol.y[n:].T.reshape(len(tau), n, n)
    return Moments(tau=tau, mean=sol.y[:n].T.copy(), covariance=0.5 * (P + np.swapaxes(P, 1, 2)))


def project(model, tau: np.ndarray) -> Moments:
    return solve_moments(model, tau)


# --------------------------------------------------------------------------- accuracy
def maxima(model, moments: Moments) -> dict[str, tuple[float, float, float]]:
    """Per response: (max E, max |E|, max VAR) over tau."""
    out = {}
    for name, r in beam_responses(model, moments).items():
        if np.all(np.isnan(r["mean"])):
            continue
        out[name] = (float(np.max(r["mean"])), float(np.max(np.abs(r["mean"]))), float(np.max(r["variance"])))
    for name, rm in vehicle_responses(model, moments).items():
        for j in range(rm.mean.shape[0]):
            out[f"{name}[{j}]"] = (float(np.max(rm.mean[j])), float(np.max(np.abs(rm.mean[j]))),
                                   float(np.max(rm.variance[j])))
    return out


def errors(test: dict, ref: dict) -> tuple[float, float]:
    """Largest relative error of max E (scaled by max |E_ref|) and of max VAR."""
    e = max(abs(test[k][0] - ref[k][0]) / ref[k][1] for k in ref)
    v = max(abs(test[k][2] - ref[k][2]) / ref[k][2] for k in ref if ref[k][2] > 0)
    return e, v


# --------------------------------------------------------------------------- measurement
def wall(fn, *args) -> float:
    t = time.perf_counter()
    fn(*args)
    return time.perf_counter() - t


def peak_memory(fn, *args) -> float:
    """tracemalloc peak (MB) of one call."""
    tracemalloc.start()
    try:
        fn(*args)
        return tracemalloc.get_traced_memory()[1] / 2**20
    finally:
        tracemalloc.stop()


def exponentials(model, tau: np.ndarray, max_step: float) -> int:
    """Matrix exponentials the project's solver computes (interpolation nodes and the
    steps at events), against one per step for a step-by-step exponential integrator."""
    events = event_times(model)
    grid, _ = fine_grid(tau, events, max_step)
    return Propagators([frame(model)], grid, events).exponentials


def bench_case(label: str, case: dict, runs: int) -> dict:
    model = model_from_case(case)
    tau = output_times(case)
    project(model, tau)  # warm-up (imports, caches)
    t_proj, t_base = [], []
    base_result = None
    for r in range(runs):
        order = (0, 1) if r % 2 == 0 else (1, 0)
        for which in order:
            if which == 0:
                t_proj.append(wall(project, model, tau))
            else:
                t = time.perf_counter()
                base_result = baseline(model, tau)
                t_base.append(time.perf_counter() - t)
    mem_proj = peak_memory(project, model, tau)
    mem_base = peak_memory(baseline, model, tau)

    m0, P0 = model.initial_mean(), initial_covariance(model, case["approach"])
    ref_ode = integrate_ode(model, tau, m0, P0, rtol=REFERENCE_RTOL)
    ref_fine = integrate_magnus(model, tau, m0, P0, max_step=case["solver"]["max_step"] / 10)
    ref = maxima(model, ref_ode)
    e_proj, v_proj = errors(maxima(model, project(model, tau)), ref)
    e_base, v_base = errors(maxima(model, base_result), ref)
    e_ref, v_ref = errors(maxima(model, ref_fine), ref)
    med_p, med_b = statistics.median(t_proj), statistics.median(t_base)
    return {
        "case": label, "states": model.size, "steps": len(tau) - 1, "runs": runs,
        "exponentials": exponentials(model, tau, case["solver"]["max_step"]),
        "project_s": med_p, "baseline_s": med_b, "speedup": med_b / med_p,
        "project_runs_s": t_proj, "baseline_runs_s": t_base,
        "project_peak_MB": mem_proj, "baseline_peak_MB": mem_base,
        "project_err_E": e_proj, "project_err_VAR": v_proj,
        "baseline_err_E": e_base, "baseline_err_VAR": v_base,
        "reference_agreement_E": e_ref, "reference_agreement_VAR": v_ref,
    }


def bench_batched(runs: int) -> list[dict]:
    """Per-case time when the f_v cases of one vehicle are solved together."""
    out = []
    for name, over in VEHICLES.items():
        cs = [load_case({**over, "f_v": f_v}) for f_v in SPEEDS]
        models = [model_from_case(c) for c in cs]
        tau = output_times(cs[0])
        solve_moments_batch(models, tau)
        t = statistics.median(wall(solve_moments_batch, models, tau) for _ in range(runs))
        out.append({"vehicle": name, "cases": len(models), "per_case_s": t / len(models)})
    return out


def bench_end_to_end(runs: int) -> dict:
    """gwpaper.solve of the eight-unit case against the baseline, and without the error
    estimate's rerun (the same solve, its estimate left out) for the split."""
    import gwpaper
    from gwpaper.methods import accuracy

    over = {"vehicles": EIGHT, "f_v": 0.12}
    case = load_case(over)
    model, tau = model_from_case(case), output_times(case)
    refine = accuracy.refine

    def without_estimate(model, k, solve, max_step, *rest):
        return accuracy.Checked(solve(None, max_step, None), 0.0, 0.0, 0)

    gwpaper.solve(over)
    t_solve, t_base, t_bare = [], [], []
    for r in range(runs):
        t_base.append(wall(baseline, model, tau))
        for _ in range(3):
            t_solve.append(wall(gwpaper.solve, over))
            accuracy.refine = without_estimate
            try:
                t_bare.append(wall(gwpaper.solve, over))
            finally:
                accuracy.refine = refine
    s, b, bare = (statistics.median(x) for x in (t_solve, t_base, t_bare))
    floor = product_floor(over)
    return {"solve_s": s, "baseline_s": b, "ratio": b / s, "without_estimate_s": bare,
            "ratio_without_estimate": b / bare, **floor, "ratio_floor": b / floor["floor_s"]}


def product_floor(over: dict) -> dict:
    """The matrix products one ``gwpaper.solve`` of the case computes, and the time they
    alone take at this machine's rate for products of the case's size.

    Counted while the solve runs: every step exponential (its Taylor products and
    squarings, by the plan :mod:`gwpaper.methods.expm` chooses, plus the two products of
    the fourth-order generator's commutator), and per step of every table the
    recursion's two products and the noise increment S S^T (n x 2N), per output the
    projection on the rows. The rate: median of 5 timings of 2000 products W F^T,
    (n+1) x n by n x n, in this process. A solve of this algorithm cannot be faster
    than ``floor_s``, whatever its overheads.
    """
    import gwpaper
    from gwpaper.methods import expm, magnus, moments

    case = load_case(over)
    model = model_from_case(case)
    n, N, r = model.size, model.N, 5 + 2 * model.N
    counted = {"exponentials": 0.0, "recursion": 0.0}
    exp_batch, make_table = magnus.expm_batch, moments.magnus_table

    def counting_expm(X, half=False, tolerance=expm._UNIT_ROUNDOFF):
        theta = float(np.max(np.sum(np.abs(X), axis=-2)))
        m, s = expm._taylor_plan(theta, 1 if half else 0, tolerance)
        k, size = int(np.prod(X.shape[:-2])), X.shape[-1]
        counted["exponentials"] += k * (expm._ps_plan(m)[1] + s + 2) * 2.0 * size**3
        return exp_batch(X, half, tolerance)

    def counting_table(frames, tau_out, *args, **kw):
        table, index = make_table(frames, tau_out, *args, **kw)
        counted["recursion"] += len(table.h) * 2.0 * n * n * (2 * n + 1 + 2 * N) + len(tau_out) * 2.0 * n * n * r
        return table, index

    magnus.expm_batch, moments.magnus_table = counting_expm, counting_table
    try:
        gwpaper.solve(over)
    finally:
        magnus.expm_batch, moments.magnus_table = exp_batch, make_table
    rng = np.random.default_rng(0)
    W, FT = rng.standard_normal((n + 1, n)), rng.standard_normal((n, n))
    out = np.empty_like(W)

    def products():
        for _ in range(2000):
            np.matmul(W, FT, out=out)
    rate = 2000 * 2.0 * (n + 1) * n * n / statistics.median(wall(products) for _ in range(5))
    flops = counted["exponentials"] + counted["recursion"]
    return {"exponential_flops": counted["exponentials"], "recursion_flops": counted["recursion"],
            "flops": flops, "rate_flops_per_s": rate, "floor_s": flops / rate}


def table(rows: list[dict]) -> str:
    head = (f"{'case':<32} {'n':>3} {'exps':>5} {'project':>9} {'baseline':>9} {'ratio':>7} {'mem MB':>13} "
            f"{'project err E/VAR':>19} {'baseline err E/VAR':>19} {'ref-ref E/VAR':>17}")
    lines = [head, "-" * len(head)]
    for r in rows:
        lines.append(
            f"{r['case']:<32} {r['states']:>3} {r['exponentials']:>5} {r['project_s'] * 1e3:>7.1f}ms "
            f"{r['baseline_s']:>8.2f}s "
            f"{r['speedup']:>6.1f}x {r['project_peak_MB']:>5.1f}/{r['baseline_peak_MB']:>6.1f} "
            f"{r['project_err_E']:>9.1e}/{r['project_err_VAR']:<9.1e} "
            f"{r['baseline_err_E']:>9.1e}/{r['baseline_err_VAR']:<9.1e} "
            f"{r['reference_agreement_E']:>8.1e}/{r['reference_agreement_VAR']:<8.1e}")
    return "\n".join(lines)


def summary_line(rows: list[dict]) -> str:
    ratios = [r["speedup"] for r in rows]
    e = max(r["project_err_E"] for r in rows)
    v = max(r["project_err_VAR"] for r in rows)
    return (f"median speedup: {statistics.median(ratios):.1f}x (min {min(ratios):.1f}x) "
            f"at max rel error E {e:.1e}, VAR {v:.1e}")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--runs", type=int, default=5, help="alternating timed runs per solver and case")
    p.add_argument("--json", type=Path, help="also write the results as JSON")
    p.add_argument("--cases", nargs="*", help="only cases whose label contains one of these strings")
    args = p.parse_args(argv)
    chosen = [(l, c) for l, c in cases() if not args.cases or any(s in l for s in args.cases)]
    print(f"# {platform.python_version()} numpy {np.__version__}, {os.cpu_count()} cores, "
          f"OPENBLAS_NUM_THREADS={os.environ.get('OPENBLAS_NUM_THREADS', 'unset')}; "
          f"{args.runs} alternating runs; reference: ode rtol {REFERENCE_RTOL:g} "
          f"(ref-ref: Magnus max_step/10 against it)", flush=True)
    rows = []
    for label, case in chosen:
        rows.append(bench_case(label, case, args.runs))
        r = rows[-1]
        print(f"# {label}: project {r['project_s'] * 1e3:.1f} ms, baseline {r['baseline_s']:.2f} s",
              file=sys.stderr, flush=True)
    batched = bench_batched(args.runs)
    end = bench_end_to_end(args.runs)
    print(table(rows))
    print()
    for b in batched:
        print(f"batched ({b['cases']} speeds on one grid), {b['vehicle']}: {b['per_case_s'] * 1e3:.1f} ms per case")
    print(f"end to end without the error estimate's rerun: {end['without_estimate_s'] * 1e3:.0f} ms "
          f"({end['ratio_without_estimate']:.1f}x the baseline)")
    print(f"end to end, its matrix products alone: {end['flops'] / 1e9:.2f} GFlop (exponentials "
          f"{end['exponential_flops'] / 1e9:.2f}, recursions and projections {end['recursion_flops'] / 1e9:.2f}) at "
          f"{end['rate_flops_per_s'] / 1e9:.0f} GFlop/s: {end['floor_s'] * 1e3:.0f} ms, "
          f"{end['ratio_floor']:.1f}x the baseline")
    line = summary_line(rows) if rows else "no case chosen"
    last = (f"end to end (eight units, 6 modes, f_v 0.12): gwpaper.solve {end['solve_s'] * 1e3:.0f} ms, "
            f"baseline {end['baseline_s']:.2f} s: {end['ratio']:.1f}x")
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps({"cases": rows, "batched": batched, "end_to_end": end, "summary": line},
                                        indent=1))
    print(line)
    print(last)
    return 0


if __name__ == "__main__":
    sys.exit(main())
