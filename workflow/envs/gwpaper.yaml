# Software for every rule, for users who run `snakemake --use-conda`: the gwpaper package
# of this repository (editable) and its dependencies. Snakemake copies this file to
# .snakemake/conda/<hash>.yaml and conda runs pip in that file's folder, so "../.." is
# the repository root in both places. Without --use-conda the rules use the Python that
# runs Snakemake (README: `pip install -e .`).
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python =3.11
  - numpy >=1.26
  - scipy >=1.11
  - xarray >=2024.1
  - netcdf4 >=1.6
  - matplotlib-base >=3.8
  - jinja2 >=3.1
  - pyyaml >=6
  - pip
  - pip:
      - -e ../..
