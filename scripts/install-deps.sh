#!/usr/bin/env bash
# Installs the Debian 12 packages vidx builds and runs with, if any is missing.
# Runs as root (or through sudo when available).
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config
  libopencv-dev          # OpenCV 4.6 with FFmpeg video I/O and the contrib modules
  libeigen3-dev          # Eigen 3.4
  libsqlite3-dev sqlite3 # SQLite 3.40 (the index) and its shell, for users who want to look inside
  libcli11-dev           # CLI11 argument parsing
  nlohmann-json3-dev     # JSON
  libpugixml-dev         # XML: CVAT and ELAN annotation files
  libgtest-dev libgmock-dev  # GoogleTest
  python3                # the evaluation scripts (scripts/eval-*.sh) format their tables with it
  chromium               # headless browser: the test that opens `vidx report` pages (skipped without it)
  python3-yaml           # the test of the Kubernetes manifest (samples/cluster/vidx-job.yaml)
  parallel               # GNU parallel: samples/cluster/parallel.sh and its test
  slurmctld slurmd slurm-client munge  # a single-node Slurm for the test of samples/cluster/vidx-array.sbatch
)

missing=()
for p in "${PACKAGES[@]}"; do
  [[ "$p" == \#* ]] && continue
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null; then SUDO="sudo"; else
    echo "vidx: these packages are missing and I am not root: ${missing[*]}" >&2
    exit 1
  fi
fi
echo "Installing: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
