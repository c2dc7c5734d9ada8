"""``gwpaper fit SPECTRUM --span L [--band MIN_WAVELENGTH_M MAX_WAVELENGTH_M] [--json]``.

SPECTRUM: ``fra:1``..``fra:6`` (US FRA vertical profile), ``iso:A``..``iso:H`` (ISO 8608)
or ``profile:PATH.csv`` (distance m, elevation m).  Fits the first-order filter PSD
``S0/(1+(r dc)^2)`` (see :mod:`gwpaper.roughness.fit`).  Bad input raises
:class:`gwpaper.errors.InputError`; the top-level CLI prints it on one line, exit 2.
"""
from __future__ import annotations

import argparse
import json

from .fit import fit_spectrum
from .spectra import SPECTRUM_HELP

__all__ = ["register", "run", "format_result"]


def register(subparsers) -> argparse.ArgumentParser:
    """Add the ``fit`` sub-parser and set ``func=run``."""
    p = subparsers.add_parser(
        "fit",
        help="fit the first-order roughness filter to a target spectrum",
        description="Fit S_two(r) = S0/(1+(r dc)^2) (two-sided, r in cycles/m) to a target PSD, "
        "least squares on log10 PSD with the filter variance tied to the target's band variance.",
    )
    p.add_argument("spectrum", metavar="SPECTRUM", help=f"target: {SPECTRUM_HELP}")
    p.add_argument("--span", metavar="L", required=True, type=float, help="span length L (m) for S0/L^3, q0/L^3, dc/L")
    p.add_argument("--band", nargs=2, type=float, metavar=("MIN_WAVELENGTH_M", "MAX_WAVELENGTH_M"),
                   help="wavelength band (m); default: the standard's (FRA 1.524-304.8 m, ISO 0.011-2.83 cycles/m)")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)
    return p


def format_result(d: dict) -> str:
    """Human-readable lines for a FitResult.as_dict()."""
    lo, hi = d["band_m"]
    rows = [
        ("spectrum", d["spectrum"], ""),
        ("span L", f"{d['span_m']:g}", "m"),
        ("band", f"{lo:.6g}-{hi:.6g}", "m (wavelength)"),
        ("S0", f"{d['S0']:.6e}", "m^3 (two-sided, per cycle/m)"),
        ("q0 = 2 pi S0", f"{d['q0']:.6e}", "m^3"),
        ("dc", f"{d['dc']:.6g}", "m"),
        ("S0/L^3", f"{d['S0_L3']:.6e}", ""),
        ("q0/L^3", f"{d['q0_L3']:.6e}", ""),
        ("dc/L", f"{d['dc_L']:.6g}", ""),
        ("band RMS target", f"{d['band_rms_target']:.6g}", "m"),
        ("band RMS fit", f"{d['band_rms_fit']:.6g}", "m"),
        ("log-RMS error", f"{d['log_rms_error']:.4f}", "decades"),
    ]
    return "\n".join(f"{k:<16} {v:>22} {u}".rstrip() for k, v, u in rows)


def run(args) -> int:
    """Run ``gwpaper fit``; returns the exit status (InputError propagates to the top-level CLI)."""
    result = fit_spectrum(args.spectrum, args.span, args.band)
    d = result.as_dict()
    print(json.dumps(d) if args.json else format_result(d))
    return 0
