"""The Snakemake workflow end to end, through the command line, in temporary copies.

A two-case study (small output_points) runs the whole DAG: solve -> figures -> table ->
report; a second run has nothing to do; a changed study reruns only what it touches; a
study added in the config alone gets its figures, tables, report section and audited
cells, and an edit of one figure reruns that figure and the report only; bad configs
stop before any job with a one-line message; `snakemake --lint` is clean. The cluster
path (SLURM) is tests/test_cluster_slurm.py.
"""
from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = [sys.executable, "-m", "snakemake"]

REPO_STUDIES = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())["studies"]


def _alone(study: dict) -> dict:
    """A repository study without the overlays of its companions (not in a tiny config)."""
    figures = {fid: {k: v for k, v in fig.items() if k != "overlay"} for fid, fig in study.get("figures", {}).items()}
    return {**study, "figures": figures}

#: no Chapter 2 figures, no verification section (skipped), no response surface, no PDF:
#: a small, fast DAG
FAST = {"figures": {"chapter2": False}, "response_surface": {"enabled": False},
        "report": {"pdf": "off"}}
TINY = {
    **FAST,
    "defaults": {"output_points": 101},
    "cases_per_job": 1,  # two jobs (one per case: CRC-32 of l0.50_fv0.08 and of l0.50_fv0.12 differ mod 2)
    "studies": {
        "high_speed_two_span": {  # the repository's study (its figures, Table 3.1), two cases
            **_alone(REPO_STUDIES["high_speed_two_span"]),
            "label": "Tiny two-case study",
            "grid": [
                {"key": "vehicles.length", "tag": "l", "values": [0.5]},
                {"key": "f_v", "tag": "fv", "values": [0.08, 0.12]},
            ],
        }
    },
}
CASES = ["l0.50_fv0.08", "l0.50_fv0.12"]
FIGS = ["fig-3.2", "fig-3.3", "fig-3.4", "fig-3.5", "fig-3.6"]


def copy_workflow(dest: Path) -> Path:
    dest.mkdir(parents=True, exist_ok=True)
    shutil.copy2(ROOT / "Snakefile", dest / "Snakefile")
    for folder in ("workflow", "config"):
        shutil.copytree(ROOT / folder, dest / folder,
                        ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
    return dest


def write_config(path: Path, cfg: dict) -> Path:
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    return path


def snakemake(cwd: Path, *args: str, configfile: Path | None = None, timeout: int = 400):
    cmd = [*SNAKEMAKE, *args]
    if configfile is not None:
        cmd += ["--configfile", str(configfile), "--replace-workflow-config"]
    env = {k: v for k, v in os.environ.items() if not k.startswith("SNAKEMAKE")}
    return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout, env=env)


def job_counts(output: str) -> dict[str, int]:
    """The 'Job stats' table of a (dry) run: rule -> count."""
    counts = {}
    for line in output.splitlines():
        m = re.match(r"^([A-Za-z_][A-Za-z0-9_]*)\s+(\d+)$", line.strip())
        if m and m.group(1) != "total":
            counts[m.group(1)] = int(m.group(2))
    return counts


def build(tmp_path_factory, name: str, cfg: dict):
    """The workflow copied to a temporary folder and built with ``cfg`` as its config."""
    work = copy_workflow(tmp_path_factory.mktemp(name) / "repo")
    path = write_config(work / f"{name}.yaml", cfg)
    run = snakemake(work, "--cores", "2", configfile=path)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-3000:]
    return work, path, run


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    return build(tmp_path_factory, "tiny", TINY)


def test_tiny_study_builds_datasets_figures_and_table(built):
    work, _, _ = built
    for case in CASES:
        nc = work / "results" / "cases" / "high_speed_two_span" / f"{case}.nc"
        assert nc.stat().st_size > 0
        assert (nc.with_suffix(".yaml")).exists()
        assert (work / "results" / "logs" / "cases" / "high_speed_two_span" / f"{case}.log").exists()
    import netCDF4

    with netCDF4.Dataset(nc) as ds:  # the history names the rule and the case
        assert re.search(rf"Snakemake rule solve_high_speed_two_span_[01] \(study=high_speed_two_span, "
                         rf"case={re.escape(case)}\) \(gwpaper ", ds.history), ds.history
    for fig in FIGS:
        for ext in ("png", "pdf", "json"):
            assert (work / "results" / "figures" / f"{fig}.{ext}").stat().st_size > 0
    meta = json.loads((work / "results" / "figures" / "fig-3.2.json").read_text())
    assert {s["case"] for s in meta["sources"]} == set(CASES)
    table = json.loads((work / "results" / "tables" / "table-3.1.json").read_text())
    cells = table["rows"][0]["cells"]
    assert [c["value"] for c in cells] == ["1.01", "1.51"]  # the paper's Table 3.1 values
    assert [c["paper"] for c in cells] == ["1.01", "1.51"]
    assert cells[0]["source"]["path"] == "results/cases/high_speed_two_span/l0.50_fv0.08.nc"
    assert (work / "results" / "tables" / "table-3.1.csv").exists()
    # outputs only under results/ (the report writes report/)
    made = {p.name for p in work.iterdir()}
    assert made <= {"Snakefile", "workflow", "config", "tiny.yaml", "results", ".snakemake",
                    "report", "logs"}


