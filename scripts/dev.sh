#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# One-command setup on Debian 12: installs the packages ordo needs (when missing), configures,
# builds, then runs the main job (`demo`), the test suite (`test`) or the test suite under
# AddressSanitizer + UndefinedBehaviorSanitizer (`asan`), or the threaded studies' tests under
# ThreadSanitizer (`tsan`).
#   bash scripts/dev.sh demo     # install + build + run the main job
#   bash scripts/dev.sh test     # install + build + ctest -LE bench (CI's first pass)
#   bash scripts/dev.sh asan     # install + the presets `asan` (build-asan/): configure, build,
#                                # ctest --preset asan (CI's second pass)
#   bash scripts/dev.sh tsan     # install + the presets `tsan` (build-tsan/): the library and
#                                # the label-threads test at -O1 under TSan (CI's third pass)
#   bash scripts/dev.sh fuzz     # install clang + build the libFuzzer targets (build-fuzz/), run
#                                # each FUZZ_SECONDS (default 60) on a copy of fuzz/corpus/, the
#                                # two targets at once when JOBS >= 2 (one core each)
#   bash scripts/dev.sh help     # this text
# Environment: BUILD_DIR (demo/test; default build; asan and tsan use their presets' folders),
# JOBS (default nproc), CMAKE_ARGS (extra -D options, all modes; CI passes -DORDO_WERROR=ON),
# CCACHE (default 1: compile through ccache, installed then with the other packages, unless
# CMAKE_ARGS names a launcher; 0: the plain compiler), PLOT (demo: the plot file, default
# convergence.png in the current directory), FUZZ_SECONDS (fuzz: seconds per target).
set -euo pipefail

mode=${1:-test}
case "$mode" in
  demo|test|asan|tsan|fuzz) ;;
  help|-h|--help)
    # The comment above, without its leading "# ".
    sed -n '3,/^set -euo pipefail$/s/^# \{0,1\}//p' "${BASH_SOURCE[0]}" | grep -v '^set -euo'
    exit 0
    ;;
  *)
    echo "dev.sh: unknown mode '$mode' (use demo, test, asan, tsan or fuzz; help for more)" >&2
    exit 2
    ;;
esac
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${BUILD_DIR:-$here/build}
jobs=${JOBS:-$(nproc)}
launcher=()
if [ "${CCACHE:-1}" != 0 ] && [[ "${CMAKE_ARGS:-}" != *CMAKE_CXX_COMPILER_LAUNCHER* ]]; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi

# step NAME COMMAND...: runs the command and prints its wall and CPU seconds (CI's log shows
# where the time goes; CPU seconds do not depend on what else runs on the machine).
step() {
  local name=$1
  shift
  local TIMEFORMAT="dev.sh: $mode: $name took %0R s (CPU %0U s user + %0S s system)"
  time "$@"
}

packages=(build-essential cmake libeigen3-dev libsundials-dev libsuitesparse-dev
          libboost-dev libboost-test-dev libboost-program-options-dev libtomlplusplus-dev
          nlohmann-json3-dev libbenchmark-dev python3-matplotlib libvtk9-dev
          libopenmpi-dev openmpi-bin)  # Open MPI: `mpirun -n P ordo bench|converge|stability`
