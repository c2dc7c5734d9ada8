"""Response figures of Chapter 3 and the two conference papers, from NetCDF only.

Each figure is a :class:`FigureSpec`: which study it draws, which cases (``where``, on
the cases' coordinates, see :mod:`gwpaper.studies`), the panel columns (a statistic of
a response), how cases are split into panel rows and how lines are coloured and
styled. :func:`make_figure` reads the datasets the workflow solved and writes
``<stem>.png``, ``<stem>.pdf`` and ``<stem>.json`` (id, title, caption and the hash of
every dataset drawn). Nothing here touches the solver: a dataset explains itself
through its attributes (``case_coords``, ``case_name``, ``study`` written by the
workflow, plus the flattened case parameters).

Figure ids follow the paper: ``fig-3.2`` .. ``fig-3.11`` (Chapter 3), ``fig-A5`` ..
``fig-A12`` (the road-roughness conference paper, single span), ``fig-B3`` .. ``fig-B5``
(the normal-speed two-span conference paper), and ``fig-3-surface-change``,
``fig-3-roughness-levels`` for the two studies the paper describes without a figure.
"""
from __future__ import annotations

import hashlib
import json
import os
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Iterable, Mapping, Sequence

BEAM_RESPONSES = ("v_mid", "M_mid", "M_sup", "S_095", "a_mid")
VEHICLE_QUANTITIES = ("body_acc", "contact_force")
STATS = ("mean", "variance", "rms")

QUANTITY_LABELS = {
    "v_mid": r"$v(0.5L)$",
    "M_mid": r"$M(0.5L)$",
    "M_sup": r"$M(L)$",
    "S_095": r"$S(0.95L)$",
    "a_mid": r"$\ddot{v}(0.5L)/g$",
    "body_acc": r"$\ddot{z}_1/g$ (body, lead unit)",
    "contact_force": r"$F_1/W_1$ (contact force, lead unit)",
}
QUANTITY_NAMES = {
    "v_mid": "displacement at midspan",
    "M_mid": "moment at midspan",
    "M_sup": "moment at the interior support",
    "S_095": "shear at 0.95L",
    "a_mid": "beam acceleration at midspan",
    "body_acc": "vehicle body acceleration",
    "contact_force": "contact force",
}
STAT_LABELS = {"mean": "E", "variance": "VAR", "rms": "RMS"}
STAT_NAMES = {"mean": "expected value", "variance": "variance", "rms": "RMS"}

#: how a case coordinate is printed in legends and row titles
COORD_LABELS = {
    "l": r"$\ell/L$",
    "fv": r"$f_v$",
    "fc": r"$f_c$",
    "psd": "PSD",
    "vehicle": "",
    "approach": "",
    "resonance": "",
    "roughness": "",
}
COORD_VALUE_TEXT = {
    ("resonance", "f1"): r"$f_a \approx f_1$",
    ("resonance", "f2"): r"$f_a \approx f_2$",
    ("vehicle", "two"): "two units",
    ("vehicle", "eight"): "eight units",
    ("approach", "smooth"): "smooth approach",
    ("approach", "rough"): "rough approach",
}

LINE_STYLES = ("-", "--", ":", "-.")


@dataclass(frozen=True)
class Panel:
    """One column of panels: ``stat`` of ``quantity`` against tau (``kind="history"``),
    or the maximum over tau of it against the coordinate ``x`` (``kind="peak"``)."""

    stat: str
    quantity: str
    kind: str = "history"
    x: str | None = None
    where: Mapping[str, Any] | None = None

    def __post_init__(self):
        if self.stat not in STATS:
            raise ValueError(f"panel stat {self.stat!r}; allowed {STATS}")
        if self.quantity not in BEAM_RESPONSES + VEHICLE_QUANTITIES:
            raise ValueError(f"panel quantity {self.quantity!r}")
        if self.kind not in ("history", "peak"):
            raise ValueError(f"panel kind {self.kind!r}")
        if self.kind == "peak" and not self.x:
            raise ValueError("a peak panel needs x (a coordinate name)")


