"""Figures of the verification chapter (``fig-V1`` .. ``fig-V4``), from the NetCDF datasets only.

Each function writes ``<stem>.png``, ``<stem>.pdf`` and ``<stem>.json`` (id, title,
caption, the files, and the path and sha256 of every dataset drawn), like
:mod:`gwpaper.figures.draw`; the workflow names the stem by the figure's id, whose
series V puts it in the report's verification chapter (README, "Naming").
"""
from __future__ import annotations

import json
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np
import xarray as xr

from ..io.provenance import dataset_sha256
from ..model.closed_forms import fryba_daf

LABELS = {"v_mid": r"$v(0.5L)$", "M_mid": r"$M(0.5L)$", "M_sup": r"$M(L)$", "S_095": r"$S(0.95L)$",
          "a_mid": r"$\ddot v(0.5L)/g$", "body_acc": r"$\ddot z_1/g$ (lead unit)"}
BEAM = ("v_mid", "M_mid", "M_sup", "S_095", "a_mid")


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save_figure(fig, out_stem, fig_id: str, title: str, caption: str, sources: Sequence[str], dpi: int,
                study: str = "verification") -> dict:
    """PNG, PDF and the JSON sidecar (id, title, caption, files, path and sha256 of every dataset
    drawn) of a figure drawn from datasets; returns the sidecar."""
    plt = _plt()
    out_stem = Path(out_stem)
    out_stem.parent.mkdir(parents=True, exist_ok=True)
    png = out_stem.with_name(out_stem.name + ".png")
    pdf = out_stem.with_name(out_stem.name + ".pdf")
    fig.savefig(png, dpi=dpi)
    fig.savefig(pdf, metadata={"CreationDate": None, "ModDate": None})
    plt.close(fig)
    meta = {"id": fig_id, "title": title, "caption": caption, "study": study,
            "files": [png.as_posix(), pdf.as_posix()],
            "sources": [{"path": Path(p).as_posix(), "sha256": dataset_sha256(p)} for p in sources]}
    out_stem.with_name(out_stem.name + ".json").write_text(json.dumps(meta, indent=1) + "\n", encoding="utf-8")
    return meta


def lag_histories(mc_paths: Mapping[str, str], moment_paths: Mapping[str, str], exact_paths: Mapping[str, str],
                  out_stem, dpi: int = 150) -> dict:
    """VAR time histories: the lag model, exact lags (pseudo-excitation) and exact-lag Monte
    Carlo (+- 2 SE), one row per case."""
    plt = _plt()
    names = list(mc_paths)
    cols = list(BEAM) + ["body_acc"]
    fig, axes = plt.subplots(len(names), len(cols), figsize=(2.6 * len(cols), 1.9 * len(names) + 0.8),
                             squeeze=False)
    for i, name in enumerate(names):
        with xr.open_dataset(mc_paths[name]) as mc, xr.open_dataset(moment_paths[name]) as mo, \
                xr.open_dataset(exact_paths[name]) as ex:
            tau = mc["tau"].values
            for j, q in enumerate(cols):
                ax = axes[i, j]
                if q == "body_acc":
                    vm, ve, vc, se = (d[v].isel(vehicle=0).values for d, v in (
                        (mo, "body_acc_variance"), (ex, "body_acc_variance"), (mc, "body_acc_variance"),
                        (mc, "body_acc_variance_se")))
                else:
                    vm, ve, vc, se = (d[v].sel(response=q).values for d, v in (
                        (mo, "variance"), (ex, "variance"), (mc, "variance"), (mc, "variance_se")))
                if np.all(np.isnan(vc)):
                    ax.set_axis_off()
                    continue
                ax.fill_between(tau, vc - 2 * se, vc + 2 * se, color="C1", alpha=0.3, lw=0,
                                label="Monte Carlo $\\pm$2 SE")
                ax.plot(tau, vc, color="C1", lw=0.6, label="Monte Carlo (exact lags)")
                ax.plot(ex["tau"].values, ve, color="k", lw=0.9, label="exact lags (pseudo-excitation)")
                ax.plot(tau, vm, color="C0", lw=1.0, ls="--", label="lag model (the paper's)")
                ax.grid(True, lw=0.3, alpha=0.6)
                ax.tick_params(labelsize=7)
                if i == 0:
                    ax.set_title("VAR " + LABELS[q], fontsize=9)
                if j == 0:
                    ax.set_ylabel(name.replace("_fv", ", $f_v$ = "), fontsize=8)
                if i == len(names) - 1:
                    ax.set_xlabel(r"$\tau$", fontsize=8)
        samples = int(mc.attrs.get("samples", 0))
    axes[0, -1].legend(fontsize=6, frameon=False, loc="upper left")
    title = "Lag model vs exact lags: variance time histories"
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    caption = ("Variance of each beam response (DAF units squared; acceleration in $g^2$) and of the lead unit's "
               "body acceleration over the passage: the paper's lag model (one filter per unit, correlated at "
               "zero lag; dashed), exact lags by pseudo-excitation (black) and exact-lag Monte Carlo "
               f"({samples} samples, band 2 SE). The one-unit row is the control, where the lag model is exact.")
    return save_figure(fig, out_stem, "fig-V1", title, caption,
                 list(mc_paths.values()) + list(moment_paths.values()) + list(exact_paths.values()), dpi)


