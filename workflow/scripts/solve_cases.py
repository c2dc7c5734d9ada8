"""rules solve_<study>_<k>: cases of one study -> results/cases/{study}/{case}.nc (+ .yaml, + log)."""
import time
from pathlib import Path

from gwpaper.errors import report_to_log

job = report_to_log(snakemake)  # noqa: F821  (the job's log, and one line per failure)

from gwpaper.io.dataset import write_netcdf
from gwpaper.studies.cases import read_fit, solve_case, write_case_yaml
from gwpaper.studies.expand import fit_name

sm = snakemake  # noqa: F821
fits = {Path(p).stem: read_fit(p) for p in sm.input.fits}  # results/roughness/{fit}.json
for case, meta, nc, yml, log in zip(sm.params.cases, sm.params.meta, sm.output.nc, sm.output.case, sm.log.cases):
    start = time.perf_counter()
    what = f"rule {sm.rule} (study={meta['study']}, case={meta['case']})"
    job.what = what  # a failure names the case
    resolved, ds = solve_case(dict(case), dict(meta), fits.get(fit_name(case)))
    write_case_yaml(resolved, meta, yml)
    write_netcdf(ds, nc, command=f"Snakemake {what}")
    line = (f"solved {meta['study']}/{meta['case']}: tau_end = {float(ds['tau'].values[-1]):g}, "
            f"{ds.sizes['tau']} points, f_a = {float(ds.attrs.get('f_a', float('nan'))):.4g}, "
            f"{time.perf_counter() - start:.1f} s")
    print(line)
    with open(log, "w", encoding="utf-8") as fh:
        fh.write(line + "\n")