@dataclass(frozen=True)
class FigureSpec:
    id: str
    study: str
    title: str
    paper: str
    panels: tuple[Panel, ...]
    rows: str | None = None
    color: str | None = None
    style: str | None = None
    where: Mapping[str, Any] = field(default_factory=dict)
    caption: str = ""
    yscale: str = "linear"

    def coordinates(self) -> set[str]:
        """Coordinate names the figure needs its study to define."""
        names = {c for c in (self.rows, self.color, self.style) if c}
        names |= set(self.where)
        for p in self.panels:
            names |= set(p.where or {})
            if p.x:
                names.add(p.x)
        return names

    def as_dict(self) -> dict:
        return json.loads(json.dumps(asdict(self), default=str))


def _ea_var(q: str, **kw) -> tuple[Panel, Panel]:
    return (Panel("mean", q, **kw), Panel("variance", q, **kw))


_NORMAL = [0.02, 0.03, 0.04, 0.05]
_HIGH = [0.06, 0.08, 0.10, 0.12]


def _figure_list() -> list[FigureSpec]:
    figs: list[FigureSpec] = []
    # Chapter 3, Figs 3.2-3.6: two units, l/L x f_v
    for num, q in zip(range(2, 7), BEAM_RESPONSES):
        figs.append(FigureSpec(
            id=f"fig-3.{num}", study="high_speed_two_span", paper=f"Chapter 3, Figure 3.{num}",
            title=f"Time history of expected values and variances of {QUANTITY_NAMES[q]}",
            panels=_ea_var(q), rows="l", color="fv",
            caption=(f"Expected value and variance of the {QUANTITY_NAMES[q]} of the two-span "
                     "beam under two 2DOF units, one row per wheelbase l/L, one line per span "
                     "passage rate f_v.")))
    # Chapter 3, Figs 3.7-3.11: eight vs two contact points
    for num, q in zip(range(7, 12), BEAM_RESPONSES):
        figs.append(FigureSpec(
            id=f"fig-3.{num}", study="axle_count", paper=f"Chapter 3, Figure 3.{num}",
            title=f"Time history of expected values and variances of {QUANTITY_NAMES[q]} "
                  "(two and eight contact points)",
            panels=_ea_var(q), rows="vehicle", color="fv",
            caption=(f"Expected value and variance of the {QUANTITY_NAMES[q]}: two 2DOF units "
                     "spaced l/L = 0.5 (top) and eight units over the same length (bottom), "
                     "one line per f_v.")))
    # Normal-speed conference paper, Figs 3-5
    for num, q in ((3, "M_mid"), (4, "M_sup"), (5, "a_mid")):
        figs.append(FigureSpec(
            id=f"fig-B{num}", study="normal_speed_two_span",
            paper=f"Normal-speed two-span conference paper, Figure {num}",
            title=f"Time history of expected values and variances of {QUANTITY_NAMES[q]} "
                  "for f_a = 1 and 1.57",
            panels=_ea_var(q), rows="resonance", color="fv",
            caption=(f"{QUANTITY_NAMES[q].capitalize()} of the two-span beam at normal speed: "
                     "top, the wheelbase giving f_a near f_1; bottom, near f_2; one line per "
                     "f_v.")))
    # Road-roughness conference paper (single span), Figs 5-12
    road = "single_span_road"
    rp = "Road-roughness conference paper, Figure {}"
    figs += [
        FigureSpec("fig-A5", road, "Expected value and variance of the vehicle body acceleration, "
                   "normal speed, PSD A", rp.format(5), _ea_var("body_acc"), color="fv",
                   where={"psd": "A", "fv": _NORMAL},
                   caption="One 2DOF unit on a single span with road roughness PSD A, "
                           "f_v = 0.02-0.05."),
        FigureSpec("fig-A6", road, "Expected value and variance of the vehicle body acceleration, "
                   "high speed, PSD A", rp.format(6), _ea_var("body_acc"), color="fv",
                   where={"psd": "A", "fv": _HIGH},
                   caption="As Fig. A5 for f_v = 0.06-0.12."),
        FigureSpec("fig-A7", road, "RMS of the vehicle body acceleration, PSD A", rp.format(7),
                   (Panel("rms", "body_acc"),), color="fv", where={"psd": "A"},
                   caption="RMS = sqrt(E^2 + VAR) of the body acceleration, every f_v, PSD A."),
        FigureSpec("fig-A8", road, "Variance of the vehicle body acceleration for f_v = 0.05 "
                   "and 0.12 at the three roughness levels", rp.format(8),
                   (Panel("variance", "body_acc"),), rows="fv", color="psd",
                   where={"fv": [0.05, 0.12]},
                   caption="Roughness PSD A (road), B and C (rail)."),
        FigureSpec("fig-A9", road, "Expected value and variance of the midspan displacement, "
                   "f_v = 0.02-0.05", rp.format(9), _ea_var("v_mid"), color="fv",
                   where={"psd": "A", "fv": _NORMAL},
                   caption="Single span, one unit, PSD A; DAF of v(0.5L)."),
        FigureSpec("fig-A10", road, "Expected value and variance of the midspan displacement, "
                   "f_v = 0.06-0.12", rp.format(10), _ea_var("v_mid"), color="fv",
                   where={"psd": "A", "fv": _HIGH},
                   caption="As Fig. A9 for f_v = 0.06-0.12."),
        FigureSpec("fig-A11", road, "RMS of the midspan displacement and its maximum",
                   rp.format(11),
                   (Panel("rms", "v_mid", where={"psd": "A"}),
                    Panel("rms", "v_mid", kind="peak", x="fv")),
                   color="psd",
                   caption="Left: RMS of the DAF of v(0.5L) against tau, PSD A, one line per "
                           "f_v. Right: its maximum over tau against f_v, one line per PSD."),
        FigureSpec("fig-A12", road, "Variance of the midspan acceleration at the three "
                   "roughness levels", rp.format(12),
                   (Panel("variance", "a_mid"),), rows="fv", color="psd",
                   where={"fv": [0.05, 0.12]},
                   caption="VAR of v''(0.5L)/g for f_v = 0.05 and 0.12, PSD A, B and C."),
    ]
    # Studies the paper describes in words only
    figs.append(FigureSpec(
        "fig-3-surface-change", "surface_change",
        "Variance overshoot of vehicle responses after a sudden change of surface",
        "Executive summary (no figure in the paper)",
        (Panel("variance", "body_acc"), Panel("variance", "contact_force"),
         Panel("mean", "v_mid")),
        rows="approach", color="fc",
        caption="Top: smooth rigid approach, then the rough flexible beam (the paper's sudden "
                "change); bottom: vehicles already in stationary motion on a rough approach. "
                "One line per vehicle damping f_c; two units, l/L = 0.5, f_v = 0.08."))
    figs.append(FigureSpec(
        "fig-3-roughness-levels", "roughness_levels",
        "Variances of beam and vehicle responses for Chapter 2's PSD A-D and fitted FRA classes",
        "Chapter 2, Sec. 2.3.5; executive summary (no figure in the paper)",
        (Panel("variance", "v_mid"), Panel("variance", "M_sup"), Panel("variance", "a_mid"),
         Panel("variance", "body_acc")),
        rows="fv", color="roughness", yscale="log",
        caption="Two units, l/L = 0.5; one row per f_v, one line per roughness level "
                "(logarithmic axes: the fitted FRA classes are far rougher than PSD A-D)."))
    return figs


