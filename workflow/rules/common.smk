# Shared helpers of the workflow: the studies expanded into cases, the target lists and
# the input functions. Only functions and constants live here (the rules are in the
# topic files), so `snakemake --lint` can tell them apart.
#
# Exported to the topic files -
#   STUDIES         study -> case name -> Case (every case validated by the solver's schema)
#   STUDY_FIGURES   figure id -> the resolved `figures:` entry of its study (or its default)
#   STUDY_TABLES    table id -> the resolved `tables:` entry of its study (or its default)
#   REPORT_SECTIONS one per study: label, description, its items and the tables it feeds
#   FIGURE_FILES    every figure file the config makes (PNG, PDF and the JSON captions)
#   TABLE_IDS       the table ids the config makes; TABLE_JSON / TABLE_FILES their files
#   IRI_ITEMS       the ids drawn by the IRI rules (iri.smk: table-A1, table-A-iri, fig-A-iri-profile)
#   CONFIG_FILE     the config file in use (config/config.yaml or the --configfile)
import re

from snakemake.exceptions import WorkflowError

from gwpaper.errors import InputError
from gwpaper.model.case import DEFAULT_CASE
from gwpaper.studies import expand as gw_studies
from gwpaper.util import get_dotted
from gwpaper.studies import interface_sweep as gw_interface_sweep
from gwpaper.studies import iri as gw_iri
from gwpaper.studies import outputs as gw_outputs
from gwpaper.studies.tables import fit as gw_fit_table
from gwpaper.studies.tables.layout import layout_cases


def _expand_config():
    """Every study expanded into its cases, each case validated by the solver's schema."""
    try:
        expanded = gw_studies.expand_studies(config)
        gw_studies.validate_cases(expanded, config["roughness"]["fits"])
    except InputError as exc:
        raise WorkflowError(f"invalid config: {exc}") from None
    return expanded


#: study -> case name -> gwpaper.studies.expand.Case
STUDIES = _expand_config()
#: fit name -> {spectrum, span_m, label}
FITS = config["roughness"]["fits"]
#: table-2-fit: {span_m, spectra, stages}, every filter fitted to each spectrum (rule fit_filters)
FIT_TABLE = config["roughness"]["table"]
FILTERS_DATASET = "results/roughness/table/filters.nc"  # a folder of its own: no config fit name can reach it


def _config_file():
    files = [str(f) for f in (getattr(workflow, "overwrite_configfiles", None) or [])]
    return files[0] if files else "config/config.yaml"


#: the config file in use
CONFIG_FILE = _config_file()


def _alternatives(names):
    return "|".join(re.escape(n) for n in names) or "(?!)"


STUDY_PATTERN = _alternatives(STUDIES)
CASE_PATTERN = "[A-Za-z0-9][A-Za-z0-9._-]*"
FIT_PATTERN = _alternatives(FITS)


# ------------------------------------------------------------------ cases
def case_file(study, case):
    return f"results/cases/{study}/{case}.nc"


def all_case_files():
    return [case_file(s, c) for s, cases in STUDIES.items() for c in cases]


#: the cases in jobs (rules solve_<study>_<k>, cases.smk): a study's cases a few per process
CASE_JOBS = gw_studies.case_jobs(STUDIES, config["cases_per_job"])


def case_meta(c):
    """What a case's dataset records of it besides its case dict."""
    return {"study": c.study, "case": c.name, "coords": dict(c.coords)}


def case_job_fits(job):
    """The roughness fits the job's cases take their roughness from (fit -> solve)."""
    return sorted({f"results/roughness/{c.fit}.json" for c in job.cases if c.fit})


# ------------------------------------------------------------------ figures and tables
def _study_outputs():
    """Every study's figures and tables (declared, or the defaults), references checked."""
    try:
        return gw_outputs.study_outputs(config, STUDIES)
    except InputError as exc:
        raise WorkflowError(f"invalid config: {exc}") from None


STUDY_FIGURES, STUDY_TABLES = _study_outputs()
#: one report section per study (gwpaper.studies.outputs.study_sections), after the IRI's
#: (Appendix A: the road paper's Table 1 before its study)
REPORT_SECTIONS = ([gw_iri.report_section()] if "iri" in config else []) + gw_outputs.study_sections(
    config, STUDY_FIGURES, STUDY_TABLES, STUDIES)
#: Chapter 2's own sections: the fit table with what it shows (config roughness.table) and the
#: interfaces computed (config interfaces); the other Chapter 2 items stand without one
REPORT_SECTIONS += ([gw_fit_table.report_section()] if config["roughness"]["table"]["spectra"] else []) + (
    [gw_interface_sweep.report_section()] if "interfaces" in config else [])


def _chapter2_figures():
    if not config["figures"].get("chapter2", True):
        return []
    from gwpaper.figures.roughness import ROUGHNESS_FIGURES

    return list(ROUGHNESS_FIGURES)


CH2_FIGURES = _chapter2_figures()
#: Chapter 2's interfaces computed (roughness.smk, config `interfaces`): drawn from a dataset of its own
CH2_COMPUTED = [gw_interface_sweep.FIGURE_ID] if "interfaces" in config else []
#: the ids the IRI rules draw (iri.smk), when the config has an `iri` section
IRI_ITEMS = list(gw_iri.ITEM_IDS) if "iri" in config else []


