"""rule verification_modes: modal convergence (2..20 modes, both response methods)."""
import os
import sys

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
sys.stdout = sys.stderr = open(snakemake.log[0], "w", buffering=1)  # noqa: F821

from pathlib import Path

from gwpaper import verification as v
from gwpaper.figures import verification as figs
from gwpaper.tables import write_table

sm = snakemake  # noqa: F821
case = dict(sm.params.case)
v.modal_convergence(case, sm.output.nc)
write_table(v.table_modes(sm.output.nc, case, rule=sm.rule), sm.output.json, sm.output.csv)
figs.modal_convergence(sm.output.nc, Path(sm.output.figure[0]).with_suffix(""), dpi=sm.params.dpi)
print(f"wrote {sm.output.json}")
