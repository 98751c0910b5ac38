#!/usr/bin/env bash
# Set-up (packages, configure, build), then the main job: the sphere scene (MODEL.md §3) with its
# defaults on 2 MPI ranks, its curve, states and summary in results/sphere/, and the figures.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=$here/build
"$here/scripts/setup.sh" "$build"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
cd "$here"
mpirun --oversubscribe -n 2 "$build/apps/sphere" -options_file data/sphere.yaml -output_dir results/sphere
/usr/bin/python3 scripts/plot_sphere.py results/sphere
# The bodies near the contact at the four recorded states, coloured by sigma_z (in E).
/usr/bin/python3 scripts/plot_fields.py results/sphere/fields.h5 sigma_z results/sphere/sigma_z.png \
  --xlim 0 30 --ylim -15 25 --label "a/R0"
