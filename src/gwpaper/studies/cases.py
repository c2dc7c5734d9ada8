"""One case solved: in a workflow job (rules ``solve_<study>_<k>``, a few cases each) or by ``gwpaper solve``.

The case dict of :class:`gwpaper.studies.expand.Case` is resolved (a ``{fit: NAME}``
roughness replaced by the fit's parameters), validated and solved; the dataset records
the study, the case name and its coordinates, so figures and tables work from the
NetCDF file alone, and the resolved case is written beside it as a YAML file
``gwpaper solve`` accepts.
"""
from __future__ import annotations

import argparse
import copy
import json
import sys
from pathlib import Path
from typing import Any, Mapping

import yaml

from ..errors import InputError, output_path, writing
from ..io import physical as physical_io
from ..io.dataset import write_netcdf
from ..methods.resources import Limits
from ..model.case import load_case, read_case_file
from ..model.physical import is_physical
from ..solver import numerical_failures, solve
from .expand import fit_name, resolve_roughness


def read_fit(path: str | None) -> dict | None:
    """A roughness fit result (the fit rule's JSON), or None."""
    if not path:
        return None
    with open(path, encoding="utf-8") as fh:
        return json.load(fh)


def solve_case(params: Mapping[str, Any], meta: Mapping[str, Any],
               fit: Mapping[str, Any] | None = None):
    """Resolve (fit roughness), validate and solve one expanded case.

    ``params`` is the case dict of :class:`gwpaper.studies.expand.Case`, ``meta`` its
    ``study``, ``case`` (name) and ``coords``. Returns ``(resolved case, dataset)``; the
    dataset's attributes also record the study, the case name, its coordinates
    (``case_coords``, JSON) and the resolved case (``case_json``), so that figures and
    tables can work from the NetCDF file alone.
    """
    label = f"solve {meta.get('study', '')}/{meta.get('case', '')}"
    if is_physical(params):  # a physical study's case: the file itself is what gwpaper solve takes again
        resolved = copy.deepcopy(dict(params))
        ds = solve(resolved, label=label)
    else:
        resolved = load_case(resolve_roughness(params, fit))
        ds = solve(resolved, label=label)
    source = f"fit:{fit_name(params)}" if fit_name(params) else "config"
    ds.attrs.update({
        "study": str(meta.get("study", "")),
        "case_name": str(meta.get("case", "")),
        "case_coords": json.dumps(meta.get("coords", {}), sort_keys=True),
        "case_json": json.dumps(resolved, sort_keys=True, default=float),
        "roughness_source": source,
    })
    return resolved, ds


def write_case_yaml(resolved: Mapping[str, Any], meta: Mapping[str, Any], path) -> None:
    """The resolved case as a YAML file ``gwpaper solve`` accepts, with a header."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    header = (f"# study {meta.get('study')}, case {meta.get('case')}, "
              f"coordinates {dict(meta.get('coords', {}))}\n"
              "# written by the workflow; rerun with: gwpaper solve THIS.yaml -o OUT.nc\n")
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(header + yaml.safe_dump(dict(resolved), sort_keys=False), encoding="utf-8")
    tmp.replace(path)


def solve_file(path: Path, method: str = "moments", samples: int = 2000, seed: int = 0,
               limits: Limits | None = None):
    """The dataset of a case file: :func:`gwpaper.solve`, or for a physical file with a
    sweep of speeds, the design check of that sweep."""
    data = read_case_file(path)
    label = f"solve {path}"
    if is_physical(data) and "speeds_kmh" in data:
        from .design import sweep_dataset  # the sweep's study; a one-case solve does not import it

        cases = physical_io.load(path)
        if method != "moments":
            raise InputError(f"method: {method!r} is not allowed for a sweep of speeds; allowed 'moments'")
        with numerical_failures():
            return sweep_dataset(cases, limits, label)
    return solve(path, method=method, samples=samples, seed=seed, limits=limits, label=label)


def run(args: argparse.Namespace) -> int:
    limits = Limits.default(args.force, args.max_memory, args.max_time)
    output = output_path(args.output)  # before the solve: a path that cannot be written is exit 2
    ds = solve_file(args.case, method=args.method, samples=args.samples, seed=args.seed, limits=limits)
    with writing(output):
        write_netcdf(ds, output)
    print(f"wrote {args.output}", file=sys.stderr)
    return 0


def register(sub) -> None:
    p = sub.add_parser("solve", help="solve one case into a NetCDF dataset",
                       description="Solve one case file (YAML, nondimensional or physical) for the moments of "
                                   "every response; a physical file with speeds_kmh gives its design check.")
    p.add_argument("case", type=Path, help="case file (YAML), nondimensional or physical (README 'Checking a bridge')")
    p.add_argument("-o", "--output", type=Path, required=True, help="output NetCDF file")
    p.add_argument("--method", choices=("moments", "montecarlo"), default="moments",
                   help="moments: mean and covariance (the lag model) or the exact-lag pseudo-excitation, as the "
                        "case's roughness.lag says; montecarlo: exact-lag sample paths (default moments)")
    p.add_argument("--samples", type=int, default=2000, help="Monte Carlo samples (montecarlo only)")
    p.add_argument("--seed", type=int, default=0, help="Monte Carlo seed (montecarlo only)")
    p.add_argument("--max-memory", metavar="SIZE",
                   help="refuse a solve estimated above this memory (e.g. 8G; default: half the machine's, "
                        "or GWPAPER_MAX_MEMORY)")
    p.add_argument("--max-time", metavar="SECONDS",
                   help="refuse a solve estimated above this time (default 600, or GWPAPER_MAX_SECONDS)")
    p.add_argument("--force", action="store_true", help="solve whatever the memory and time estimates")
    p.set_defaults(func=run)
