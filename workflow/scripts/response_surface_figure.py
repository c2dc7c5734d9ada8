"""rule response_surface_figure: the response-surface maps (PNG + PDF + JSON)."""
import sys

sys.stdout = sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: F821

from pathlib import Path

from gwpaper.figures.response_surface import make_figures

sm = snakemake  # noqa: F821
metas = make_figures(sm.input[0], Path(sm.output[0]).parent, dpi=int(sm.params.dpi),
                     bridge=dict(sm.params.bridge), points=list(sm.params.points))
for meta in metas:
    print(meta["id"], meta["title"])