def _check_ids():
    """Ids drawn by code (Chapter 2, IRI, verification V, response surface S, checking a bridge R,
    readings P) are not a study's."""
    for item in [*STUDY_FIGURES, *STUDY_TABLES]:
        if (item in CH2_FIGURES or item in gw_iri.ITEM_IDS or item in ("table-2-fit", gw_interface_sweep.FIGURE_ID)
                or re.match(r"^(fig|table)-[VSRP]", item)):
            study = (STUDY_FIGURES.get(item) or STUDY_TABLES[item])["study"]
            raise WorkflowError(f"invalid config: studies.{study}: {item} is the id of a figure or "
                                "table drawn by code (Chapter 2, IRI, V: verification, S: response "
                                "surface, R: checking a bridge, P: what the paper computed); choose "
                                "another (README, 'Naming')")


_check_ids()
CH2_FIGURE_PATTERN = _alternatives(CH2_FIGURES)
FIGURE_PATTERN = _alternatives(STUDY_FIGURES)


def figure_inputs(wildcards):
    """The figure's cases and its overlay studies' matching cases."""
    return [case_file(c.study, c.name)
            for c in gw_outputs.figure_cases(STUDY_FIGURES[wildcards.figure], STUDIES)]


def figure_spec(wildcards):
    """The figure's entry: a change to it reruns this figure only."""
    return STUDY_FIGURES[wildcards.figure]


def figure_study_label(wildcards):
    return config["studies"][STUDY_FIGURES[wildcards.figure]["study"]]["label"]


def figure_bridge(wildcards):
    """The reference bridge, for a figure with a panel in km/h (None otherwise)."""
    panels = STUDY_FIGURES[wildcards.figure]["panels"]
    return config["reference_bridge"] if any(p.get("x_units") for p in panels) else None


FIGURE_FILES = (
    [f"results/figures/{name}.{ext}" for name in CH2_FIGURES + CH2_COMPUTED for ext in ("png", "pdf", "json")]
    + [f"results/figures/{fid}.{ext}" for fid in STUDY_FIGURES for ext in ("png", "pdf", "json")]
    + [f"results/figures/{fid}.{ext}" for fid in IRI_ITEMS if fid.startswith("fig-") for ext in ("png", "pdf", "json")]
)

GRID_TABLES = [t for t, entry in STUDY_TABLES.items() if "arrival_grid" in entry]
STUDY_TABLE_PATTERN = _alternatives(STUDY_TABLES)
GRID_TABLE_PATTERN = _alternatives(GRID_TABLES)


def table_inputs(wildcards):
    """The paper's values and the cases the table's cells read (an arrival grid: its grid)."""
    table = STUDY_TABLES[wildcards.table]
    if table["id"] in GRID_TABLES:
        return {"paper": "config/paper_values.yaml", "grid": f"results/tables/{table['id']}.nc"}
    return {"paper": "config/paper_values.yaml",
            "cases": [case_file(c.study, c.name) for c in layout_cases(table, STUDIES)]}


def table_spec(wildcards):
    """The table's entry: a change to it reruns this table only."""
    return STUDY_TABLES[wildcards.table]


def table_settings(wildcards):
    """The parts of the config a table uses besides its entry (rerun triggers too)."""
    table = STUDY_TABLES[wildcards.table]
    lines = [*table.get("rows", []), *table.get("columns", []), table.get("cell") or {}]
    out = {"bridge": config["reference_bridge"]}
    if table.get("flag") == "resonance" or table["id"] in GRID_TABLES:
        out["tolerance"] = config["resonance_tolerance"]
    if any(line.get("text") == "comfort" for line in lines):
        out["comfort"] = config["comfort"]
    if table["id"] in GRID_TABLES:  # the (l/L, f_v) its study solves, listed in a note
        out["solved"] = [(get_dotted(c.case, "vehicles.length", DEFAULT_CASE["vehicles"]["length"]),
                          c.case.get("f_v", DEFAULT_CASE["f_v"])) for c in STUDIES[table["study"]].values()]
    return out


def fit_files(ext):
    return {name: f"results/roughness/{name}.{ext}" for name in FITS}


#: the tables this config makes (the report reads TABLE_JSON)
TABLE_IDS = (["table-2-fit"] if FIT_TABLE["spectra"] else []) + [t for t in IRI_ITEMS if t.startswith("table-")] + list(STUDY_TABLES)
TABLE_JSON = [f"results/tables/{t}.json" for t in TABLE_IDS]
TABLE_FILES = TABLE_JSON + [f"results/tables/{t}.csv" for t in TABLE_IDS]


# ------------------------------------------------------------------ verification
def verification_figure_files(stem):
    """PNG, PDF and JSON caption of a verification figure."""
    return [f"results/figures/{stem}.{ext}" for ext in ("png", "pdf", "json")]


def verification_table_files(table_id):
    """JSON (provenance cells) and CSV of a verification table."""
    return [f"results/tables/{table_id}.{ext}" for ext in ("json", "csv")]


def verification_moment_file(name):
    """The moment (lag-model) dataset of a lag case: the axle_count study's own dataset
    (the one Tables 3.2/3.3 read) where it exists, else solved by the verification rules."""
    if name in STUDIES.get("axle_count", {}):
        return case_file("axle_count", name)
    return f"results/verification/lag_model/moments/{name}.nc"
