"""Soak run (docs/robustness.md): long runs and many instantiate/free cycles; memory, handles, temp folders, time grid.

    python benchmarks/bench_soak.py [--hours 1.0] [--cycles 1000] [--step 0.001] [--skip-ecos] [--json PATH]

1. cosim's Master, `--hours` of simulated time at `--step` (random road, G_q = 256e-6, 20 m/s, NPC,
   Gauss-Seidel), recording 8 columns streamed to a .npy (the recorder's memory is a fixed block, so RSS
   growth is the FMUs' and the master's own).  RSS is sampled every second by a thread; reported: RSS after
   initialization, the growth per simulated hour from 10 % of the run to its end, the RSS at 0/10/25/50/75/100 %
   and the peak (VmHWM) growth over the run.
   Time grid: the master must pass t_k = t0 + k h exactly (never a sum); checked bit for bit through the
   Road FMU, whose q after doStep(t_k, h) is q(t_k + h) of hers_fmu.road, replayed here.
2. Ecos (ecospy), the same system and values, pinned to CPU 0 (its TBB threads otherwise fight over the
   GIL), on an unpacked copy of the SSP (a zipped one leaks $TMPDIR/ecos_ssp_*).  A listener records Ecos'
   time after every step: Ecos sums the step sizes, so its grid drift max |t_k - k h| is reported.
3. `--cycles` instantiate / setupExperiment / init / 10 doSteps / terminate / freeInstance cycles of each
   FMU, on one loaded library and with the library loaded afresh each cycle (fmpy's FMU2Slave, which
   dlcloses on freeInstance), and the same runs on one instance with fmi2Reset in between; RSS growth per
   cycle after a warm-up of 50 cycles.

Before and after each part: open file descriptors of this process and the entries of the private TMPDIR
(and /tmp/ecos_*).  This is a benchmark: it prints its figures and asserts nothing (exit 0).
"""
import argparse
import ctypes
import gc
import glob
import json
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import time
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

VALUES = {"Road": {"profile": 2, "Gq": 256e-6, "v0": 20.0, "seed": 1}, "HersController": {"controller": 1}}
COLUMNS = ["Road.q", "QuarterCar.z2", "QuarterCar.z2ddot", "QuarterCar.fd", "QuarterCar.F_tire",
           "HersController.F", "HersController.I", "HersController.P_elec"]


def rss_kb(field="VmRSS"):
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith(field + ":"):
                return int(line.split()[1])
    return -1


def open_fds():
    return len(os.listdir("/proc/self/fd"))


class Sampler(threading.Thread):
    """RSS every `period` s while running: list of (wall time, kB)."""

    def __init__(self, period=1.0):
        super().__init__(daemon=True)
        self.period, self.samples, self._done = period, [], threading.Event()

    def run(self):
        while not self._done.is_set():
            self.samples.append((time.perf_counter(), rss_kb()))
            self._done.wait(self.period)

    def stop(self):
        self._done.set()
        self.join()
        self.samples.append((time.perf_counter(), rss_kb()))


def growth_per_hour(samples, t_start, t_end, hours):
    """RSS growth [kB per simulated hour] of a uniform run, from the sample at 10 % of it to the last sample
    taken before it ended (start-up allocations and the teardown are outside); and the RSS at 10 %."""
    inside = [(t, r) for t, r in samples if t_start <= t <= t_end]
    t10 = t_start + 0.1 * (t_end - t_start)
    later = [(t, r) for t, r in inside if t >= t10]
    if len(later) < 2:
        return None, None
    (ta, ra), (tb, rb) = later[0], later[-1]
    frac = (tb - ta) / (t_end - t_start)
    return (rb - ra) / (frac * hours), ra


def profile(samples, t_start, t_end):
    """RSS [kB] at 0, 10, 25, 50, 75 and 100 % of the run (nearest sample)."""
    out = {}
    for frac in (0.0, 0.1, 0.25, 0.5, 0.75, 1.0):
        t = t_start + frac * (t_end - t_start)
        out[f"{int(frac * 100)}%"] = min(samples, key=lambda s: abs(s[0] - t))[1] if samples else None
    return out


