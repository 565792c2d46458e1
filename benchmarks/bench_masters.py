"""Per-step cost of every master on HersSystem: cosim, simulate_ssp, Ecos (ecospy and the ecos CLI), libcosim
and the monolithic Python model, each in fresh processes.

    python benchmarks/bench_masters.py [--seconds 5] [--reps 3] [--unpinned] [--native] [--masters M ...]

5 s of the random road with NPC at h = 1 ms; each measurement runs in a fresh process pinned to CPU 0 (and, with
--unpinned, once more without pinning) and the median of --reps processes is printed, wall and CPU us/step
(docs/fmi-tools.md has the numbers).  This is a benchmark: it prints figures and asserts nothing.
"""
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path[:0] = [str(ROOT)]

from hosts.masters import (  # noqa: E402
    MasterError, defuse_pythonfmu_exit, ecos_binaries, run_cosim, run_ecos, run_ecos_cli, run_libcosim,
    run_simulate_ssp)
from hosts.sandbox import scratch_tmpdir  # noqa: E402
from hosts.ssp_rewrite import with_parameter_set  # noqa: E402

BENCH_VALUES = {"Road": {"profile": 2}, "HersController": {"controller": 1}}
#: What the benchmark records (where a master records): the 18 outputs of the paper's quantities.
BENCH_SIGNALS = ["Road.q", "Road.qdot"] + [f"QuarterCar.{n}" for n in (
    "z2", "z1", "z2dot", "z1dot", "z2ddot", "z1ddot", "fd", "vd", "F_tire")] + [f"HersController.{n}" for n in (
    "F", "I", "P_net", "P_mech", "P_elec", "dF_dvd", "F_0")]


def _bench_one(master, ssp, seconds, h=1e-3):
    """(wall, CPU) us/step of one master on `ssp` (random road, NPC), in this process.

    CPU is the process time of all threads (for the ecos CLI: of the child, via wait4)."""
    sig, n = BENCH_SIGNALS, round(seconds / h)
    runs = {
        "cosim-jacobi": lambda: run_cosim(ssp, h, seconds, BENCH_VALUES, sig, algorithm="jacobi"),
        "cosim-gauss-seidel": lambda: run_cosim(ssp, h, seconds, BENCH_VALUES, sig, algorithm="gauss-seidel"),
        "simulate_ssp": lambda: run_simulate_ssp(ssp, h, seconds, BENCH_VALUES, sig),
        "ecos-record": lambda: run_ecos(ssp, h, seconds, BENCH_VALUES, sig, pin=False),
        "ecos-norecord": lambda: run_ecos(ssp, h, seconds, BENCH_VALUES, sig, pin=False, record=False),
        "libcosim-record": lambda: run_libcosim(ssp, h, seconds, BENCH_VALUES, sig),
        "libcosim-norecord": lambda: run_libcosim(ssp, h, seconds, BENCH_VALUES, sig, record=False),
        "libcosim-w0-record": lambda: run_libcosim(ssp, h, seconds, BENCH_VALUES, sig, workers=0),
        "libcosim-w0-norecord": lambda: run_libcosim(ssp, h, seconds, BENCH_VALUES, sig, workers=0, record=False),
    }
    if master in runs:  # the process is pinned (or not) by the caller, hence pin=False above
        tr = runs[master]()
        return tr.us_per_step, tr.cpu_us_per_step
    if master == "ecos-cli":  # whole run: start-up, loading and the CSV of every variable included
        work = Path(tempfile.mkdtemp(prefix="hers_bench_cli_"))
        try:
            bins = ecos_binaries(work / "bin")
            system = with_parameter_set(ssp, work / "HersSystem", BENCH_VALUES, name="bench")
            c0 = os.times()
            run = run_ecos_cli(system, h, seconds, work / "run", bins["ecos"].parent, pin=False,
                               extra=("--parameterSet", "bench"))
            c1 = os.times()
            if run.returncode:
                raise MasterError(f"ecos CLI failed: {run.stderr[-500:]}")
            cpu = (c1.children_user + c1.children_system - c0.children_user - c0.children_system)
            return run.wall_s / n * 1e6, cpu / n * 1e6
        finally:
            shutil.rmtree(work, ignore_errors=True)
    if master == "monolithic":
        from hers_fmu.road import Road, RoadParams
        from hers_fmu.simulate import simulate

        t0, c0 = time.perf_counter(), time.process_time()
        simulate(Road(RoadParams(profile="random")), seconds, h, law="npc", mode="sampled", h_int=5e-4)
        return (time.perf_counter() - t0) / n * 1e6, (time.process_time() - c0) / n * 1e6
    raise ValueError(master)


