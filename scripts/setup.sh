#!/usr/bin/env bash
# Install winkrock's build dependencies from Debian's packages (idempotent).
# `setup.sh mpi` adds OpenMPI (winkrock sweep on MPI ranks: -DWR_MPI=ON).
set -euo pipefail
pkgs=(build-essential cmake libsundials-dev libsuitesparse-dev libyaml-dev liblapack-dev libnlopt-dev libmatio-dev zlib1g-dev libcsv-dev clang libclang-rt-14-dev valgrind python3-matplotlib python3-numpy python3-scipy python3-yaml)
[ "${1:-}" = mpi ] && pkgs+=(libopenmpi-dev openmpi-bin)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  echo "setup: installing ${missing[*]}"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
