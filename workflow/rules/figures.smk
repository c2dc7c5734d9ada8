# Figures, PNG + PDF: Chapter 2 (roughness models, gwpaper.figures.roughness) and the
# response time histories of Chapter 3 and the two conference papers
# (gwpaper.figures.responses), drawn from the NetCDF datasets only.


rule roughness_figure:
    output:
        png="results/figures/{name}.png",
        pdf="results/figures/{name}.pdf",
        meta="results/figures/{name}.json",
    wildcard_constraints:
        name=CH2_FIGURE_PATTERN,
    log:
        "results/logs/figures/{name}.log",
    conda:
        "../envs/gwpaper.yaml"
    script:
        "../scripts/roughness_figure.py"


rule response_figure:
    input:
        figure_inputs,
    output:
        png="results/figures/{figure}.png",
        pdf="results/figures/{figure}.pdf",
        meta="results/figures/{figure}.json",
    params:
        spec=figure_spec,
        label=figure_study_label,
        dpi=config["figures"]["dpi"],
    wildcard_constraints:
        figure=FIGURE_PATTERN,
    log:
        "results/logs/figures/{figure}.log",
    conda:
        "../envs/gwpaper.yaml"
    script:
        "../scripts/response_figure.py"