def test_the_yaml_a_job_writes_solves_again(built, tmp_path):
    from gwpaper import solve
    import numpy as np
    import xarray as xr

    work, _, _ = built
    case = work / "results" / "cases" / "high_speed_two_span" / "l0.50_fv0.08.yaml"
    again = solve(case)
    with xr.open_dataset(case.with_suffix(".nc")) as ds:
        np.testing.assert_allclose(again["mean"].values, ds["mean"].values, rtol=1e-12)


def test_a_job_of_several_cases_writes_each_case_where_it_belongs(tmp_path_factory):
    """Both cases in one job (cases_per_job 2): each dataset, YAML and log is its own case's."""
    import xarray as xr

    work, _, run = build(tmp_path_factory, "paired", {**TINY, "cases_per_job": 2})
    counts = job_counts(run.stdout + run.stderr)
    assert {r: n for r, n in counts.items() if r.startswith("solve_")} == {"solve_high_speed_two_span_0": 1}
    folder = work / "results" / "cases" / "high_speed_two_span"
    speeds = {}
    for case in CASES:
        with xr.open_dataset(folder / f"{case}.nc") as ds:
            assert ds.attrs["case_name"] == case
            speeds[case] = json.loads(ds.attrs["case_json"])["f_v"]
        assert yaml.safe_load((folder / f"{case}.yaml").read_text())["f_v"] == speeds[case]
        log = (work / "results" / "logs" / "cases" / "high_speed_two_span" / f"{case}.log").read_text()
        assert log.startswith(f"solved high_speed_two_span/{case}:")
    assert speeds == {"l0.50_fv0.08": 0.08, "l0.50_fv0.12": 0.12}


def test_second_run_has_nothing_to_do(built):
    work, cfg, _ = built
    run = snakemake(work, "--cores", "2", "--dry-run", configfile=cfg)
    assert run.returncode == 0, run.stderr[-2000:]
    assert "Nothing to be done" in run.stdout + run.stderr


def test_changing_a_study_reruns_only_the_affected_jobs(built, tmp_path):
    """A case's job is fixed by its name: replacing fv0.12 by fv0.10 reruns the job that held
    fv0.12 (now fv0.10's), not fv0.08's."""
    from gwpaper.studies.expand import case_jobs, expand_studies

    work, _, _ = built
    changed = json.loads(json.dumps(TINY))
    changed["studies"]["high_speed_two_span"]["grid"][1]["values"] = [0.08, 0.10]
    before = {j.rule: [c.name for c in j.cases] for j in case_jobs(expand_studies(TINY), 1)}
    after = {j.rule: [c.name for c in j.cases] for j in case_jobs(expand_studies(changed), 1)}
    assert before == {"solve_high_speed_two_span_0": ["l0.50_fv0.12"], "solve_high_speed_two_span_1": ["l0.50_fv0.08"]}
    assert after == {"solve_high_speed_two_span_0": ["l0.50_fv0.10"], "solve_high_speed_two_span_1": ["l0.50_fv0.08"]}
    cfg = write_config(tmp_path / "changed.yaml", changed)
    run = snakemake(work, "--cores", "2", "--dry-run", configfile=cfg)
    assert run.returncode == 0, run.stderr[-2000:]
    out = run.stdout + run.stderr
    counts = job_counts(out)
    assert {r: n for r, n in counts.items() if r.startswith("solve_")} == {"solve_high_speed_two_span_0": 1}, out[-3000:]
    solves = [j for j in re.split(r"\n(?=(?:local)?rule )", out) if re.match(r"(?:local)?rule solve_", j)]
    assert len(solves) == 1 and "l0.50_fv0.10.nc" in solves[0] and "fv0.08" not in solves[0], solves
    assert counts.get("response_figure") == len(FIGS) and counts.get("study_table") == 1


