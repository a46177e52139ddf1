#!/usr/bin/env bash
# Installs the Debian packages sphlub needs to build and test (Debian 12).
# As root it runs apt-get; otherwise it prints the exact command and stops.
set -euo pipefail
PKGS=(build-essential cmake pkg-config libeigen3-dev libhdf5-dev libgtest-dev libgmock-dev
      googletest libbenchmark-dev libtomlplusplus-dev libcli11-dev libfmt-dev nlohmann-json3-dev
      # reference codes for the cross-checks (tests/test_crosscheck*.cpp, reference/drivers/)
      lammps liblammps-dev libopenmm-dev libopenmm-plugins
      # clients of the run outputs (tests/clients/, `sphlub plot`): h5py, MDAnalysis, ParaView
      # under Xvfb, matplotlib; Debian's /usr/bin/python3
      python3-h5py python3-mdanalysis python3-paraview xvfb xauth python3-matplotlib
      # the studies' campaign workflow (studies/Snakefile)
      snakemake
      # the libFuzzer targets (fuzz/, scripts/fuzz.sh): clang, its libFuzzer and sanitizer
      # runtimes, llvm-symbolizer for the reports
      clang libclang-rt-14-dev llvm-14)
missing=()
for p in "${PKGS[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all build dependencies present"
  exit 0
fi
echo "setup: missing Debian packages: ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "setup: not root. Run this, then retry:" >&2
  echo "  sudo apt-get update && sudo apt-get install -y ${missing[*]}" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: installed ${missing[*]}"