def leftovers(tmp):
    return sorted(os.listdir(tmp)) + sorted(glob.glob("/tmp/ecos_*"))


def build_fmus(out):
    proc = subprocess.run([sys.executable, str(ROOT / "build_fmu.py"), "--out", str(out)], capture_output=True,
                          text=True)
    if proc.returncode != 0:
        raise SystemExit(f"bench_soak: build failed: {proc.stderr.strip()}")
    return out


# ------------------------------------------------------------------------------------------ 1. cosim master
def soak_master(fmu_dir, hours, h, tmp):
    import numpy as np

    from cosim.master import FmuCache, Master
    from cosim.ssp import read_ssp
    from hers_fmu.road import PROFILES, Road, RoadParams

    n = int(round(hours * 3600.0 / h))
    fd0, tmp0 = open_fds(), leftovers(tmp)
    system = read_ssp(fmu_dir / "HersSystem.ssp")
    stream = Path(tmp) / "soak_rows.npy"
    cache = FmuCache()
    master = Master(system, h, n * h, values=VALUES, outputs=COLUMNS, cache=cache, stream=stream, block=4096)
    sampler = Sampler()
    rss0, hwm0 = rss_kb(), rss_kb("VmHWM")
    sampler.start()
    t_start = time.perf_counter()
    result = master.run()
    t_end = time.perf_counter()
    hwm_run = rss_kb("VmHWM")
    sampler.stop()
    per_hour, rss_5 = growth_per_hour(sampler.samples, t_start, t_end, hours)
    # the time grid, bit for bit: Road.q after doStep(t_k, h) is q(t_k + h) with t_k = t0 + k h
    road_kw = {k: v for k, v in VALUES["Road"].items() if k != "profile"}
    road = Road(RoadParams(profile={v: k for k, v in PROFILES.items()}[VALUES["Road"]["profile"]], **road_kw))
    q = np.asarray(result["Road.q"])
    t = np.asarray(result.time)
    grid_exact = bool(np.array_equal(t, 0.0 + np.arange(n + 1) * h))
    ref = np.empty(n + 1)
    ref[0] = road.value(0.0)
    for k in range(n):
        ref[k + 1] = road.value((0.0 + k * h) + h)
    q_match = int(np.sum(q == ref))
    finite = bool(np.isfinite(np.asarray(result.data)).all())
    del result, q, master, system  # read_ssp's extraction folder goes with the System
    gc.collect()
    cache.close()
    stream.unlink(missing_ok=True)
    return {
        "steps": n, "wall_s": t_end - t_start, "us_per_step": (t_end - t_start) / n * 1e6,
        "rss_before_kb": rss0, "rss_at_10pct_kb": rss_5, "rss_end_kb": sampler.samples[-1][1],
        "rss_growth_kb_per_hour": per_hour, "peak_rss_growth_kb": hwm_run - hwm0,
        "rss_profile_kb": profile(sampler.samples, t_start, t_end),
        "grid_t_k_equals_t0_plus_k_h": grid_exact, "road_q_bitwise_equal_rows": q_match, "rows": n + 1,
        "all_finite": finite, "fds_before": fd0, "fds_after": open_fds(),
        "tmp_before": tmp0, "tmp_after": leftovers(tmp),
    }


