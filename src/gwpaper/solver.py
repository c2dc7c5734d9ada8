"""Solve one case into a Dataset, and the ``gwpaper solve`` subcommand.

``gwpaper.solve(case)`` validates the case (dict or YAML path), builds the model,
integrates mean and covariance (:mod:`gwpaper.moments`) and assembles the responses
(:mod:`gwpaper.responses`) into the dataset contract (:mod:`gwpaper.dataset`).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import xarray as xr

from .case import load_case
from .dataset import build_dataset, write_netcdf
from .errors import InputError
from .moments import solve_moments
from .responses import beam_responses, vehicle_responses
from .system import model_from_case


def output_times(case: dict) -> np.ndarray:
    return np.linspace(0.0, case["tau_end"], case["output_points"])


def solve_case_moments(case: dict) -> xr.Dataset:
    """Moment (Lyapunov) solution of a resolved case."""
    model = model_from_case(case)
    tau = output_times(case)
    s = case["solver"]
    moments = solve_moments(model, tau, approach=case["approach"], integrator=s["integrator"],
                            max_step=s["max_step"], rtol=s["rtol"])
    beam = beam_responses(model, moments, method=case["beam"]["response_method"])
    veh = vehicle_responses(model, moments)
    vehicle = {k: (v.mean, v.variance) for k, v in veh.items()}
    return build_dataset(case, tau, beam, vehicle, method=f"moments/{s['integrator']}")


def solve(case, method: str = "moments", samples: int = 2000, seed: int = 0) -> xr.Dataset:
    """Solve a case (dict, YAML path or None for the paper's default case).

    ``method`` is "moments" (mean + Lyapunov covariance, the paper's method) or
    "montecarlo" (exact-lag sampling, :mod:`gwpaper.montecarlo`).
    """
    case = load_case(case)
    if method == "moments":
        return solve_case_moments(case)
    if method == "montecarlo":
        from .montecarlo import solve_case_montecarlo

        if not isinstance(samples, int) or samples < 2:
            raise InputError(f"samples: {samples!r} is out of range; allowed an integer >= 2")
        return solve_case_montecarlo(case, samples=samples, seed=seed)
    raise InputError(f"method: {method!r} is not allowed; allowed 'moments' or 'montecarlo'")


def run(args: argparse.Namespace) -> int:
    ds = solve(args.case, method=args.method, samples=args.samples, seed=args.seed)
    write_netcdf(ds, args.output)
    print(f"wrote {args.output}", file=sys.stderr)
    return 0


def register(sub) -> None:
    p = sub.add_parser("solve", help="solve one case into a NetCDF dataset",
                       description="Solve one case (YAML) for the moments of every response.")
    p.add_argument("case", type=Path, help="case file (YAML); see README 'Case files'")
    p.add_argument("-o", "--output", type=Path, required=True, help="output NetCDF file")
    p.add_argument("--method", choices=("moments", "montecarlo"), default="moments")
    p.add_argument("--samples", type=int, default=2000, help="Monte Carlo samples (montecarlo only)")
    p.add_argument("--seed", type=int, default=0, help="Monte Carlo seed (montecarlo only)")
    p.set_defaults(func=run)
