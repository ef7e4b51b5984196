#!/usr/bin/env bash
# Install the Debian packages Ember needs, if any is missing (--studies: also the peer codes
# the verification studies compare with). Safe to run again:
# with everything present it installs nothing and changes nothing.
set -euo pipefail

packages=(
  libdeal.ii-dev   # deal.II 9.4 with MPI, p4est, PETSc (hypre, MUMPS), SUNDIALS, HDF5, gmsh
  cmake g++ make ccache
  numdiff          # compares test output with tolerances
  gmsh             # meshes .geo scripts
  openmpi-bin      # mpirun for the two-rank tests
  python3 python3-matplotlib  # verification tables and plots
)

# The peer codes of the side-by-side studies in verification/ (not needed to build or test).
if [ "${1:-}" = "--studies" ]; then
  packages+=(lammps)   # verification/bpm_throughput
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all packages present"
  exit 0
fi

echo "setup: installing ${missing[*]}"
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