def _error_line(tmp_path, mutate, prefix: str) -> str:
    """Run TINY changed by ``mutate``: it must fail before any job, on a line with ``prefix``."""
    work = copy_workflow(tmp_path / "repo")
    bad = json.loads(json.dumps(TINY))
    mutate(bad)
    run = snakemake(work, "--cores", "2", configfile=write_config(work / "bad.yaml", bad))
    err = run.stdout + run.stderr
    assert run.returncode != 0 and not (work / "results").exists(), err[-3000:]
    lines = [ln for ln in err.splitlines() if ln.startswith(prefix)]
    assert len(lines) == 1, err[-3000:]
    return lines[0]


def _fig(c):
    return c["studies"]["high_speed_two_span"]["figures"]["fig-3.2"]


def _table(c):
    return c["studies"]["high_speed_two_span"]["tables"]["table-3.1"]


@pytest.mark.parametrize("mutate, expected", [
    (lambda c: c["studies"]["high_speed_two_span"]["grid"][1].__setitem__("values", ["fast"]),
     ["'fast' is not of type 'number'", "studies.high_speed_two_span.grid.1.values.0"]),
    (lambda c: c["studies"]["high_speed_two_span"]["grid"][1].__setitem__("values", [-0.1]),
     ["-0.1 is less than or equal to the minimum of 0", "high_speed_two_span"]),
    (lambda c: c["studies"]["high_speed_two_span"].__setitem__("grd", []),
     ["'grd' was unexpected", "high_speed_two_span"]),
    (lambda c: c["defaults"].__setitem__("output_points", 1),
     ["1 is less than the minimum of 2", "output_points"]),
    (lambda c: _fig(c)["panels"][0].__setitem__("response", "v_md"),
     ["figures.fig-3.2.panels.0.response: 'v_md' is not one of ['v_mid', 'M_mid', 'M_sup', 'S_095', "
      "'a_mid', 'body_acc', 'contact_force']"]),
    (lambda c: _fig(c)["panels"][1].__setitem__("stat", "var"),
     ["figures.fig-3.2.panels.1.stat: 'var' is not one of ['mean', 'variance', 'rms']"]),
    (lambda c: _fig(c).__setitem__("colour", "fv"), ["figures.fig-3.2: ", "'colour' was unexpected",
                                                       "(did you mean 'color'?)"]),
    (lambda c: c["studies"]["high_speed_two_span"]["figures"].__setitem__("figure-1", _fig(c)),
     ["studies.high_speed_two_span.figures: 'figure-1' does not match"]),
    (lambda c: _table(c)["cell"].__setitem__("reduce", "mean"),
     ["tables.table-3.1.cell.reduce: 'mean' is not one of ['max', 'min', 'maxabs']"]),
    (lambda c: _table(c).__setitem__("flag", "resonant"),
     ["tables.table-3.1.flag: 'resonant' is not one of ['resonance']"]),
], ids=["wrong-type", "out-of-range", "unknown-study-key", "defaults-range", "figure-response",
        "figure-stat", "figure-key", "figure-id", "table-reduce", "table-flag"])
def test_bad_config_stops_before_any_job(tmp_path, mutate, expected):
    line = _error_line(tmp_path, mutate, "Error validating config file: ")
    for text in expected:
        assert text in line


@pytest.mark.parametrize("mutate, expected", [
    (lambda c: _fig(c).__setitem__("rows", "wheelbase"),
     "studies.high_speed_two_span.figures.fig-3.2.rows: 'wheelbase' is not a coordinate of study "
     "high_speed_two_span; its coordinates: l, fv"),
    (lambda c: _fig(c).__setitem__("overlay", [{"study": "high_speed", "label": "x"}]),
     "fig-3.2.overlay[0].study: 'high_speed' is not a study; studies: high_speed_two_span"),
    (lambda c: _table(c)["columns"][0].__setitem__("each", "f_v"),
     "tables.table-3.1.columns[0].each: 'f_v' is not a coordinate of study high_speed_two_span; "
     "its coordinates: l, fv"),
    (lambda c: _table(c)["cell"].__setitem__("study", "axle_count"),
     "tables.table-3.1.cell.study: 'axle_count' is not a study; studies: high_speed_two_span"),
    (lambda c: _table(c).__setitem__("where", {"fv": 0.10}),
     "tables.table-3.1: no cell reads a case of study high_speed_two_span"),
    (lambda c: c["studies"]["high_speed_two_span"]["figures"].__setitem__("fig-V1", _fig(c)),
     "studies.high_speed_two_span: fig-V1 is the id of a figure or table drawn by code"),
], ids=["coordinate", "overlay-study", "table-coordinate", "cell-study", "no-case", "code-id"])
def test_bad_reference_stops_before_any_job(tmp_path, mutate, expected):
    assert expected in _error_line(tmp_path, mutate, "invalid config: ")


