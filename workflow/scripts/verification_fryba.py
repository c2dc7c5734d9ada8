"""rule verification_fryba: moving-force limit vs the closed form (table V3, figure)."""
import os
import sys

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
sys.stdout = sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: F821

from pathlib import Path

from gwpaper import verification as v
from gwpaper.figures import verification as figs
from gwpaper.tables import write_table

sm = snakemake  # noqa: F821
v.fryba_study(sm.output.nc)
write_table(v.table_fryba(sm.output.nc, rule=sm.rule), sm.output.json, sm.output.csv)
figs.fryba(sm.output.nc, Path(sm.output.figure[0]).with_suffix(""), dpi=sm.params.dpi)
print(f"wrote {sm.output.json}")
