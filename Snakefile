# gwpaper: "Dynamics of structures due to a group of vehicles moving on random surfaces",
# reproduced. `snakemake --cores 2` builds every dataset, figure and table, then the
# report. The physics lives in the gwpaper package; the rules only wire files together.
import os

# Small dense matrices in long sequential loops: one BLAS thread per job is faster than
# two threads fighting over two cores (measured 5-9x on this machine), and jobs already
# run in parallel. Set before any rule imports numpy; a user's own setting wins.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

from snakemake.utils import min_version, validate

min_version("9.0")


configfile: "config/config.yaml"


validate(config, "workflow/schemas/config.schema.yaml")


include: "workflow/rules/common.smk"
# Chapter 2  Random roughness: first-order filters fitted to standard track spectra
include: "workflow/rules/roughness.smk"
# Chapter 3  Two-span beam under series of 2DOF vehicles, and the conference papers:
#            studies -> one NetCDF dataset per case
include: "workflow/rules/cases.smk"
# Verification beyond the paper (issue 6): exact-lag Monte Carlo, modal convergence,
#            moving-force closed form, filter identities (tables V1-V4, figures, summary)
include: "workflow/rules/verification.smk"
# Figures    Ch. 2 roughness models; Ch. 3 Figs 3.2-3.11; road paper A5-A12; normal-speed B3-B5
include: "workflow/rules/figures.smk"
# Tables     2-fit, 3.1, 3.2, 3.3, A-comfort, B1 (JSON with provenance + CSV)
include: "workflow/rules/tables.smk"


# Response surface (issue 7): peak moments over a (f_v, l/L) grid, when its rules exist
if os.path.exists(os.path.join(workflow.basedir, "workflow", "rules", "response_surface.smk")):

    include: "workflow/rules/response_surface.smk"


# Report     HTML / LaTeX with every table value traced to its dataset (issue 5)
if os.path.exists(os.path.join(workflow.basedir, "workflow", "rules", "report.smk")):

    include: "workflow/rules/report.smk"


rule all:
    default_target: True
    input:
        all_case_files(),
        FIGURE_FILES,
        TABLE_FILES,
        verification_targets(),
        response_surface_targets(),
        report_targets(),