#: figure id -> spec, in the paper's order
FIGURES: dict[str, FigureSpec] = {f.id: f for f in _figure_list()}


# --------------------------------------------------------------------------- data
def dataset_coords(ds) -> dict:
    """The case coordinates the workflow stored in a dataset (``case_coords`` attr)."""
    text = ds.attrs.get("case_coords")
    if not text:
        return {}
    try:
        return dict(json.loads(text))
    except (TypeError, ValueError):
        return {}


def series(ds, stat: str, quantity: str, vehicle: int = 0):
    """(tau, values) of one statistic of one response from a dataset."""
    import numpy as np

    tau = np.asarray(ds["tau"].values, dtype=float)
    if quantity in BEAM_RESPONSES:
        values = ds[stat].sel(response=quantity).values
    else:
        name = f"{quantity}_{stat}"
        if name in ds.variables:
            values = ds[name].sel(vehicle=vehicle).values
        elif stat == "rms":
            m = ds[f"{quantity}_mean"].sel(vehicle=vehicle).values
            v = ds[f"{quantity}_variance"].sel(vehicle=vehicle).values
            values = np.sqrt(m * m + v)
        else:
            raise KeyError(f"dataset has no {name}")
    return tau, np.asarray(values, dtype=float)


def _matches(coords: Mapping[str, Any], where: Mapping[str, Any] | None) -> bool:
    from ..studies import _same

    for key, allowed in (where or {}).items():
        allowed = allowed if isinstance(allowed, (list, tuple, set)) else [allowed]
        if not any(_same(coords.get(key), a) for a in allowed):
            return False
    return True


