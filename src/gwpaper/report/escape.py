"""Escaping for the two report formats.

Every string that reaches a template (study labels from the config, table titles,
notes, cell ids, paths) passes through one of these; the templates never write an
unescaped value. ``Raw`` marks text that is already markup (written by this package).
"""
from __future__ import annotations

import json
import re
import unicodedata
from typing import Any

from markupsafe import Markup, escape as _markup_escape


class Raw(str):
    """LaTeX that is already markup: :func:`latex_escape` passes it through."""


def html_escape(value: Any) -> Markup:
    """``& < > " '`` to entities (MarkupSafe); ``Markup`` passes through."""
    return _markup_escape("" if value is None else value)


def json_for_script(obj: Any) -> Markup:
    """JSON safe to embed in ``<script type="application/json">``.

    ``<``, ``>`` and ``&`` become ``\\u003c`` etc., so no string can close the script
    element or open a comment; U+2028/U+2029 are escaped for old JS parsers.
    """
    text = json.dumps(obj, ensure_ascii=False, allow_nan=False, default=str)
    text = (text.replace("&", "\\u0026").replace("<", "\\u003c").replace(">", "\\u003e")
            .replace("\u2028", "\\u2028").replace("\u2029", "\\u2029"))
    return Markup(text)


_LATEX_SPECIAL = {
    "\\": r"\textbackslash{}",
    "&": r"\&",
    "%": r"\%",
    "$": r"\$",
    "#": r"\#",
    "_": r"\_",
    "{": r"\{",
    "}": r"\}",
    "~": r"\textasciitilde{}",
    "^": r"\textasciicircum{}",
    "<": r"\textless{}",
    ">": r"\textgreater{}",
    '"': r"\textquotedbl{}",
    "|": r"\textbar{}",
    "'": r"\textquotesingle{}",
    "`": r"\textasciigrave{}",
    "-": "-{}",  # no -- or --- ligatures in data
    "[": "{[}",  # no optional-argument surprises after \\ or \item
    "]": "{]}",
}

# characters pdflatex (T1 + utf8) cannot typeset by itself
_LATEX_UNICODE = {
    "\u2113": r"\ensuremath{\ell}", "\u03bc": r"\ensuremath{\mu}", "\u03b7": r"\ensuremath{\eta}",
    "\u03be": r"\ensuremath{\xi}", "\u0394": r"\ensuremath{\Delta}", "\u03c4": r"\ensuremath{\tau}",
    "\u03c1": r"\ensuremath{\rho}", "\u03c9": r"\ensuremath{\omega}", "\u03c3": r"\ensuremath{\sigma}",
    "\u03c0": r"\ensuremath{\pi}", "\u03b1": r"\ensuremath{\alpha}", "\u03b2": r"\ensuremath{\beta}",
    "\u03b3": r"\ensuremath{\gamma}", "\u03b4": r"\ensuremath{\delta}", "\u03b5": r"\ensuremath{\varepsilon}",
    "\u03a9": r"\ensuremath{\Omega}", "\u03a3": r"\ensuremath{\Sigma}", "\u03c6": r"\ensuremath{\phi}",
    "\u2212": r"\ensuremath{-}", "\u00d7": r"\ensuremath{\times}", "\u00b1": r"\ensuremath{\pm}",
    "\u2264": r"\ensuremath{\leq}", "\u2265": r"\ensuremath{\geq}", "\u2248": r"\ensuremath{\approx}",
    "\u2192": r"\ensuremath{\rightarrow}", "\u2190": r"\ensuremath{\leftarrow}",
    "\u221e": r"\ensuremath{\infty}", "\u00b7": r"\ensuremath{\cdot}", "\u2026": r"\ldots{}",
    "\u2013": "--", "\u2014": "---", "\u2018": "`", "\u2019": "'", "\u201c": "``", "\u201d": "''",
    "\u00b2": r"\ensuremath{^2}", "\u00b3": r"\ensuremath{^3}", "\u00b0": r"\ensuremath{^\circ}",
    "\u00a0": "~", "\u2032": r"\ensuremath{'}", "\u2033": r"\ensuremath{''}",
    "\u221a": r"\ensuremath{\surd}", "\u2202": r"\ensuremath{\partial}",
}

_LATIN1_OK = re.compile(r"[\u00a1-\u00ff]")


def latex_escape(value: Any) -> str:
    """Escape text for LaTeX (pdflatex with T1 fontenc and utf8 input).

    The ten specials and ``< > " | ' ```, a set of Greek letters and math symbols,
    Latin-1 letters pass through (inputenc handles them); any other non-ASCII
    character is replaced by its Unicode name in brackets, so the document always
    compiles and the reader still sees what was there. ``Raw`` passes through.
    """
    if value is None:
        return ""
    if isinstance(value, Raw):
        return str(value)
    text = str(value)
    out = []
    for ch in text:
        if ch in _LATEX_SPECIAL:
            out.append(_LATEX_SPECIAL[ch])
        elif ord(ch) < 128:
            if ch == "\n":
                out.append(" ")
            elif ch == "\t" or ch.isprintable():
                out.append(ch)
            # other control characters dropped
        elif ch in _LATEX_UNICODE:
            out.append(_LATEX_UNICODE[ch])
        elif _LATIN1_OK.match(ch) and ch not in "\u00ad":
            out.append(ch)
        else:
            name = unicodedata.name(ch, f"U+{ord(ch):04X}")
            out.append(r"\textsf{[" + name.lower() + "]}")
    return "".join(out)


def latex_tt(value: Any) -> str:
    """Escaped typewriter text that may break anywhere (long paths, hashes, ids)."""
    esc = latex_escape(value)
    # allow breaks after / . _ and every 16 characters of long runs
    esc = esc.replace("/", r"/\allowbreak{}").replace(r"\_", r"\_\allowbreak{}")
    esc = re.sub(r"([0-9a-f]{16})(?=[0-9a-f])", r"\1\\allowbreak{}", esc)
    return r"\texttt{" + esc + "}"