# ------------------------------------------------------------------------------------------ 2. Ecos
def soak_ecos(fmu_dir, hours, h, tmp):
    import numpy as np

    n = int(round(hours * 3600.0 / h))
    fd0, tmp0 = open_fds(), leftovers(tmp)
    system_dir = Path(tmp) / "ecos_system"
    with zipfile.ZipFile(fmu_dir / "HersSystem.ssp") as z:
        z.extractall(system_dir)
    mask = os.sched_getaffinity(0)
    os.sched_setaffinity(0, {0})  # before Ecos' first step: TBB sizes its arena from the mask
    try:
        from ecospy import EcosLib, EcosSimulation, SimulationListener
        EcosLib.set_log_level("warn")
        sim = EcosSimulation(ssp_path=str(system_dir), step_size=float(h))
        stamps = np.full(n + 1, np.nan)
        state = {"k": 0, "samples": []}
        every = max(1, n // 200)

        class Listener(SimulationListener):
            def post(self, info):
                k = state["k"] + 1
                if k <= n:
                    stamps[k] = info.time
                if k % every == 0:
                    state["samples"].append((time.perf_counter(), rss_kb()))
                state["k"] = k

        sim.add_listener("soak", Listener())
        for comp, vals in VALUES.items():
            for var, value in vals.items():
                (sim.set_integer if isinstance(value, int) else sim.set_real)(f"{comp}::{var}", value)
        if not sim.init(start_time=0.0):
            raise RuntimeError(f"Ecos init failed: {EcosLib.get_last_error()}")
        stamps[0] = sim.get_time()
        rss0, hwm0 = rss_kb(), rss_kb("VmHWM")
        t_start = time.perf_counter()
        t_final = sim.step(n)
        t_end = time.perf_counter()
        hwm_run = rss_kb("VmHWM")
        z2 = sim.get_real("QuarterCar::z2")
        sim.terminate()
        sim.free()
    finally:
        os.sched_setaffinity(0, mask)
    samples = state["samples"] + [(time.perf_counter(), rss_kb())]
    per_hour, rss_5 = growth_per_hour(samples, t_start, t_end, hours)
    ideal = np.arange(n + 1) * h
    drift = np.abs(stamps - ideal)
    shutil.rmtree(system_dir, ignore_errors=True)
    return {
        "steps": n, "wall_s": t_end - t_start, "us_per_step": (t_end - t_start) / n * 1e6,
        "final_time_repr": repr(t_final), "ideal_final_time_repr": repr(n * h), "z2_end": z2,
        "rss_before_kb": rss0, "rss_at_10pct_kb": rss_5, "rss_end_kb": samples[-1][1],
        "rss_growth_kb_per_hour": per_hour, "peak_rss_growth_kb": hwm_run - hwm0,
        "rss_profile_kb": profile(samples, t_start, t_end),
        "grid_max_abs_drift_s": float(np.nanmax(drift)), "grid_rows_exact": int(np.sum(drift == 0.0)),
        "rows": n + 1, "fds_before": fd0, "fds_after": open_fds(), "tmp_before": tmp0, "tmp_after": leftovers(tmp),
    }


# ------------------------------------------------------------------------------------------ 3. cycles
CYCLE_KINDS = ("same_library", "reload_library", "reset_same_instance")


def cycle_child(fmu, kind, n_cycles, tmp, warmup=50):
    """One (FMU, kind) measurement, in a fresh process (so that kinds do not share a heap):
    same_library: instantiate .. freeInstance on one loaded library; reload_library: a new FMU2Slave (dlopen)
    per cycle, dlclose'd by freeLibrary; reset_same_instance: one instance, fmi2Reset between the runs."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import (FMU2Slave, calloc, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                           fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, free)

    messages = []
    logger = fmi2CallbackLoggerTYPE(lambda env, inst, st, cat, msg: messages.append(st))
    cb = fmi2CallbackFunctions()
    cb.logger, cb.allocateMemory = logger, fmi2CallbackAllocateMemoryTYPE(calloc)
    cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    md = read_model_description(str(fmu))
    unzip = extract(str(fmu), unzipdir=str(Path(tmp) / f"cycles_{md.modelName}_{kind}"))
    outs = [v.valueReference for v in md.modelVariables if v.causality == "output" and v.type == "Real"]
    vr = (ctypes.c_uint * len(outs))(*outs)
    val = (ctypes.c_double * len(outs))()
    uri = Path(unzip, "resources").as_uri().encode()
    ident = md.coSimulation.modelIdentifier

    def run(f, c, k):
        st = [f["fmi2SetupExperiment"](c, 0, 0.0, 0.0, 0, 0.0), f["fmi2EnterInitializationMode"](c),
              f["fmi2ExitInitializationMode"](c)]
        st += [f["fmi2DoStep"](c, j * 1e-3, 1e-3, 1) for j in range(10)]
        st += [f["fmi2GetReal"](c, vr, len(outs), val), f["fmi2Terminate"](c)]
        if any(st):
            raise RuntimeError(f"{ident}: cycle {k} returned statuses {st}")

    def instantiate(slave, k):
        c = slave._functions["fmi2Instantiate"](f"c{k}".encode(), 1, md.guid.encode(), uri, ctypes.byref(cb), 0, 0)
        if not c:
            raise RuntimeError(f"{ident}: fmi2Instantiate failed in cycle {k}")
        return c

    fd0 = open_fds()
    if kind == "same_library":
        slave = FMU2Slave(guid=md.guid, unzipDirectory=unzip, modelIdentifier=ident, instanceName="cycles")

        def cycle(k):
            c = instantiate(slave, k)
            run(slave._functions, c, k)
            slave._functions["fmi2FreeInstance"](c)
    elif kind == "reload_library":
        def cycle(k):
            s = FMU2Slave(guid=md.guid, unzipDirectory=unzip, modelIdentifier=ident, instanceName="reload")
            c = instantiate(s, k)
            run(s._functions, c, k)
            s._functions["fmi2FreeInstance"](c)
            s.freeLibrary()
    else:
        slave = FMU2Slave(guid=md.guid, unzipDirectory=unzip, modelIdentifier=ident, instanceName="reset")
        c0 = instantiate(slave, 0)

        def cycle(k):
            run(slave._functions, c0, k)
            if slave._functions["fmi2Reset"](c0):
                raise RuntimeError(f"{ident}: fmi2Reset failed in cycle {k}")
    for k in range(warmup):
        cycle(k)
    gc.collect()
    r0, t0 = rss_kb(), time.perf_counter()
    for k in range(n_cycles):
        cycle(k)
    t1 = time.perf_counter()
    gc.collect()
    r1 = rss_kb()
    shutil.rmtree(unzip, ignore_errors=True)
    return {"rss_growth_kb": r1 - r0, "rss_growth_b_per_cycle": (r1 - r0) * 1024 / n_cycles,
            "ms_per_cycle": (t1 - t0) / n_cycles * 1e3, "fds_before": fd0, "fds_after": open_fds(),
            "sys_path_len": len(sys.path), "messages_logged": len(messages)}


def cycles(fmu_dir, n_cycles, tmp):
    out = {}
    for name in ("HersController", "QuarterCar", "Road"):
        out[name] = {}
        for kind in CYCLE_KINDS:
            proc = subprocess.run([sys.executable, str(Path(__file__).resolve()), "--cycle-child",
                                   str(fmu_dir / f"{name}.fmu"), kind, str(n_cycles), str(tmp)],
                                  capture_output=True, text=True)
            if proc.returncode != 0:
                out[name][kind] = {"error": f"exit {proc.returncode}: {proc.stderr.strip()[-500:]}"}
            else:
                out[name][kind] = json.loads(proc.stdout.strip().splitlines()[-1])
    return out


def _profile_text(r):
    return ", ".join(f"{k} {v / 1024:.1f}" for k, v in r["rss_profile_kb"].items())


def _f(x):
    return "n/a (run too short)" if x is None else f"{x:.0f}"


def _print_run(r):
    """The steps, time and memory lines of one soak run's report `r`."""
    print(f"    {r['steps']} steps, {r['wall_s']:.0f} s wall ({r['us_per_step']:.1f} us/step); RSS "
          f"{r['rss_before_kb'] / 1024:.1f} MB -> {r['rss_end_kb'] / 1024:.1f} MB; growth "
          f"{_f(r['rss_growth_kb_per_hour'])} kB per simulated hour; peak +{r['peak_rss_growth_kb']} kB")
    print("    RSS over the run [MB]: " + _profile_text(r))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--hours", type=float, default=1.0, help="simulated time of the long runs [h] (default 1)")
    ap.add_argument("--cycles", type=int, default=1000, help="instantiate/free cycles per FMU (default 1000)")
    ap.add_argument("--step", type=float, default=1e-3, help="communication step [s] (default 1 ms)")
    ap.add_argument("--skip-ecos", action="store_true")
    ap.add_argument("--skip-master", action="store_true")
    ap.add_argument("--json", default=None, help="also write the figures to this JSON file")
    ap.add_argument("--cycle-child", nargs=4, metavar=("FMU", "KIND", "N", "TMP"), help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.cycle_child:
        fmu, kind, n, tmp = args.cycle_child
        print(json.dumps(cycle_child(Path(fmu), kind, int(n), tmp)))
        return 0

    base = Path(tempfile.mkdtemp(prefix="hers_soak_"))
    tmp = base / "tmp"
    tmp.mkdir()
    os.environ["TMPDIR"] = str(tmp)  # native code (Ecos) and Python's tempfile: count what is left here
    tempfile.tempdir = str(tmp)
    fmu_dir = build_fmus(base / "fmus")
    report = {"hours": args.hours, "cycles": args.cycles, "step_s": args.step, "python": sys.version.split()[0],
              "fds_start": open_fds(), "tmp_start": leftovers(tmp)}
    try:
        if not args.skip_master:
            print(f"[1] cosim Master: {args.hours} h at {args.step} s ...", flush=True)
            report["master"] = m = soak_master(fmu_dir, args.hours, args.step, tmp)
            _print_run(m)
            print(f"    grid t_k = t0 + k h: {m['grid_t_k_equals_t0_plus_k_h']}; Road.q bitwise equal to q(t_k + h): "
                  f"{m['road_q_bitwise_equal_rows']} / {m['rows']} rows; finite: {m['all_finite']}")
            print(f"    fds {m['fds_before']} -> {m['fds_after']}; TMPDIR {m['tmp_before']} -> {m['tmp_after']}")
        if not args.skip_ecos:
            print(f"[2] Ecos (pinned to CPU 0): {args.hours} h at {args.step} s ...", flush=True)
            try:
                report["ecos"] = e = soak_ecos(fmu_dir, args.hours, args.step, tmp)
                _print_run(e)
                print(f"    Ecos time grid: final t = {e['final_time_repr']} (ideal {e['ideal_final_time_repr']}), "
                      f"max |t_k - k h| = {e['grid_max_abs_drift_s']:.3g} s, {e['grid_rows_exact']} / {e['rows']} "
                      f"rows exact; z2(end) = {e['z2_end']!r}")
                print(f"    fds {e['fds_before']} -> {e['fds_after']}; TMPDIR {e['tmp_before']} -> {e['tmp_after']}")
            except ImportError as ex:
                report["ecos"] = {"skipped": f"ecospy not importable: {ex}"}
                print(f"    skipped: {ex}")
        print(f"[3] {args.cycles} instantiate/free cycles per FMU ...", flush=True)
        report["cycles"] = c = cycles(fmu_dir, args.cycles, tmp)
        for name in ("HersController", "QuarterCar", "Road"):
            for kind in CYCLE_KINDS:
                r = c[name][kind]
                if "error" in r:
                    print(f"    {name:15s} {kind:19s} failed: {r['error']}")
                    continue
                print(f"    {name:15s} {kind:19s} {r['ms_per_cycle']:.2f} ms/cycle, RSS +{r['rss_growth_kb']} kB "
                      f"({r['rss_growth_b_per_cycle']:.0f} B/cycle), fds {r['fds_before']} -> {r['fds_after']}")
    finally:
        report["fds_end"] = open_fds()
        report["tmp_end"] = leftovers(tmp)
        shutil.rmtree(base / "fmus", ignore_errors=True)
        report["tmp_end_after_cleanup"] = leftovers(tmp)
        shutil.rmtree(base, ignore_errors=True)
    print(f"open fds: start {report['fds_start']}, end {report['fds_end']}; TMPDIR entries at the end: "
          f"{report['tmp_end']}")
    if args.json:
        Path(args.json).write_text(json.dumps(report, indent=2) + "\n")
        print(f"wrote {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