def _sort_key(value: Any):
    return (0, float(value), "") if isinstance(value, (int, float)) and not isinstance(value, bool) \
        else (1, 0.0, str(value))


def coord_text(name: str, value: Any) -> str:
    if (name, str(value)) in COORD_VALUE_TEXT:
        return COORD_VALUE_TEXT[(name, str(value))]
    from ..studies import format_token

    label = COORD_LABELS.get(name, name)
    text = format_token(value) if isinstance(value, float) else str(value)
    return f"{label} = {text}" if label else text


def _sha256(path: str | os.PathLike) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


# --------------------------------------------------------------------------- drawing
def make_figure(spec: FigureSpec | str, paths: Sequence[str | os.PathLike],
                out_stem: str | os.PathLike, dpi: int = 150,
                study_label: str | None = None) -> dict:
    """Draw ``spec`` from the datasets ``paths``; write PNG, PDF and a JSON sidecar.

    Returns the sidecar dict. Datasets that the spec's ``where`` excludes are ignored;
    a figure with no matching dataset is an error.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    import xarray as xr

    if isinstance(spec, str):
        spec = FIGURES[spec]
    out_stem = Path(out_stem)
    out_stem.parent.mkdir(parents=True, exist_ok=True)

    loaded = []
    for p in paths:
        with xr.open_dataset(p) as ds:
            ds = ds.load()
        coords = dataset_coords(ds)
        if _matches(coords, spec.where):
            loaded.append((Path(p), ds, coords))
    if not loaded:
        raise ValueError(f"{spec.id}: none of the {len(paths)} datasets matches {spec.where}")

    # values of a coordinate: numbers in increasing order, names in the study's grid order
    first_seen: dict[str, int] = {}
    for _, _, coords in loaded:
        for k, v in coords.items():
            first_seen.setdefault(json.dumps([k, v]), len(first_seen))

    def order(name, value):
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            return (0, float(value))
        return (1, first_seen.get(json.dumps([name, value]), 0))

    def values_of(name):
        if not name:
            return []
        vals = {json.dumps(c.get(name)): c.get(name) for _, _, c in loaded}
        return sorted(vals.values(), key=lambda v: order(name, v))

    keys = [k for k in (spec.rows, spec.color, spec.style) if k]
    loaded.sort(key=lambda it: tuple(order(k, it[2].get(k)) for k in keys))
    row_values = values_of(spec.rows) or [None]
    color_values = values_of(spec.color)
    style_values = values_of(spec.style)
    cmap = plt.get_cmap("viridis" if len(color_values) > 10 else "tab10")

    def colour(coords, index):
        if spec.color:
            i = color_values.index(coords.get(spec.color))
            if len(color_values) > 10:
                return cmap(i / max(1, len(color_values) - 1))
            return cmap(i % 10)
        return plt.get_cmap("tab10")(index % 10)

    def linestyle(coords):
        if spec.style:
            return LINE_STYLES[style_values.index(coords.get(spec.style)) % len(LINE_STYLES)]
        return "-"

    nrows, ncols = len(row_values), len(spec.panels)
    fig, axes = plt.subplots(nrows, ncols, figsize=(4.6 * ncols, 2.9 * nrows + 0.9),
                             squeeze=False, sharex="col")
    used: list[tuple[Path, Any, dict]] = []
    legend_labels: dict[str, list[str]] = {}
    for r, rv in enumerate(row_values):
        in_row = [it for it in loaded if spec.rows is None or it[2].get(spec.rows) == rv]
        for c, panel in enumerate(spec.panels):
            ax = axes[r][c]
            items = [it for it in in_row if _matches(it[2], panel.where)]
            ylabel = f"{STAT_LABELS[panel.stat]}[{QUANTITY_LABELS[panel.quantity]}]"
            if panel.kind == "history":
                for i, (path, ds, coords) in enumerate(items):
                    tau, y = series(ds, panel.stat, panel.quantity)
                    label = ", ".join(coord_text(k, v) for k, v in coords.items()
                                      if k not in (spec.rows,) and not _fixed(k, loaded))
                    ax.plot(tau, y, color=colour(coords, i), ls=linestyle(coords), lw=1.1,
                            label=label or path.stem)
                    used.append((path, ds, coords))
                ax.set_xlabel(r"$\tau = Vt/L$" if r == nrows - 1 else "")
            else:  # peak over tau against a coordinate, one line per colour value
                groups: dict[str, list] = {}
                for path, ds, coords in items:
                    key = json.dumps(coords.get(spec.color)) if spec.color else "all"
                    _, y = series(ds, panel.stat, panel.quantity)
                    groups.setdefault(key, []).append((coords.get(panel.x), float(np.nanmax(y)),
                                                       coords))
                    used.append((path, ds, coords))
                for i, (key, pts) in enumerate(groups.items()):
                    pts.sort(key=lambda t: _sort_key(t[0]))
                    coords = pts[0][2]
                    label = coord_text(spec.color, coords.get(spec.color)) if spec.color else None
                    ax.plot([p[0] for p in pts], [p[1] for p in pts], marker="o", ms=3.5,
                            color=colour(coords, i), ls=linestyle(coords), lw=1.1, label=label)
                ax.set_xlabel(COORD_LABELS.get(panel.x, panel.x) or panel.x)
                ylabel = f"max over $\\tau$ of {ylabel}"
            ax.set_ylabel(ylabel)
            if spec.yscale != "linear":
                ax.set_yscale(spec.yscale, nonpositive="mask")
                lo, hi = ax.get_ylim()
                ax.set_ylim(max(lo, hi * 1e-5), hi)  # five decades below the largest value
            ax.grid(True, lw=0.3, alpha=0.6)
            if spec.rows and c == 0:
                ax.set_title(coord_text(spec.rows, rv), loc="left", fontsize=9)
            handles, labels = ax.get_legend_handles_labels()
            new_labels = labels != legend_labels.get(panel.kind)
            if handles and (c == ncols - 1 or panel.kind == "peak") and (r == 0 or new_labels):
                ax.legend(fontsize=7, ncol=2 if len(handles) > 6 else 1, frameon=False)
                legend_labels[panel.kind] = labels
    suptitle = spec.title if not study_label else f"{spec.title}\n{study_label}"
    fig.suptitle(suptitle, fontsize=10)
    fig.tight_layout()
    png = out_stem.with_name(out_stem.name + ".png")
    pdf = out_stem.with_name(out_stem.name + ".pdf")
    fig.savefig(png, dpi=dpi)
    fig.savefig(pdf, metadata={"CreationDate": None, "ModDate": None})
    plt.close(fig)

    seen, sources = set(), []
    for path, ds, coords in used:
        if str(path) in seen:
            continue
        seen.add(str(path))
        sources.append({"path": path.as_posix(), "sha256": _sha256(path),
                        "case": ds.attrs.get("case_name", path.stem), "coords": coords})
    meta = {"id": spec.id, "title": spec.title, "caption": spec.caption, "paper": spec.paper,
            "study": spec.study, "files": [png.as_posix(), pdf.as_posix()], "sources": sources}
    out_stem.with_name(out_stem.name + ".json").write_text(json.dumps(meta, indent=1) + "\n", encoding="utf-8")
    return meta


def _fixed(name: str, loaded: Iterable) -> bool:
    """True when every drawn case has the same value of coordinate ``name``."""
    values = {json.dumps(c.get(name)) for _, _, c in loaded}
    return len(values) <= 1


def describe_function_figure(name: str, func, out_stem: str | os.PathLike) -> dict:
    """Sidecar JSON for a figure drawn by a function without datasets (Chapter 2): its
    title and caption are the function's docstring (first line, first paragraph)."""
    out_stem = Path(out_stem)
    doc = (getattr(func, "__doc__", None) or "").strip()
    paragraph = " ".join(doc.split("\n\n", 1)[0].split()) if doc else name
    meta = {"id": name, "title": doc.splitlines()[0].strip() if doc else name, "caption": paragraph,
            "paper": "Chapter 2" if name.startswith("fig_2") else "", "study": None,
            "files": [out_stem.with_name(out_stem.name + ext).as_posix() for ext in (".png", ".pdf")],
            "sources": [{"function": f"{func.__module__}.{func.__qualname__}"}]}
    out_stem.with_name(out_stem.name + ".json").write_text(json.dumps(meta, indent=1) + "\n",
                                                           encoding="utf-8")
    return meta
