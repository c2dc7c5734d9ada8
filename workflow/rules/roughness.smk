# Chapter 2: the first-order roughness filter fitted to standard track spectra.
# One job per fit; cases that say `roughness: {fit: NAME}` depend on its JSON.


rule fit_roughness:
    output:
        json="results/roughness/{fit}.json",
        nc="results/roughness/{fit}.nc",
    params:
        fit=lambda wildcards: FITS[wildcards.fit],
        reading=config["roughness"]["case_parameters"],
    wildcard_constraints:
        fit=FIT_PATTERN,
    log:
        "results/logs/roughness/{fit}.log",
    conda:
        "../envs/gwpaper.yaml"
    script:
        "../scripts/fit_roughness.py"
