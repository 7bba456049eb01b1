#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# One-command setup on Debian 12: installs the packages ordo needs (when missing), configures,
# builds, then either runs the main job (`demo`) or the test suite (`test`).
#   bash scripts/dev.sh demo     # install + build + run the main job
#   bash scripts/dev.sh test     # install + build + ctest (what CI runs)
# Environment: BUILD_DIR (default build), JOBS (default nproc), CMAKE_ARGS (extra -D options),
# PLOT (demo: the plot file, default convergence.png in the current directory).
set -euo pipefail

mode=${1:-test}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${BUILD_DIR:-$here/build}
jobs=${JOBS:-$(nproc)}

packages=(build-essential cmake libeigen3-dev libsundials-dev libsuitesparse-dev
          libboost-test-dev libboost-program-options-dev libtomlplusplus-dev nlohmann-json3-dev
          libbenchmark-dev python3-matplotlib)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "dev.sh: installing ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends \
    "${missing[@]}"
fi

# shellcheck disable=SC2086
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release ${CMAKE_ARGS:-}
cmake --build "$build" -j "$jobs"

case "$mode" in
  demo)
    # The main job: the convergence order of the hand-written explicit fixed-step methods and the
    # implicit midpoint rule on the stiff rope against a tight CVODE reference; prints the order
    # table and writes the plot (docs/convergence.md explains the report). The two implicit
    # Euler methods are left out: their damping of the stiff modes keeps them pre-asymptotic
    # down to h ~ 1e-5 on this rope (README, docs/methods.md).
    "$build/apps/ordo/ordo" converge --problem rope --param k=1e3 \
      --methods euler,symplectic-euler,const-accel,midpoint,rk4,verlet,implicit-midpoint \
      --dt0 1e-3 --levels 8 --reference sundials --jobs "$jobs" --plot "${PLOT:-convergence.png}"
    ;;
  test)
    ctest --test-dir "$build" -LE bench --output-on-failure -j "$jobs"
    ;;
  *)
    echo "dev.sh: unknown mode '$mode' (use demo or test)" >&2
    exit 2
    ;;
esac
