#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Checks of studies in units of work (docs/scaling.md), run by CTest (label scaling, mpi):

  check_units.py resume ORDO ARGS...        SIGTERM midway, --resume, same report as uninterrupted
  check_units.py jobs ORDO ARGS...          --jobs 2 gives the report of --jobs 1
  check_units.py mpi MPIEXEC ORDO ARGS...   mpirun -n 2 gives the report of one process
  check_units.py cache ORDO ARGS...         a second study with --reference-cache computes none
  check_units.py rank_dies MPIEXEC ORDO ARGS...  rank 1 killed midway: --resume runs the rest

ARGS is a study (bench, converge or stability) with --format json. "The same report" is the JSON
with what measures time taken out (same_report()): the rest -- every setting, error, counter,
omission, reference and parameter -- must be equal, number for number.
"""
import json
import os
import signal
import subprocess
import sys
import tempfile
import time

# Keys whose values measure time, or come from time (rankings, confirmations), or name where and
# when a result was made. Everything else in a report is deterministic.
TIMING_KEYS = {
    "median_s", "min_s", "max_s", "times_s", "runs", "peak_rss_kb", "confirmed", "confirmation",
    "cheapest", "pareto", "answers", "crossover", "tie", "tied", "next", "time", "timed_on",
    "machine", "provenance", "wall_s", "seconds", "host", "rank", "core", "created_utc",
}


def strip(value):
    """value without the TIMING_KEYS, recursively."""
    if isinstance(value, dict):
        return {k: strip(v) for k, v in value.items() if k not in TIMING_KEYS}
    if isinstance(value, list):
        return [strip(v) for v in value]
    return value


def same_report(a, b):
    """Raises SystemExit naming the first difference of two reports apart from timings."""
    sa, sb = strip(a), strip(b)
    if sa == sb:
        return
    def first_difference(x, y, path):
        if type(x) != type(y):
            return path
        if isinstance(x, dict):
            for k in sorted(set(x) | set(y)):
                if k not in x or k not in y:
                    return f"{path}.{k}"
                d = first_difference(x[k], y[k], f"{path}.{k}")
                if d:
                    return d
            return None
        if isinstance(x, list):
            if len(x) != len(y):
                return f"{path} (length {len(x)} vs {len(y)})"
            for i, (u, v) in enumerate(zip(x, y)):
                d = first_difference(u, v, f"{path}[{i}]")
                if d:
                    return d
            return None
        return None if x == y else f"{path}: {x!r} vs {y!r}"
    sys.exit(f"FAIL: the reports differ apart from timings at {first_difference(sa, sb, '$')}")


def run(cmd, **kw):
    p = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if p.returncode != 0:
        sys.exit(f"FAIL: {' '.join(cmd)} exited {p.returncode}: {p.stderr.strip()}")
    return json.loads(p.stdout)


def unit_lines(path):
    """The parsed unit lines of a results file (every line must be whole JSON)."""
    if not os.path.exists(path):
        return []
    with open(path) as f:
        text = f.read()
    lines = [json.loads(line) for line in text.splitlines(keepends=True) if line.endswith("\n")]
    return [line for line in lines if "unit" in line]


def check_resume(ordo, args, scratch):
    whole = run([ordo] + args + ["--results", os.path.join(scratch, "whole.jsonl")])
    total = len(unit_lines(os.path.join(scratch, "whole.jsonl")))
    if total < 3:
        sys.exit(f"FAIL: the study has {total} units; the check needs at least 3")
    partial = os.path.join(scratch, "partial.jsonl")
    p = subprocess.Popen([ordo] + args + ["--results", partial], stdout=subprocess.DEVNULL,
                         stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while len(unit_lines(partial)) < 2 and p.poll() is None and time.monotonic() < deadline:
        time.sleep(0.01)
    p.send_signal(signal.SIGTERM)
    start = time.monotonic()
    _, err = p.communicate(timeout=30)
    if p.returncode != 130:
        sys.exit(f"FAIL: SIGTERM midway: exit {p.returncode} (expected 130): {err.strip()}")
    print(f"SIGTERM: exit 130 after {time.monotonic() - start:.2f} s; stderr: {err.strip()}")
    # A valid partial file: every line whole JSON (unit_lines() parses them all).
    done = unit_lines(partial)
    if not 2 <= len(done) < total:
        sys.exit(f"FAIL: {len(done)} of {total} units in the partial file (expected 2..{total - 1})")
    with open(partial) as f:
        for number, line in enumerate(f, 1):
            json.loads(line)
    resumed = run([ordo] + args + ["--resume", partial])
    after = unit_lines(partial)
    if len(after) != total or after[:len(done)] != done:
        sys.exit(f"FAIL: after --resume the file has {len(after)} units (expected {total}), "
                 "or its first lines changed")
    same_report(whole, resumed)
    # The units read back are the same numbers as those run: their lines are kept verbatim.
    print(f"OK: killed after {len(done)} of {total} units; resumed, the report is the same")


def check_jobs(ordo, args, scratch):
    same_report(run([ordo] + args), run([ordo] + args + ["--jobs", "2"]))
    print("OK: --jobs 2 gives the report of --jobs 1 apart from timings")


def check_mpi(mpiexec, ordo, args, scratch):
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1")
    serial = run([ordo] + args)
    results = os.path.join(scratch, "mpi.jsonl")
    ranks = run([mpiexec, "-n", "2", ordo] + args + ["--results", results], env=env)
    same_report(serial, ranks)
    used = {(line["host"], line["rank"]) for line in unit_lines(results)}
    if len({rank for _, rank in used}) != 2:
        sys.exit(f"FAIL: the units ran on ranks {sorted(used)}; expected both ranks")
    print(f"OK: mpirun -n 2 gives the report of one process; units on {sorted(used)}")


def rank_pid(parent, rank):
    """The pid of MPI rank `rank` among the children of mpirun (Open MPI's environment)."""
    for child in subprocess.run(["pgrep", "-P", str(parent)], capture_output=True,
                                text=True).stdout.split():
        try:
            with open(f"/proc/{child}/environ", "rb") as f:
                if f"OMPI_COMM_WORLD_RANK={rank}".encode() in f.read().split(b"\0"):
                    return int(child)
        except OSError:
            pass
    return None


def check_rank_dies(mpiexec, ordo, args, scratch):
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1")
    serial = run([ordo] + args)
    results = os.path.join(scratch, "dies.jsonl")
    p = subprocess.Popen([mpiexec, "-n", "2", ordo] + args + ["--results", results], env=env,
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    while len(unit_lines(results)) < 2 and p.poll() is None and time.monotonic() < deadline:
        time.sleep(0.01)
    victim = rank_pid(p.pid, 1)
    if victim is None or p.poll() is not None:
        sys.exit("FAIL: the job ended before rank 1 could be killed (make the study longer)")
    os.kill(victim, signal.SIGKILL)
    p.wait(timeout=60)
    done = unit_lines(results)
    if p.returncode == 0 or not 2 <= len(done) < len(serial["grid"]):
        sys.exit(f"FAIL: after rank 1 was killed: exit {p.returncode}, {len(done)} units kept")
    resumed = run([mpiexec, "-n", "2", ordo] + args + ["--resume", results], env=env)
    same_report(serial, resumed)
    print(f"OK: rank 1 killed with {len(done)} units done (mpirun exit {p.returncode}); "
          "--resume under mpirun gives the report of one process")


def check_cache(ordo, args, scratch):
    cache = os.path.join(scratch, "references.jsonl")
    first = run([ordo] + args + ["--reference-cache", cache])
    second = run([ordo] + args + ["--reference-cache", cache])
    units = first["time"]["units_run"]
    if first["time"]["references_cached"] != 0 or second["time"]["references_cached"] != units:
        sys.exit(f"FAIL: references from the cache: {first['time']['references_cached']} then "
                 f"{second['time']['references_cached']} (expected 0 then {units})")
    if not second["time"]["reference_s"] < 0.1 * first["time"]["reference_s"]:
        sys.exit(f"FAIL: the second study spent {second['time']['reference_s']} s on references "
                 f"(the first {first['time']['reference_s']} s)")
    same_report(first, second)
    print(f"OK: the second study took all {units} references from the cache; same report")


def main():
    if len(sys.argv) < 3 or sys.argv[1] not in ("resume", "jobs", "mpi", "cache", "rank_dies"):
        sys.exit(__doc__)
    with tempfile.TemporaryDirectory() as scratch:
        if sys.argv[1] == "mpi":
            check_mpi(sys.argv[2], sys.argv[3], sys.argv[4:], scratch)
        elif sys.argv[1] == "rank_dies":
            check_rank_dies(sys.argv[2], sys.argv[3], sys.argv[4:], scratch)
        elif sys.argv[1] == "cache":
            check_cache(sys.argv[2], sys.argv[3:], scratch)
        elif sys.argv[1] == "resume":
            check_resume(sys.argv[2], sys.argv[3:], scratch)
        else:
            check_jobs(sys.argv[2], sys.argv[3:], scratch)


if __name__ == "__main__":
    main()
