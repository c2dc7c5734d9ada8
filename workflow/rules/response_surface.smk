# Response surface (issue 7): max E, max VAR and max (E + 3 sigma) of the beam DAFs over
# a (f_v, l/L) grid, two units on the rail roughness (gwpaper.surface). 1271 cases are
# not 1271 jobs: the l/L columns (all speeds of one column share their time grid and
# are solved as one batch) are split into `chunks` jobs, then one merge job (NetCDF +
# summary JSON for the report) and one figure job. Settings: config
# `response_surface` over RESPONSE_SURFACE_DEFAULTS (config/README.md).
from gwpaper import surface as gw_surface

#: defaults of config `response_surface`: the sweep's (gwpaper.surface.DEFAULTS) plus
#: the workflow's own keys
RESPONSE_SURFACE_DEFAULTS = {
    **gw_surface.DEFAULTS,
    "enabled": True,
    "overlay_study": "high_speed_two_span",  # its (f_v, l/L) cases are drawn as dots
}


def _response_surface_settings():
    given = {**RESPONSE_SURFACE_DEFAULTS, **(config.get("response_surface") or {})}
    workflow_keys = {"enabled": bool(given.pop("enabled")), "overlay_study": given.pop("overlay_study")}
    try:
        sweep = gw_surface.settings(given)
    except InputError as exc:
        raise WorkflowError(f"config/config.yaml: {exc}") from None
    return sweep, workflow_keys


RS_SWEEP, RS_WORKFLOW = _response_surface_settings()
RS_DIR = "results/response_surface"
RS_FIGURES = [f"results/figures/{stem}.{ext}" for stem in ("response-surface-moments", "response-surface-design")
              for ext in ("png", "pdf", "json")]
#: the final files of the response surface (the Snakefile's `all` and the report take them)
RESPONSE_SURFACE_TARGETS = (
    [f"{RS_DIR}/surface.nc", f"{RS_DIR}/summary.json"] + RS_FIGURES if RS_WORKFLOW["enabled"] else []
)


def _rs_points():
    """(f_v, l/L) of the overlay study's cases (the paper's point cases), if any."""
    defaults = config.get("defaults", {})
    points = []
    for c in STUDIES.get(RS_WORKFLOW["overlay_study"], {}).values():
        f_v = gw_studies.get_dotted(c.case, "f_v", gw_studies.get_dotted(defaults, "f_v", 0.08))
        l_L = gw_studies.get_dotted(c.case, "vehicles.length",
                                    gw_studies.get_dotted(defaults, "vehicles.length", 0.5))
        points.append([float(f_v), float(l_L)])
    return sorted({tuple(p) for p in points})


rule response_surface_chunk:
    output:
        nc=f"{RS_DIR}/chunk-{{chunk}}.nc",
    params:
        settings=RS_SWEEP,
        defaults=config.get("defaults", {}),
    wildcard_constraints:
        chunk=r"\d+",
    threads: 1
    log:
        "results/logs/response_surface/chunk-{chunk}.log",
    conda:
        "../envs/gwpaper.yaml"
    script:
        "../scripts/response_surface_chunk.py"


rule response_surface_merge:
    input:
        expand(f"{RS_DIR}/chunk-{{chunk}}.nc", chunk=range(RS_SWEEP["chunks"])),
    output:
        nc=f"{RS_DIR}/surface.nc",
        summary=f"{RS_DIR}/summary.json",
    params:
        bridge=config.get("reference_bridge", {}),
        points=_rs_points(),
        tolerance=config.get("resonance_tolerance", 0.05),
    log:
        "results/logs/response_surface/merge.log",
    conda:
        "../envs/gwpaper.yaml"
    script:
        "../scripts/response_surface_merge.py"


rule response_surface_figure:
    input:
        f"{RS_DIR}/surface.nc",
    output:
        RS_FIGURES,
    params:
        dpi=config.get("figures", {}).get("dpi", 150),
        bridge=config.get("reference_bridge", {}),
        points=_rs_points(),
    log:
        "results/logs/response_surface/figures.log",
    conda:
        "../envs/gwpaper.yaml"
    script:
        "../scripts/response_surface_figure.py"
