#!/usr/bin/env bash
# Run by Snakemake inside the new conda environment (from the workflow's working directory,
# the project root): install the squeal_delay package itself, without touching the pinned set.
set -euo pipefail
python -m pip install --no-deps --no-build-isolation .