def test_lint_passes(tmp_path):
    work = copy_workflow(tmp_path / "repo")  # the repository's own config
    run = snakemake(work, "--lint", timeout=200)
    out = run.stdout + run.stderr
    assert run.returncode == 0, out[-4000:]
    assert "Lints for" not in out, out[-4000:]


def test_verification_only_with_its_config_section(built):
    _, _, run = built
    counts = job_counts(run.stdout + run.stderr)
    assert not any(rule.startswith(("verification", "response_surface")) for rule in counts), counts


def test_repository_config_plans_verification_converged_tables_and_report(tmp_path):
    work = copy_workflow(tmp_path / "repo")
    run = snakemake(work, "--cores", "2", "--dry-run")
    out = run.stdout + run.stderr
    assert run.returncode == 0, out[-3000:]
    counts = job_counts(out)
    assert counts["verification_montecarlo"] == 5 and counts["verification_summary"] == 1
    assert counts["verification_moments"] == 1  # the one-unit control; the others are axle_count's
    assert counts["study_table"] == 8 and counts["arrival_grid"] == 1 and counts["table_2_fit"] == 1
    assert counts["response_figure"] == 26 and counts["report"] == 1 and counts["audit"] == 1
    jobs = re.split(r"\n(?=rule )", out)  # one block per planned job
    tables = [j for j in jobs if "rule study_table:" in j and re.search(r"table=table-3\.[23]\b", j)]
    assert len(tables) == 2
    for j in tables:
        assert "results/cases/axle_count/two_fv0." in j
        assert "results/cases/axle_count_converged/two_fv0." in j
        assert "results/cases/axle_count_converged/eight_fv0." in j
    report = next(j for j in jobs if "rule report:" in j)
    for f in ("results/tables/table-V1.json", "results/verification/summary.json", "results/tables/table-V6.json", "results/tables/table-V7.json",
              "results/figures/fig-V2.png", "results/tables/table-3.2.json", "results/tables/table-F-braking-hslm.json"):
        assert f in report, f


# ------------------------------------------------------------------ a study added in the config
NEW = {
    **FAST,
    "defaults": {"output_points": 51},
    "studies": {
        # no figures, no tables: the defaults (peaks against mu, one line per f_v)
        "heavy_units": {
            "label": "Heavier units & a <stiffer> 50% suspension",
            "description": "Two masses $\\mu$ by two speeds, beyond the paper.",
            "grid": [{"key": "vehicles.mu", "tag": "mu", "values": [0.2, 0.4]},
                     {"key": "f_v", "tag": "fv", "values": [0.08, 0.12]}],
        },
        # the same grid with more beam damping, drawn and tabulated against the first
        "heavy_units_damped": {
            "label": "Heavier units, beam damping 2%",
            "base": {"beam": {"damping": 0.02}},
            "grid": [{"key": "vehicles.mu", "tag": "mu", "values": [0.2, 0.4]},
                     {"key": "f_v", "tag": "fv", "values": [0.08, 0.12]}],
            "figures": {"fig-F-damping": {
                "title": "Peak midspan moment against speed, 2% and 1% beam damping",
                "panels": [{"stat": "mean", "response": "M_mid", "kind": "peak", "x": "fv",
                            "x_units": "km/h", "scale": 2.5, "units": "MN m"},
                           {"stat": "variance", "response": "M_mid"}],
                "color": "mu", "style": "fv",
                "overlay": [{"study": "heavy_units", "label": "damping 1%", "style": ":"}]}},
            "tables": {"table-F-damping": {
                "title": "Peak midspan moment, 2% against 1% beam damping",
                "rows": [{"each": "case", "label": "mu = {mu}, f_v = {fv} ({speed})"}],
                "columns": [{"label": "V", "text": "speed"},
                            {"id": "M_mid/E", "label": "2%", "response": "M_mid", "stat": "mean",
                             "fmt": ".3f"},
                            {"id": "M_mid/E_1pc", "label": "1%", "response": "M_mid", "stat": "mean",
                             "fmt": ".3f", "study": "heavy_units", "compare": "M_mid/E"}]}},
        },
    },
}


