"""The report's content, format-neutral: chapters made of blocks.

A block is a dict with ``kind`` in {"p", "ul", "dl", "pre", "table", "figure",
"missing"}; the HTML and LaTeX templates render the same list of chapters, so the two
formats cannot say different things. All text here is plain text: the templates
escape it.
"""
from __future__ import annotations

import json
import math
import platform
import re
from pathlib import Path
from typing import Any, Iterable, Mapping

from ..provenance import is_cell, printed_decimals

#: chapter key -> table ids, in the order they are shown
CHAPTER_TABLES = {
    "ch2": ("table-2-fit",),
    "ch3": ("table-3.1", "table-3.2", "table-3.3"),
    "appA": ("table-A-comfort",),
    "appB": ("table-B1",),
}

#: chapter key -> figure-name prefixes (lower case); overridable by
#: ``config["report"]["figure_prefixes"]``. The first chapter whose prefix matches wins.
FIGURE_PREFIXES = {
    "ch2": ("fig2", "fig-2", "fig_2", "fig_conference", "fig_fit", "ch2", "roughness", "filter",
            "fit", "psd", "interface"),
    "appA": ("figa", "fig-a", "fig_a", "appa", "app-a", "app_a", "single", "comfort", "ride"),
    "appB": ("figb", "fig-b", "fig_b", "appb", "app-b", "app_b", "normal"),
    "verification": ("verif", "check", "fryba", "closed"),
    "ch3": ("fig3", "fig-3", "fig_3", "ch3", "two", "twospan", "beam", "history", "time"),
}

#: what is known about the paper's printed numbers, by table id: (keyword, plain text).
#: A note is left out when one of the table's own notes already mentions its keyword.
KNOWN_NOTES = {
    "table-3.1": [
        ("2 pi f_v", "With f_a = 2 pi f_v / (l/L) every entry follows from f_v and l/L alone "
         "(f_v = 0.08, l/L = 0.5 gives 1.01); the text's definition f_a = (V/l)/omega_1 would "
         "give entries 2 pi smaller. Methods records the reading."),
    ],
    "table-3.2": [
        ("0.2100", "The paper's VAR[M(L)] = 0.2100 for two contact points is an order of "
         "magnitude above its neighbours in the same column and above the eight-contact value; "
         "it is reported as printed and not used to tune anything."),
        ("time window", "The paper does not state the number of beam modes or the output time "
         "window; maxima depend on the window (the paper's figures run past the exit of the "
         "last axle). Methods lists the choices made here."),
        ("zero time lag", "The roughness model correlates the units' filters at zero time lag "
         "only (paper eqs 2.69-2.72); the exact lag changes the variances (see Methods)."),
    ],
    "table-3.3": [
        ("three decimals", "Same open choices as Table 3.2. The paper prints the two-contact "
         "variances with three decimals and the others with four; differences are printed at "
         "the paper's precision of each value."),
    ],
    "table-A-comfort": [
        ("RMS roughness", "The conference paper quotes the ISO 2631-1 comfort bands in g; its "
         "roughness strength and its stated RMS roughness disagree (see Methods)."),
    ],
    "table-2-fit": [
        ("infinity", "A first-order filter falls as r^-2 like both target spectra, so an "
         "unconstrained least-squares fit diverges (dc and S0 to infinity); the fit pins the "
         "variance or the band. The paper's PSD A-D use S0/L^3 = 3e-9 with dc/L = 1.67-6.67."),
    ],
}


def known_notes(table_id: str, own_notes: Iterable[str]) -> list[str]:
    own = " ".join(own_notes).lower()
    return [text for key, text in KNOWN_NOTES.get(table_id, []) if key.lower() not in own]


def table_title(table_id: str, title: str) -> str:
    """``Table 3.2 <title>`` unless the title already names its table."""
    if re.match(r"^\s*table\b", title, re.I):
        return title
    label = "Table " + (table_id[6:] if table_id.startswith("table-") else table_id)
    return f"{label} {title}".strip()


TITLE = "Dynamics of structures due to a group of vehicles moving on random surfaces"
SUBTITLE = "A reproduction of the research report with gwpaper"

