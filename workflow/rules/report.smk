# The report (issue 5): report/index.html, report/gwpaper.tex, report/provenance.json,
# and report/gwpaper.pdf where a TeX engine exists. The PDF is not a declared output
# (it may be absent); report/pdf_status.txt says whether it was built or why not.
#
# Inputs, looked up when the DAG is built (all optional globals of the other rule files):
#   TABLE_JSON                the table JSON files this config makes (default: REPORT_TABLE_IDS)
#   FIGURE_FILES              figure files the report shows (PNG, with PDF and .json side files)
#   VERIFICATION_TARGETS      verification.smk's files (issue 6): its tables V1-V4 (JSON),
#                             summary.json, figures; datasets and CSVs are passed over
#   RESPONSE_SURFACE_TARGETS  response_surface.smk's files (issue 7): summary.json, figures
# Without figures, verification or response surface the report still builds and says
# what is missing.
import sys as _report_sys

#: the tables the report places in its chapters (common.smk's report_targets() checks them)
REPORT_TABLE_IDS = ["table-2-fit", "table-3.1", "table-3.2", "table-3.3", "table-A-comfort", "table-B1"]


rule report:
    input:
        tables=lambda wildcards: list(globals().get("TABLE_JSON")
                                      or [f"results/tables/{t}.json" for t in REPORT_TABLE_IDS]),
        figures=lambda wildcards: list(globals().get("FIGURE_FILES", [])),
        verification=lambda wildcards: list(globals().get("VERIFICATION_TARGETS") or []),
        response_surface=lambda wildcards: list(globals().get("RESPONSE_SURFACE_TARGETS") or []),
        config=globals().get("CONFIG_FILE", "config/config.yaml"),
    output:
        html=report("report/index.html", caption="../report/report.rst", category="Report",
                    labels={"document": "HTML report"}),
        tex=report("report/gwpaper.tex", caption="../report/report_tex.rst", category="Report",
                   labels={"document": "LaTeX source"}),
        provenance=report("report/provenance.json", caption="../report/provenance.rst",
                          category="Report", labels={"document": "provenance records"}),
        pdf_status="report/pdf_status.txt",
    params:
        pdf=config.get("report", {}).get("pdf", "auto"),
    log:
        "logs/report.log",
    conda:
        "../envs/gwpaper.yaml"
    script:
        "../scripts/report.py"


rule audit:
    """gwpaper audit over the built report: fails the run if any value does not check."""
    input:
        provenance=rules.report.output.provenance,
        html=rules.report.output.html,
    output:
        "report/audit.txt",
    params:
        python=_report_sys.executable,
    log:
        "logs/audit.log",
    conda:
        "../envs/gwpaper.yaml"
    shell:
        "{params.python} -m gwpaper.cli audit {input.provenance} --html {input.html} "
        "> {output}.tmp 2> {log} && mv {output}.tmp {output} || "
        "(cat {output}.tmp >> {log}; rm -f {output}.tmp; exit 1)"
