#!/usr/bin/env bash
# Installs every Debian 12 package flexgrip needs to build, test and run.
# apt-get only; run as root on a fresh machine. Safe to run again.
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config git
  libeigen3-dev            # dense/sparse linear algebra
  libsundials-dev          # KINSOL (nonlinear), IDA (time integration)
  libsuitesparse-dev       # CHOLMOD, KLU, UMFPACK
  libopenblas-dev          # optimised BLAS/LAPACK for supernodal CHOLMOD
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev   # meshing
  libosmesa6-dev           # off-screen OpenGL rendering
  libpng-dev               # PNG output
  libplplot-dev plplot-driver-cairo fonts-dejavu-core   # plots (TrueType text through cairo)
  libgtest-dev libgmock-dev libbenchmark-dev        # tests and benchmarks
  libcli11-dev             # command-line parsing
  libtomlplusplus-dev      # study files (TOML)
  libyaml-cpp-dev          # study files (YAML)
  libceres-dev             # bounded nonlinear least squares (flexgrip calibrate)
  libgsl-dev               # Sobol sequence, normal quantile (flexgrip sweep)
  libnlopt-dev             # constrained design optimisation: SLSQP, MMA, COBYLA (flexgrip optimize)
  libopenmpi-dev openmpi-bin                        # flexgrip sweep across MPI ranks (mpirun)
  gmsh calculix-ccx                                 # the tests load the exported .msh and run the .inp deck
  man-db jq                                         # the install tests render the manual page, read the CLI's JSON
  nlohmann-json3-dev       # JSON output
  libfmt-dev               # formatting
  nettle-dev               # SHA-256 (stage cache keys), base64 (self-contained report.html)
  libcmark-gfm-dev libcmark-gfm-extensions-dev      # Markdown → HTML (report.html, GitHub tables)
  clang-14 libclang-rt-14-dev                       # libFuzzer target for the study parser (CI)
  clang-format-14                                   # the formatting check (scripts/check-format.sh, CI)
  python3-dev pybind11-dev                          # the flexgrip Python module (docs/python.md)
  python3-numpy python3-pytest python3-matplotlib   # its tests (pytest) and examples/python/
  python3-vtk9                                      # the tests read the .vtu and .pvd files with VTK, as ParaView does
)

export DEBIAN_FRONTEND=noninteractive
if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps.sh: run as root (apt-get needs it)" >&2
  exit 1
fi
apt-get update -q
apt-get install -y -q --no-install-recommends "${packages[@]}"