AMBIGUITIES = [
    ("Unsprung mass", "Chapter 3 gives eta = m/(mbar L) = 0.1; the conference paper writes "
     "eta = 0.1 mu. The configuration names the value used."),
    ("Roughness strength vs stated RMS", "q0/L^3 = 0.0625e-6 is said to be 'a road with RMS "
     "roughness = 0.01 m'; that RMS needs q0/L^3 = 1.25e-6 (dc/L = 2.5, L = 20 m). The "
     "strength is used as printed."),
    ("Roughness spectra", "Chapter 2's PSD A-D (S0/L^3 = 3e-9, dc/L = 1.67-6.67) differ from "
     "the conference paper's A/B/C (q0/L^3 = 1.25e-6, 0.25e-6, 0.0625e-6, dc/L = 2.5)."),
    ("Table 3.2, VAR[M(L)]", "0.2100 is an order of magnitude above its neighbours; kept as "
     "printed."),
    ("Unstated numerics", "Number of beam modes, output time window and the split of mass and "
     "stiffness over the eight-unit vehicle are not stated; the configuration fixes them."),
    ("Arrival rate", "f_a = 2 pi f_v/(l/L) reproduces Table 3.1 exactly (f_v = 0.08, "
     "l/L = 0.5 gives 1.01), although the text defines f_a = (V/l)/omega_1."),
    ("Lagged roughness", "Each unit's roughness is a first-order filter; filters are "
     "correlated at zero time lag only (rho = exp(-|d_j - d_k|/dc)), as the paper proposes. "
     "The exact lag (all units on one profile) is checked by Monte Carlo where built."),
]

MODEL_TEXT = [
    "Beam: two equal pinned spans in modal form; antisymmetric modes sin(k pi x) "
    "(f = k^2), symmetric modes from tan b = tanh b (f_2 = 1.5622), each normalised to "
    "unit modal mass; one span for Appendix A (f_k = k^2). Modal damping xi = 0.01.",
    "Vehicles: a series of two-degree-of-freedom units (body M, unsprung mass m, secondary "
    "spring k1 and dashpot c in parallel, primary spring k2 to the surface), spaced along "
    "the wheelbase; contact points move at constant speed.",
    "Roughness: one first-order filter per unit, dc_L h' + h = W, driven by white noises "
    "with strength q0/L^3 correlated as exp(-|d_j - d_k|/dc_L).",
    "Moments: mean m' = A m + C and covariance P' = A P + P A^T + B Q B^T in "
    "nondimensional time tau = V t / L, from static equilibrium on rigid ground.",
    "Responses: v(0.5L), M(0.5L), M(L), S(0.95L) and v''(0.5L)/g, each divided by the "
    "static response of largest magnitude over the passage (dynamic amplification factor, "
    "DAF); RMS = sqrt(E^2 + VAR).",
]


# ---------------------------------------------------------------------------- tables
def _agrees(raw: float | None, paper: str | None) -> bool | None:
    if raw is None or paper is None or (isinstance(raw, float) and math.isnan(raw)):
        return None
    try:
        decimals, expo = printed_decimals(paper)
    except ValueError:
        return None
    p = float(paper)
    if expo:
        exponent = math.floor(math.log10(abs(p))) if p else 0
        half = 0.5 * 10 ** (exponent - decimals)
    else:
        half = 0.5 * 10 ** (-decimals)
    return abs(raw - p) <= half * (1 + 1e-9)