BENCH_MASTERS = ("cosim-jacobi", "cosim-gauss-seidel", "simulate_ssp", "ecos-record", "ecos-norecord",
                 "ecos-cli", "libcosim-record", "libcosim-norecord", "libcosim-w0-record", "libcosim-w0-norecord",
                 "monolithic")


def main(argv=None):
    """Per-step cost of every master on HersSystem: 5 s random road, NPC, h = 1 ms."""
    import argparse
    import statistics

    ap = argparse.ArgumentParser(description=main.__doc__)
    ap.add_argument("--seconds", type=float, default=5.0, help="simulated time [s] (default 5)")
    ap.add_argument("--reps", type=int, default=3, help="fresh processes per master (default 3)")
    ap.add_argument("--unpinned", action="store_true", help="also measure without pinning")
    ap.add_argument("--masters", nargs="*", default=list(BENCH_MASTERS))
    ap.add_argument("--native", action="store_true", help="the native build of the FMUs (default: pythonfmu's)")
    ap.add_argument("--one", nargs=2, metavar=("MASTER", "SSP"), help=argparse.SUPPRESS)
    ap.add_argument("--pin", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    defuse_pythonfmu_exit()
    if args.one:
        if args.pin:
            os.sched_setaffinity(0, {0})  # before any master starts: the whole process on CPU 0
        with scratch_tmpdir("hers_bench_"):
            wall, cpu = _bench_one(args.one[0], args.one[1], args.seconds)
        print(f"{wall:.3f} {cpu:.3f}")
        return 0
    with tempfile.TemporaryDirectory(prefix="hers_bench_") as d:
        r = subprocess.run([sys.executable, str(ROOT / "build_fmu.py"), "--out", d] + (["--native"] if args.native else []),
                           capture_output=True, text=True)
        if r.returncode:
            print(r.stderr, file=sys.stderr)
            return 1
        ssp = str(Path(d) / "HersSystem.ssp")
        print(f"h = 1 ms, {args.seconds:g} s random road (profile 2), NPC; median of {args.reps} fresh processes; "
              f"load average at start {os.getloadavg()[0]:.2f}")
        cols = ["wall pinned", "CPU pinned"] + (["wall unpinned", "CPU unpinned"] if args.unpinned else [])
        print(f"{'master':22s} " + " ".join(f"{c:>13s}" for c in cols) + "   [us/step]")
        for m in args.masters:
            row = []
            for pin in (True, False) if args.unpinned else (True,):
                walls, cpus = [], []
                for _ in range(args.reps):
                    cmd = [sys.executable, __file__, "--one", m, ssp, "--seconds", str(args.seconds)]
                    out = subprocess.run(cmd + (["--pin"] if pin else []), capture_output=True, text=True)
                    try:
                        w, c = map(float, out.stdout.split()[-2:])
                    except ValueError:
                        print(f"{m}: failed: {out.stderr[-500:]}", file=sys.stderr)
                        break
                    walls.append(w)
                    cpus.append(c)
                row += [statistics.median(walls) if walls else float("nan"),
                        statistics.median(cpus) if cpus else float("nan")]
            print(f"{m:22s} " + " ".join(f"{v:13.1f}" for v in row))
        print(f"load average at end {os.getloadavg()[0]:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())