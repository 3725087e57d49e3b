# Software of every rule, for `snakemake --sdm conda` (without it the rules use the current
# environment, e.g. the project's virtualenv).  The project's own package (engine) is
# installed into the environment by hardisks.post-deploy.sh.  Mirrors pyproject.toml.
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python >=3.11
  - numpy >=1.26
  - numba >=0.59
  - llvmlite >=0.42    # engine.layout builds an LLVM call (numba requires it too)
  - xarray >=2024.1
  - netcdf4 >=1.6
  - gsd >=3.2
  - matplotlib-base >=3.8
  - pillow
  - pyyaml
  - scipy >=1.11
  - tqdm >=4.66
  - pygments          # for snakemake --report
  - mkdocs >=1.6,<2   # the documentation's hooks (docs/_hooks/)
  - griffe >=1.0
  - pip