def table_model(table: Mapping[str, Any], cell_numbers: Mapping[str, int]) -> dict:
    """Header rows and body rows (with paper / reproduced / difference triples)."""
    rows = list(table.get("rows", []))
    ncols = max((len(r.get("cells", [])) for r in rows), default=0)
    columns = [str(c) for c in table.get("columns", [])]
    if len(columns) == ncols + 1:
        label_header, col_names = columns[0], columns[1:]
    else:
        label_header, col_names = "", columns + [""] * (ncols - len(columns))
        col_names = col_names[:ncols]
    has_paper = [False] * ncols
    for r in rows:
        for j, c in enumerate(r.get("cells", [])):
            if is_cell(c) and c.get("paper") is not None:
                has_paper[j] = True
    any_paper = any(has_paper)
    header1 = [{"text": label_header, "rowspan": 2 if any_paper else 1, "colspan": 1,
                "cls": "label"}]
    header2 = []
    for j, name in enumerate(col_names):
        if has_paper[j]:
            header1.append({"text": name, "colspan": 3, "rowspan": 1, "cls": "group"})
            header2 += [{"text": "paper", "cls": "paper"}, {"text": "reproduced", "cls": "repro"},
                        {"text": "diff.", "cls": "diff"}]
        else:
            header1.append({"text": name, "colspan": 1, "rowspan": 2 if any_paper else 1,
                            "cls": "group"})
    body, compared = [], []
    for r in rows:
        out = []
        cells = list(r.get("cells", [])) + [""] * (ncols - len(r.get("cells", [])))
        for j, c in enumerate(cells):
            if is_cell(c):
                agree = _agrees(c.get("raw"), c.get("paper"))
                entry = {"kind": "cell", "id": c["id"], "value": c["value"],
                         "num": cell_numbers.get(c["id"]), "paper": c.get("paper"),
                         "difference": c.get("difference"), "agree": agree,
                         "triple": has_paper[j]}
                out.append(entry)
                if c.get("paper") is not None:
                    compared.append({"row": r.get("label", ""), "col": col_names[j] if j < len(col_names) else "",
                                     "paper": c["paper"], "value": c["value"], "raw": c.get("raw"),
                                     "difference": c.get("difference"), "agree": agree, "id": c["id"]})
            else:
                out.append({"kind": "text", "text": "" if c is None else str(c),
                            "colspan": 3 if has_paper[j] else 1})
        body.append({"label": str(r.get("label", "")), "cells": out})
    return {"id": str(table["id"]), "title": table_title(str(table["id"]), str(table.get("title", ""))),
            "caption": str(table.get("caption", "") or ""), "header": [header1, header2] if any_paper
            else [header1], "rows": body, "notes": [str(n) for n in table.get("notes", []) or []],
            "comparison": comparison_text(compared), "any_paper": any_paper,
            "ncols": 1 + sum(3 if p else 1 for p in has_paper)}


def comparison_text(compared: list[dict]) -> list[str]:
    """Plain sentences: how many values agree at the paper's precision, where they differ."""
    if not compared:
        return []
    agree = [c for c in compared if c["agree"]]
    differ = [c for c in compared if c["agree"] is False]
    lines = [f"{len(agree)} of {len(compared)} values agree with the paper at the precision "
             "the paper prints."]
    if differ:
        def rel(c):
            p = float(c["paper"])
            return abs(c["raw"] - p) / abs(p) if p else math.inf
        differ.sort(key=rel, reverse=True)
        parts = []
        for c in differ[:6]:
            r = rel(c)
            rtxt = f"{100 * r:.0f}%" if math.isfinite(r) else "n/a"
            parts.append(f"{c['row']} / {c['col']}: paper {c['paper']}, reproduced {c['value']} "
                         f"({rtxt})")
        more = f" and {len(differ) - 6} more" if len(differ) > 6 else ""
        lines.append("Differences, largest relative first: " + "; ".join(parts) + more + ".")
    return lines


# --------------------------------------------------------------------------- figures
def _docstring_caption(stem: str) -> str | None:
    """Chapter 2 figures carry their caption as the drawing function's docstring."""
    try:
        from ..figures.roughness import ROUGHNESS_FIGURES
    except Exception:  # the figures package may be absent or broken: captions only
        return None
    func = ROUGHNESS_FIGURES.get(stem)
    doc = (getattr(func, "__doc__", None) or "").strip()
    return doc.split("\n\n")[0].replace("\n", " ").strip() or None


_PAPER_FIG = re.compile(r"^\s*Fig(?:ure)?\.?\s*([0-9A-Z]+(?:\.[0-9]+)?)\s*:\s*(.*)$", re.S)


