# Conda environment for `snakemake --sdm conda`: the same pins as envs/requirements.txt (runtime only)
# (tests/test_envs.py checks that). After creating it, Snakemake runs
# envs/squeal-delay.post-deploy.sh inside it, which installs this project's package.
name: squeal-delay
channels:
  - conda-forge
  - bioconda
  - nodefaults
dependencies:
  - python=3.11
  - pip
  - setuptools>=77  # PEP 639 licence metadata (pyproject.toml)
  - numpy=2.4.6
  - scipy=1.17.1
  - pandas=3.1.2
  - matplotlib=3.11.2
  - tqdm=4.70.1
  - numba=0.68.1
  - pyarrow=26.0.1
  - pyyaml=6.0.4
  - jsonschema=4.26.0
  - threadpoolctl=3.8.0
  - nptdms=1.13.0
  - asammdf=8.8.28
  - snakemake=9.27.1
  - snakemake-executor-plugin-slurm=2.8.0
  - papermill=2.7.0
  - nbconvert=7.18.0
  - nbformat=5.11.1
  - jinja2=3.1.6
  - ipykernel=7.4.0
  - pip:  # not on conda-forge under their PyPI names
      - soundfile==0.14.0
      - pyuff==2.5.8
      - pyyeti==1.4.7
