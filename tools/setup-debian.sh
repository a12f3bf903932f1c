#!/usr/bin/env bash
# Installs every Debian 12 package that tricert's build, tests and benchmarks need.
# Idempotent and non-interactive: packages already installed are skipped, and
# `apt-get update` runs once, only when something is missing. Run as root (or with sudo).
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build git pkg-config  # toolchain
  libeigen3-dev                                     # linear algebra (model, allocation)
  libsundials-dev                                   # CVODE, ARKODE (integration)
  libboost-dev                                      # Boost.Odeint (benchmark peer), Interval
  librandom123-dev                                  # Philox4x32-10 counter-based streams (common/rng.h)
  libmpfr-dev                                       # correctly rounded interval bounds (doc 02 s2)
  libfixmath-dev                                    # Q16.16 reference library: cross-check of firmware/fixed_point.h (doc 05)
  libcgal-dev                                       # convex hulls of the attainable moment set (doc 02 s4)
  libcli11-dev                                      # command line
  nlohmann-json3-dev                                # result.json
  libtomlplusplus-dev                               # scenario files
  libgtest-dev                                      # tests
  libbenchmark-dev                                  # bench/
  libpagmo-dev                                      # montecarlo/ falsification (CMA-ES)
  libopenmpi-dev openmpi-bin                        # montecarlo/ campaigns across MPI ranks (TRICERT_MPI)
  clang libclang-rt-14-dev                          # fuzz/ (libFuzzer, ASan, UBSan)
  gcc-arm-none-eabi                                 # firmware/target: the Cortex-M7 cross compiler (GCC 12.2)
  libnewlib-arm-none-eabi                           # its C library: newlib-nano, libm, rdimon semihosting
  libstdc++-arm-none-eabi-dev                       # the C++ headers only (<array>, <cstdint>; no libstdc++ linked)
  qemu-system-arm                                   # tricert firmware-check: runs the ELFs on mps2-an500 (Cortex-M7)
  gnuplot-nox                                       # tricert report's plots (doc 06: headless, 5 MB, SVG)
  chromium                                          # the report's browser test (headless) and its screenshot
  libxml2-utils                                     # xmllint: junit.xml against tests/reports/junit.xsd
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages are installed"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