def figure_caption(png: Path, captions: Mapping[str, str], original_stem: str | None = None) -> str:
    """Caption of a figure: config ``report.captions``, a side file (``.caption.txt``,
    ``.txt``, or ``.json`` with title/caption/paper), the drawing function's docstring,
    else the name."""
    stem = original_stem or png.stem
    if stem in captions:
        return str(captions[stem])
    for side in (png.with_suffix(".caption.txt"), png.with_suffix(".txt")):
        if side.exists():
            return side.read_text(encoding="utf-8").strip()
    side = png.with_suffix(".json")
    if side.exists():
        try:
            meta = json.loads(side.read_text(encoding="utf-8"))
        except ValueError:
            meta = None
        if isinstance(meta, Mapping):
            parts = [str(meta[k]).strip().rstrip(".") + "." for k in ("title", "caption") if meta.get(k)]
            if meta.get("paper"):
                parts.append(f"Paper: {meta['paper']}.")
            if parts:
                return " ".join(parts)
    doc = _docstring_caption(stem)
    if doc:
        m = _PAPER_FIG.match(doc)
        return m.group(2).strip() if m else doc
    text = re.sub(r"[_\-]+", " ", stem).strip()
    return text[:1].upper() + text[1:]


def figure_label(stem: str) -> str | None:
    """``Figure 3.2`` for fig-3.2 / fig_3_2, ``Figure B3`` for fig-B3; None otherwise."""
    m = re.match(r"^fig[-_]?(\d+)[._-](\d+)$", stem, re.I)
    if m:
        return f"Figure {m.group(1)}.{m.group(2)}"
    m = re.match(r"^fig[-_]?([A-Z])[-_.]?(\d+)$", stem)
    if m:
        return f"Figure {m.group(1)}{m.group(2)}"
    doc = _docstring_caption(stem)
    m = _PAPER_FIG.match(doc) if doc else None
    return f"Figure {m.group(1)}" if m else None


def assign_figures(figures: Iterable[Path], prefixes: Mapping[str, Iterable[str]],
                   original: Mapping[str, str] | None = None) -> dict:
    """chapter key -> [png paths]; unmatched figures go to ``"other"``."""
    out: dict[str, list[Path]] = {}
    for png in figures:
        name = (original or {}).get(png.stem, png.stem).lower()
        key = next((k for k, pre in prefixes.items()
                    if any(name.startswith(p.lower()) for p in pre)), "other")
        out.setdefault(key, []).append(png)
    return out


# ---------------------------------------------------------------------- verification
def verification_blocks(items: list[tuple[str, Any]], figures: list[dict]) -> list[dict]:
    """Blocks for the verification chapter from results/verification/*.json."""
    blocks: list[dict] = []
    for name, data in items:
        title = name
        checks = None
        if isinstance(data, Mapping):
            title = str(data.get("title", name))
            checks = data.get("checks")
        elif isinstance(data, list):
            checks = data
        blocks.append({"kind": "h", "text": title})
        if isinstance(data, Mapping) and data.get("summary"):
            blocks.append({"kind": "p", "text": str(data["summary"])})
        if isinstance(checks, list) and checks and all(isinstance(c, Mapping) for c in checks):
            keys: list[str] = []
            for c in checks:
                for k in c:
                    if k not in keys:
                        keys.append(str(k))
            rows = [[_fmt_any(c.get(k)) for k in keys] for c in checks]
            blocks.append({"kind": "grid", "columns": keys, "rows": rows,
                           "status": [_status(c) for c in checks]})
        elif isinstance(data, Mapping):
            blocks.append({"kind": "dl", "items": [(str(k), _fmt_any(v)) for k, v in data.items()
                                                   if k not in ("title", "summary")]})
    blocks.extend(figures)
    return blocks


def _status(check: Mapping[str, Any]) -> str | None:
    for k in ("passed", "pass", "ok"):
        if k in check:
            return "pass" if check[k] else "fail"
    return None


def _fmt_any(v: Any) -> str:
    if isinstance(v, float):
        return f"{v:.6g}"
    if isinstance(v, (dict, list)):
        return json.dumps(v, sort_keys=True, default=str)
    return "" if v is None else str(v)