def modal_convergence(path, out_stem, dpi: int = 150) -> dict:
    """max E and max VAR against the number of modes, modal summation vs mode acceleration."""
    plt = _plt()
    with xr.open_dataset(path) as ds:
        resp = [r for r in BEAM if not np.all(np.isnan(ds["max_mean"].sel(response=r).values))]
        fig, axes = plt.subplots(2, len(resp), figsize=(2.6 * len(resp), 4.6), squeeze=False)
        modes = ds["modes"].values
        for j, r in enumerate(resp):
            for i, var in enumerate(("max_mean", "max_variance")):
                ax = axes[i, j]
                for meth, style, lab in (("modal", "o-", "modal summation (paper)"),
                                         ("mode_acceleration", "s--", "mode acceleration")):
                    if r == "a_mid" and meth == "mode_acceleration":
                        continue
                    ax.plot(modes, ds[var].sel(response_method=meth, response=r).values, style, ms=3, lw=0.9, label=lab)
                ax.grid(True, lw=0.3, alpha=0.6)
                ax.tick_params(labelsize=7)
                ax.set_title(("max E " if i == 0 else "max VAR ") + LABELS[r], fontsize=9)
                if i == 1:
                    ax.set_xlabel("number of modes", fontsize=8)
        axes[0, 0].legend(fontsize=7, frameon=False)
    title = "Modal convergence of the beam responses"
    fig.suptitle(title + " (two units, $\\ell/L$ = 0.5, $f_v$ = 0.08)", fontsize=10)
    fig.tight_layout()
    caption = ("Maximum over the passage of E and VAR of each beam response against the number of beam modes, "
               "by plain modal summation (the paper's method) and by the mode-acceleration method (exact "
               "quasi-static response to the contact forces plus the modes' dynamic part). The midspan "
               "acceleration is the same for both.")
    return save_figure(fig, out_stem, "fig-V2", title, caption, [path], dpi)


def fryba(path, out_stem, dpi: int = 150) -> dict:
    """DAF against alpha: closed form (lines) and solver (markers), with the relative error."""
    plt = _plt()
    with xr.open_dataset(path) as ds:
        fig, (ax, ax2) = plt.subplots(2, 1, figsize=(5.5, 5.0), sharex=True,
                                      gridspec_kw={"height_ratios": [2, 1]})
        a = ds["alpha"].values
        fine = np.linspace(float(a.min()), float(a.max()), 96)

        for k, xi in enumerate(ds["damping"].values):
            t = "undamped" if xi == 0 else f"$\\xi$ = {xi:g}"
            # the drawn line: 31 modes on 1001 instants, within 1e-5 of the table's 201 on 4001
            ax.plot(fine, [fryba_daf(x, float(xi), terms=61, points=1001) for x in fine], color=f"C{k}", lw=1.0,
                    label=f"closed form, {t}")
            ax.plot(a, ds["daf_solver"].sel(damping=xi).values, "o", color=f"C{k}", ms=3.5, mfc="none",
                    label=f"gwpaper, {t}")
            ax2.plot(a, ds["relative_error"].sel(damping=xi).values, "o-", color=f"C{k}", ms=3, lw=0.8, label=t)
        ax.set_ylabel("midspan DAF", fontsize=9)
        ax.legend(fontsize=7, frameon=False)
        ax.grid(True, lw=0.3, alpha=0.6)
        ax2.set_ylabel("solver / closed form - 1", fontsize=8)
        ax2.set_xlabel(r"$\alpha = v/(2 f_1 L) = \pi f_v$", fontsize=9)
        ax2.grid(True, lw=0.3, alpha=0.6)
        ax2.ticklabel_format(axis="y", style="sci", scilimits=(0, 0))
    title = "Moving-force limit against the closed form (single span)"
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    caption = ("Midspan DAF of a constant force crossing a simply supported span (closed-form modal series, "
               "lines) and of gwpaper's moving-force limit (a unit of mass 1.1e-4 mbar L, markers), maximum "
               "while the load is on the span; below, the relative error.")
    return save_figure(fig, out_stem, "fig-V3", title, caption, [path], dpi)