@pytest.fixture(scope="module")
def new_study(tmp_path_factory):
    return build(tmp_path_factory, "new", NEW)[:2]


def test_a_study_added_in_the_config_is_drawn_tabulated_reported_and_audited(new_study):
    work, _ = new_study
    figure = json.loads((work / "results" / "figures" / "fig-F-heavy-units.json").read_text())
    assert figure["study"] == "heavy_units" and len(figure["sources"]) == 4
    table = json.loads((work / "results" / "tables" / "table-F-heavy-units.json").read_text())
    assert [r["label"] for r in table["rows"]] == ["mu = 0.20, fv = 0.08", "mu = 0.20, fv = 0.12",
                                                   "mu = 0.40, fv = 0.08", "mu = 0.40, fv = 0.12"]
    assert len(table["columns"]) == 11 and table["rows"][0]["cells"][0]["id"] == \
        "table-F-heavy-units/mu0.20_fv0.08/v_mid/E"
    html = (work / "report" / "index.html").read_text()
    further = re.search(r'<section class="chapter" id="further">(.*?)</section>', html, re.S).group(1)
    assert "<h3>Heavier units &amp; a &lt;stiffer&gt; 50% suspension</h3>" in further
    assert 'id="fig-F-heavy-units"' in further and 'id="table-F-heavy-units"' in further
    assert 'data-cell-id="table-F-heavy-units/mu0.40_fv0.12/M_sup/VAR"' in further
    assert "its cases also fill Table F-damping, Figure F-damping." in further
    prov = json.loads((work / "report" / "provenance.json").read_text())
    ids = {c["id"] for c in prov["cells"]}
    assert len([i for i in ids if i.startswith("table-F-heavy-units/")]) == 40
    assert len([i for i in ids if i.startswith("table-F-damping/")]) == 8
    assert (work / "report" / "audit.txt").read_text().strip() == f"{len(prov['cells'])} cells verified"
    tex = (work / "report" / "gwpaper.tex").read_text()
    assert r"\subsection*{Heavier units \& a \textless{}stiffer\textgreater{} 50\% suspension}" in tex


def test_a_figure_overlays_a_companion_study_and_a_table_takes_its_columns(new_study):
    work, _ = new_study
    figure = json.loads((work / "results" / "figures" / "fig-F-damping.json").read_text())
    assert sorted({s["path"].split("/")[2] for s in figure["sources"]}) == ["heavy_units", "heavy_units_damped"]
    assert len(figure["sources"]) == 8
    table = json.loads((work / "results" / "tables" / "table-F-damping.json").read_text())
    row = table["rows"][0]
    assert row["label"] == "mu = 0.20, f_v = 0.08 (253 km/h)" and row["cells"][0] == "253 km/h"
    own, other = row["cells"][1], row["cells"][2]
    assert own["source"]["path"] == "results/cases/heavy_units_damped/mu0.20_fv0.08.nc"
    assert other["source"]["path"] == "results/cases/heavy_units/mu0.20_fv0.08.nc"
    assert other["study"] == "heavy_units" and other["raw"] > own["raw"]  # less damping, larger peak
    assert any(n.startswith("1% against 2%, row by row") for n in table["notes"])


def test_editing_one_figure_reruns_that_figure_and_the_report_only(new_study):
    work, cfg = new_study
    original = cfg.read_text()
    try:  # the config edited in place, as a user does
        edited = json.loads(json.dumps(NEW))
        edited["studies"]["heavy_units_damped"]["figures"]["fig-F-damping"]["title"] = "Another title"
        write_config(cfg, edited)
        run = snakemake(work, "--cores", "2", "--dry-run", configfile=cfg)
        out = run.stdout + run.stderr
        assert run.returncode == 0, out[-3000:]
        assert job_counts(out) == {"response_figure": 1, "report": 1, "audit": 1, "all": 1}, out[-3000:]
        assert "wildcards: figure=fig-F-damping" in out
        # a table's entry likewise: that table and the report; solving stays untouched
        edited = json.loads(json.dumps(NEW))
        edited["studies"]["heavy_units_damped"]["tables"]["table-F-damping"]["columns"][1]["fmt"] = ".4f"
        write_config(cfg, edited)
        run = snakemake(work, "--cores", "2", "--dry-run", configfile=cfg)
        out = run.stdout + run.stderr
        assert job_counts(out) == {"study_table": 1, "report": 1, "audit": 1, "all": 1}, out[-3000:]
        assert "wildcards: table=table-F-damping" in out
    finally:
        cfg.write_text(original)