# ----------------------------------------------------------------------------- studies
def studies_list(config: Mapping[str, Any]) -> list[tuple[str, str]]:
    """(study key, label) from ``config["studies"]`` (a mapping or a list of dicts)."""
    return [(k, label) for k, label, _ in studies_details(config)]


def studies_details(config: Mapping[str, Any]) -> list[tuple[str, str, str]]:
    """(study key, label, paper reference) for every study in the config."""
    studies = config.get("studies") or {}
    out = []
    if isinstance(studies, Mapping):
        items = [(k, s) for k, s in studies.items()]
    elif isinstance(studies, list):
        items = [(s.get("name", s.get("id", "")), s) for s in studies if isinstance(s, Mapping)]
    else:
        items = []
    for key, s in items:
        if isinstance(s, Mapping):
            out.append((str(key), str(s.get("label", "") or ""), str(s.get("paper", "") or "")))
        else:
            out.append((str(key), str(s), ""))
    return out


def config_readings(config_text: str) -> list[tuple[str, str]]:
    """The config's ``READING:`` comments: (YAML key path it annotates, text).

    A reading runs from ``READING:`` to the end of its comment block (consecutive
    comment lines, including trailing comments after a value).
    """
    lines = config_text.splitlines()
    out = []
    stack: list[tuple[int, str]] = []  # (indent, key) of the enclosing mappings

    def key_of(line: str):
        m = re.match(r"^(\s*)(- )?([A-Za-z0-9_.\-]+):(?:\s|$)", line)
        # a list item's first key counts as indented past the dash; it is not a path step
        return (len(m.group(1)) + (2 if m.group(2) else 0), "" if m.group(2) else m.group(3)) \
            if m else None

    i = 0
    while i < len(lines):
        line = lines[i]
        k = key_of(line) if not line.lstrip().startswith("#") else None
        if k:
            while stack and stack[-1][0] >= k[0]:
                stack.pop()
            stack.append(k)
        pos = line.find("READING:")
        hash_pos = line.find("#")
        if pos >= 0 and 0 <= hash_pos < pos:
            parts = [line[pos + len("READING"):].lstrip(":").strip()]
            col = hash_pos
            j = i + 1
            while j < len(lines):
                nxt = lines[j]
                h = nxt.find("#")
                if h < 0 or nxt[:h].strip() and h != col:
                    break
                if nxt[:h].strip() == "" or h == col:
                    text = nxt[h + 1:].strip()
                    if not text or "READING:" in text:
                        break
                    parts.append(text)
                    j += 1
                else:
                    break
            where = ".".join(kk for _, kk in stack if kk)
            if hash_pos == len(line) - len(line.lstrip()):  # a comment line: it annotates the next key
                nk = next((key_of(lines[m]) for m in range(j, len(lines))
                           if lines[m].strip() and not lines[m].lstrip().startswith("#")), None)
                if nk:
                    parents = [kk for ind, kk in stack if ind < nk[0] and kk]
                    where = ".".join(parents + ([nk[1]] if nk[1] else []))
            out.append((where, " ".join(p for p in parts if p)))
            i = j
            continue
        i += 1
    return out


def software_items(env: Mapping[str, Any]) -> list[tuple[str, str]]:
    pk = env.get("packages") or {}
    items = [("gwpaper", str(env.get("gwpaper_version"))),
             ("git commit", f"{env.get('git_commit')}" + (" (uncommitted changes)" if env.get("git_dirty")
                                                          else "")),
             ("config sha256", str(env.get("config_sha256"))),
             ("platform", platform.platform())]
    items += [(k, str(v)) for k, v in sorted(pk.items(), key=lambda kv: kv[0].lower())
              if k != "gwpaper"]
    return items


REBUILD = """\
python -m venv .venv && . .venv/bin/activate
pip install -e '.[test]'
snakemake --cores 2            # cases, figures, tables, this report
gwpaper audit                  # re-hash datasets, recompute every table value
gwpaper audit --cell ID        # the whole chain behind one value
snakemake --report report/snakemake.html   # Snakemake's own report"""