[ ${#launcher[@]} -gt 0 ] && packages+=(ccache)
[ "$mode" = fuzz ] && packages+=(clang)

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

case "$mode" in
  demo|test)
    # shellcheck disable=SC2086
    step configure cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" \
      ${CMAKE_ARGS:-}
    step build cmake --build "$build" -j "$jobs"
    ;;
  fuzz)
    # The library with GCC (in $build, as `test` builds it) for fuzz_reference, then the fuzz
    # targets with clang (libFuzzer) in build-fuzz/; nothing else.
    # shellcheck disable=SC2086
    step configure cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" \
      ${CMAKE_ARGS:-}
    step build-library cmake --build "$build" -j "$jobs" --target ordo
    step configure-fuzz cmake -S "$here" -B "$here/build-fuzz" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCMAKE_CXX_COMPILER=clang++ -DORDO_BUILD_FUZZERS=ON -DORDO_BUILD_TESTS=OFF \
      -DORDO_BUILD_APPS=OFF -DORDO_BUILD_VALIDATION=OFF -DORDO_INSTALL=OFF \
      -DORDO_FUZZ_ORDO_LIBRARY="$build/lib/libordo.a" "${launcher[@]}"
    step build-fuzz cmake --build "$here/build-fuzz" -j "$jobs" --target fuzz_scene fuzz_reference
    ;;
  asan|tsan)
    # The presets name their build folder (build-asan/, build-tsan/) and read CMakePresets.json
    # from the current directory. The asan test preset leaves out the labels bench, package and
    # slow;
    # the tsan presets build and run only the label threads.
    cd "$here"
    # shellcheck disable=SC2086
    step configure cmake --preset "$mode" "${launcher[@]}" ${CMAKE_ARGS:-}
    step build cmake --build --preset "$mode" -j "$jobs"
    ;;
esac

case "$mode" in
  demo)
    # The main job: the convergence order of the hand-written explicit fixed-step methods and the
    # implicit midpoint rule on the stiff rope against the precise reference (extrapolation to
    # round-off, docs/convergence.md#references); prints the order
    # table and writes the plot (docs/convergence.md explains the report). The two implicit
    # Euler methods are left out: their damping of the stiff modes keeps them pre-asymptotic
    # down to h ~ 1e-5 on this rope (README, docs/methods.md).
    "$build/apps/ordo/ordo" converge --problem rope --param k=1e3 \
      --methods euler,symplectic-euler,const-accel,midpoint,rk4,verlet,implicit-midpoint \
      --dt0 1e-3 --levels 8 --reference precise --jobs "$jobs" --plot "${PLOT:-convergence.png}"
    ;;
  test)
    step ctest ctest --test-dir "$build" -LE bench --output-on-failure -j "$jobs"
    ;;
  asan|tsan)
    step ctest ctest --preset "$mode" -j "$jobs"
    ;;
  fuzz)
    # Each target on a scratch copy of its seed corpus (the fuzzer adds the inputs it finds
    # there; the repository's corpus stays small). A crash, leak, hang (-timeout) or sanitizer
    # report makes libFuzzer exit non-zero and leaves the input as crash-*/timeout-* in the
    # build folder: add it to fuzz/regressions/<target>/ once fixed. A fuzzer is one process on
    # one core: with JOBS >= 2 the two run at the same time, each for the full FUZZ_SECONDS (the
    # same fuzzing as one after the other, in half the wall time), each logging to
    # build-fuzz/fuzz_<target>.log, printed when both are done.
    pids=()
    for target in scene reference; do
      work="$here/build-fuzz/corpus-$target"
      rm -rf "$work"
      mkdir -p "$work"
      cp "$here/fuzz/corpus/$target"/* "$work/"
      run=(step "fuzz_$target" "./fuzz/fuzz_$target" -max_total_time="${FUZZ_SECONDS:-60}"
           -timeout=10 -rss_limit_mb=4096 -max_len=65536 -print_final_stats=1
           "$work" "$here/fuzz/regressions/$target")
      if [ "$jobs" -ge 2 ]; then
        (cd "$here/build-fuzz" && "${run[@]}") >"$here/build-fuzz/fuzz_$target.log" 2>&1 &
        pids+=($!)
      else
        (cd "$here/build-fuzz" && "${run[@]}")
      fi
    done
    failed=0
    for pid in "${pids[@]}"; do
      wait "$pid" || failed=1
    done
    for target in scene reference; do
      [ ${#pids[@]} -eq 0 ] || cat "$here/build-fuzz/fuzz_$target.log"
    done
    [ "$failed" -eq 0 ] || { echo "dev.sh: fuzz: a fuzzer failed (its log is above)" >&2; exit 1; }
    ;;
esac
