# Chapter 3 and the conference papers: every study of config/config.yaml expanded into
# named cases (gwpaper.studies.expand), solved a few at a time (gwpaper.studies.cases):
# case -> results/cases/{study}/{case}.nc, beside it the resolved case as YAML and a log.
# One job, rule solve_<study>_<k>, solves up to about `cases_per_job` cases of a study in
# one process (the imports paid once); a case's job is fixed by its name, so editing one
# case reruns the job that holds it only (gwpaper.studies.expand.case_jobs).

for _job in CASE_JOBS:

    rule:
        name:
            _job.rule
        input:
            fits=case_job_fits(_job),
        output:
            nc=[case_file(_job.study, c.name) for c in _job.cases],
            case=[case_file(_job.study, c.name)[: -len(".nc")] + ".yaml" for c in _job.cases],
        params:
            cases=[c.case for c in _job.cases],
            meta=[case_meta(c) for c in _job.cases],
        log:
            job=f"results/logs/cases/{_job.study}/jobs/{_job.index}.log",
            cases=[f"results/logs/cases/{_job.study}/{c.name}.log" for c in _job.cases],
        benchmark:
            f"results/logs/cases/{_job.study}/jobs/{_job.index}.benchmark.tsv"
        resources:
            # a cluster job's memory (workflow/profiles/slurm): 2 x (peak + 180 MB), the peak of
            # a job of cases 462 MB (axle_count_exact_converged: eight units, exact lags)
            mem_mb=1300,
        conda:
            "../envs/gwpaper.yaml"
        script:
            "../scripts/solve_cases.py"
