"""The optional PDF: latexmk + pdflatex, when a TeX engine is installed.

Without one the report still writes ``gwpaper.tex`` and says why the PDF was skipped.
The compile runs in a scratch directory (aux files never land in ``report/``); only
the PDF, and on failure the log, are copied back.
"""
from __future__ import annotations

import os
import re
import shutil
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path

DEBIAN_PACKAGES = "texlive-latex-base texlive-latex-recommended latexmk"


@dataclass
class PdfResult:
    built: bool
    message: str
    pdf: Path | None = None
    log: Path | None = None


def tex_engine() -> tuple[list[str] | None, str]:
    """(command, description) of the engine to use, or (None, why there is none)."""
    if os.environ.get("GWPAPER_NO_PDF"):
        return None, "GWPAPER_NO_PDF is set"
    latexmk, pdflatex = shutil.which("latexmk"), shutil.which("pdflatex")
    if latexmk and pdflatex:
        return ([latexmk, "-pdf", "-interaction=nonstopmode", "-halt-on-error",
                 "-file-line-error", "-quiet"], "latexmk with pdflatex")
    if pdflatex:
        return [pdflatex, "-interaction=nonstopmode", "-halt-on-error",
                "-file-line-error"], "pdflatex (run three times; latexmk not found)"
    missing = " and ".join(n for n, p in (("latexmk", latexmk), ("pdflatex", pdflatex)) if not p)
    return None, f"no TeX engine: {missing} not on PATH (Debian: apt-get install {DEBIAN_PACKAGES})"


def compile_pdf(tex_path: str | os.PathLike, *, timeout: float = 600) -> PdfResult:
    """Compile ``tex_path`` (figures referenced relative to its folder) to a PDF beside it."""
    tex_path = Path(tex_path).resolve()
    cmd, what = tex_engine()
    out_pdf = tex_path.with_suffix(".pdf")
    if cmd is None:
        if out_pdf.exists():  # a stale PDF must not pass for this build's
            out_pdf.unlink()
        return PdfResult(False, f"skipped the PDF: {what}")
    with tempfile.TemporaryDirectory(prefix="gwpaper-tex-") as tmp:
        work = Path(tmp)
        shutil.copy2(tex_path, work / tex_path.name)
        for child in tex_path.parent.iterdir():  # figures/ and anything else referenced
            if child.is_dir():
                os.symlink(child, work / child.name)
        runs = 1 if "latexmk" in Path(cmd[0]).name else 3
        proc = None
        for _ in range(runs):
            try:
                proc = subprocess.run([*cmd, tex_path.name], cwd=work, capture_output=True,
                                      text=True, errors="replace", timeout=timeout,
                                      stdin=subprocess.DEVNULL)
            except subprocess.TimeoutExpired:
                return PdfResult(False, f"LaTeX timed out after {timeout:.0f} s ({what})")
            if proc.returncode != 0:
                break
        log_src = work / tex_path.with_suffix(".log").name
        built = work / out_pdf.name
        if proc is not None and proc.returncode == 0 and built.exists():
            shutil.copy2(built, out_pdf)
            return PdfResult(True, f"built {out_pdf.name} with {what}", pdf=out_pdf)
        log_dst = tex_path.with_suffix(".log")
        if log_src.exists():
            shutil.copy2(log_src, log_dst)
        tail = ""
        if log_src.exists():
            lines = log_src.read_text(errors="replace").splitlines()
            errs = [ln for ln in lines if ln.startswith("!") or re.match(r"^\S+:\d+: ", ln)]
            tail = " | ".join(errs[:4] if errs else lines[-5:])
        elif proc is not None:
            tail = (proc.stdout + proc.stderr)[-800:]
        if out_pdf.exists():
            out_pdf.unlink()
        return PdfResult(False, f"LaTeX failed ({what}), see {log_dst.name}: {tail}",
                         log=log_dst if log_dst.exists() else None)