def filters(path, out_stem, dpi: int = 150) -> dict:
    """Profile sampler autocorrelation and the moment solver's filter covariance vs closed forms."""
    plt = _plt()
    with xr.open_dataset(path) as ds:
        fig, axes = plt.subplots(2, 2, figsize=(8.0, 5.4))
        lag = ds["lag"].values
        t = ds["t"].values
        for k, dc in enumerate(ds["dc"].values):
            c = f"C{k}"
            var = float(ds["variance_closed_form"].sel(dc=dc))
            ac = ds["autocorrelation_mc"].sel(dc=dc).values
            se = ds["autocorrelation_se"].sel(dc=dc).values
            ex = ds["autocorrelation_exact"].sel(dc=dc).values
            axes[0, 0].plot(lag, ex, color=c, lw=1.0, label=f"exp(-|lag|/dc), dc/L = {dc:g}")
            axes[0, 0].errorbar(lag, ac, yerr=2 * se, fmt="o", color=c, ms=2.5, lw=0.6)
            axes[1, 0].plot(lag[1:], (ac - ex)[1:] / se[1:], "o-", color=c, ms=2.5, lw=0.6)
            lyap = ds["filter_covariance"].sel(dc=dc).values / var
            lex = ds["filter_covariance_exact"].sel(dc=dc).values / var
            axes[0, 1].plot(t, lex, color=c, lw=1.0, label=f"dc/L = {dc:g}")
            axes[0, 1].plot(t, lyap, "o", color=c, ms=2.5, mfc="none")
            axes[1, 1].semilogy(t[1:], np.abs(lyap - lex)[1:] + 1e-17, "o-", color=c, ms=2.5, lw=0.6)
        axes[0, 0].set_title("profile sampler: autocorrelation (2 SE bars)", fontsize=9)
        axes[1, 0].set_ylabel("(sample - exact) / SE", fontsize=8)
        axes[1, 0].set_xlabel("lag x/L", fontsize=8)
        axes[0, 1].set_title("moment solver: cov(h1, h2) from rest / (q0/2dc)", fontsize=9)
        axes[1, 1].set_ylabel("|solver - exact| / (q0/2dc)", fontsize=8)
        axes[1, 1].set_xlabel("time since start", fontsize=8)
        for ax in axes.ravel():
            ax.grid(True, lw=0.3, alpha=0.6)
            ax.tick_params(labelsize=7)
        axes[0, 0].legend(fontsize=6, frameon=False)
        axes[0, 1].legend(fontsize=6, frameon=False)
    title = "First-order filter identities"
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    caption = ("Left: autocorrelation of the Monte Carlo roughness profile (exact Ornstein-Uhlenbeck sampling) "
               r"against $\exp(-|\mathrm{lag}|/d_c)$, and the error in standard errors. Right: the moment "
               r"solver's covariance of two units' filters started from rest against "
               r"$q_0/(2 d_c)\,\rho\,(1 - \exp(-2t/d_c))$, "
               "and the error relative to the stationary variance.")
    return save_figure(fig, out_stem, "fig-V4", title, caption, [path], dpi)
