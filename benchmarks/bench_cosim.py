"""Step cost and coupling error of the co-simulation, side by side (docs/performance.md).

    python benchmarks/bench_cosim.py [--json PATH] [--seconds 20] [--quick] [--skip-accuracy] [--plot PNG]

Speed: one process pinned to one core, the same scenario (random road, G_q = 256e-6, 20 m/s, NPC,
h = 1 ms) and two builds of the same FMUs, built fresh into a temporary folder: the pythonfmu build
and the native C build (``python build_fmu.py --native``).  Engines: cosim's master (its C step
kernel, and its Python loop with ``kernel=False``), fmpy.ssp.simulate_ssp, Ecos (pinned: its worker
threads otherwise fight over the GIL), libcosim (on the calling thread, ``numWorkerThreads=0``), a
small FMI 3.0 loop on fmpy's FMU3Slave (the FMI 3.0 native build) and a pure-Python monolithic loop
of the same equations.  Each row gives wall and CPU us/step (CPU: the process's time, which a loaded
machine disturbs less than wall time), the real-time factor at 1 kHz and, for the native rows, the
speed-up over the same engine on the pythonfmu build.  The JSON holds ``us_per_step`` and
``cpu_us_per_step`` per engine.  The per-run overhead of a sweep (load the scenario, instantiate,
run 10 s, metrics) is measured on rows of cosim/sweeps/benchmark.toml.  Instruction counts, which
do not depend on the machine's load: benchmarks/callgrind_cosim.py.

Memory: a 600 s run at 1 ms recording every output, in a child process, in
memory and streamed to .npy (peak RSS).

Accuracy: peak and RMS z2'' of Jacobi and Gauss-Seidel runs with the plain
(F only) and the implicit (force-velocity table + road ramp) coupling against
the continuous monolithic reference (RK4 at 1e-5 s, law evaluated at every
stage), at h = 0.5, 1, 2, 5, 10, 20 ms, on the bump and the random road.
This is a benchmark: it prints figures and asserts nothing.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

VALUES = {"Road": {"profile": 2, "Gq": 256e-6, "v0": 20.0, "seed": 1}, "HersController": {"controller": 1}}
LAWS = {"passive": 0, "npc": 1, "skyhook": 2}


def build(out, native=False):
    subprocess.run([sys.executable, str(ROOT / "build_fmu.py"), "--out", str(out)] + (["--native"] if native else []),
                   check=True, capture_output=True)
    return Path(out) / "HersSystem.ssp"


def us_cosim(ssp, seconds, algorithm, cache, kernel=True):
    """(wall, CPU) us/step of cosim's master, loading and initialization included; and which loop ran."""
    from cosim.master import Master
    from cosim.ssp import read_ssp
    m = Master(read_ssp(ssp), 1e-3, seconds, algorithm=algorithm, values=VALUES, cache=cache, kernel=kernel)
    t0, c0 = time.perf_counter(), time.process_time()
    m.run()
    n = round(seconds / 1e-3)
    return (time.perf_counter() - t0) / n * 1e6, (time.process_time() - c0) / n * 1e6, m.stepper


def us_monolithic(seconds):
    from hers_fmu.road import Road, RoadParams
    from hers_fmu.simulate import simulate
    t0, c0 = time.perf_counter(), time.process_time()
    simulate(Road(RoadParams(profile="random")), seconds, 1e-3, law="npc", mode="sampled", h_int=5e-4)
    n = round(seconds / 1e-3)
    return (time.perf_counter() - t0) / n * 1e6, (time.process_time() - c0) / n * 1e6


def sweep_overhead(fmu_dir, runs=12):
    """ms per sweep run of cosim/sweeps/benchmark.toml (10 s each) in one process: total, stepping, the rest."""
    from cosim.sweep import load_sweep, run_task
    tasks = load_sweep(ROOT / "cosim" / "sweeps" / "benchmark.toml", fmu_dir=str(fmu_dir)).runs()[:runs + 1]
    run_task(tasks[0])  # warm-up: imports, the first extraction, the kernel
    t0, c0 = time.perf_counter(), time.process_time()
    rows = [run_task(t) for t in tasks[1:]]
    wall, cpu = (time.perf_counter() - t0) / runs * 1e3, (time.process_time() - c0) / runs * 1e3
    run = sum(r["wall_s"] for r in rows) / runs * 1e3  # Master.run: instantiate, step, terminate
    return {"wall_ms_per_run": wall, "cpu_ms_per_run": cpu, "master_run_ms": run, "failed": sum(
        r["status"] != "ok" for r in rows)}


def call_floor(ssp_dir):
    """us per fmi2GetReal / fmi2DoStep call into the Road FMU of `ssp_dir` (pythonfmu or native), through ctypes."""
    import ctypes

    from cosim.fmu import FmuCache, FmuUnit
    cache = FmuCache()
    md, unzip = cache.get(Path(ssp_dir) / "Road.fmu")
    u = FmuUnit("Road", md, unzip, [])
    u.slave.instantiate(callbacks=u._cb)
    u.slave.setupExperiment(startTime=0.0)
    u.slave.enterInitializationMode()
    u.slave.exitInitializationMode()
    c = u.slave.component
    vr = (ctypes.c_uint * 1)(u.vars["q"].valueReference)
    val = (ctypes.c_double * 1)()
    n = 50000
    t0 = time.perf_counter()
    for _ in range(n):
        u.f_get(c, vr, 1, val)
    get_us = (time.perf_counter() - t0) / n * 1e6
    t0 = time.perf_counter()
    for k in range(n):
        u.f_do(c, k * 1e-3, 1e-3, 1)
    step_us = (time.perf_counter() - t0) / n * 1e6
    u.slave.terminate()
    u.slave.freeInstance()
    cache.close()
    return get_us, step_us


def profile_cosim(ssp, seconds=3.0, kernel=True):
    from pyinstrument import Profiler

    from cosim.master import Master
    from cosim.ssp import read_ssp
    p = Profiler(interval=0.0005)
    m = Master(read_ssp(ssp), 1e-3, seconds, values=VALUES, kernel=kernel)
    p.start()
    m.run()
    p.stop()
    return p.output_text(unicode=False, color=False, show_all=False)


_CHILD = r"""
import json, resource, sys, tempfile
sys.path.insert(0, {root!r})
from cosim.master import Master
from cosim.ssp import read_ssp
stream = {stream!r}
m = Master(read_ssp({ssp!r}), 1e-3, 600.0, values={values!r}, stream=stream or None)
r = m.run()
print(json.dumps({{"rows": len(r.time), "cols": len(r.names),
                   "peak_rss_MB": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}}))
"""


def memory(ssp, stream):
    with tempfile.TemporaryDirectory() as tmp:
        code = _CHILD.format(root=str(ROOT), ssp=str(ssp), values=VALUES,
                             stream=str(Path(tmp) / "run.npy") if stream else "")
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def accuracy(ssp, steps, quick):
    """Errors of peak and RMS z2'' [%] per profile, law, coupling, algorithm and step."""
    from cosim.master import FmuCache, Master
    from cosim.ssp import PLAIN_CONNECTIONS, read_ssp
    from hers_fmu.road import Road, RoadParams
    from hers_fmu.simulate import simulate
    # the random road on a 10 ms grid: every compared step then sees the same excitation
    cases = {"bump": ({"profile": 1}, dict(profile="bump"), 1.0),
             "random": ({"profile": 2, "dt_grid": 0.01}, dict(profile="random", dt_grid=0.01), 4.0 if quick else 10.0),
             "random_1ms_road": ({"profile": 2}, dict(profile="random"), 4.0 if quick else 10.0)}
    out = []
    cache = FmuCache()
    laws = ["passive"] if quick else list(LAWS)
    for name, (road_vals, road_kw, T) in cases.items():
        for law in laws:
            if name == "random_1ms_road" and law != "passive":
                continue
            ref = simulate(Road(RoadParams(**road_kw)), T, 5e-4, law=law, mode="continuous", h_int=1e-5)
            for coupling in ("plain", "implicit"):
                system = read_ssp(ssp)
                if coupling == "plain":
                    system.connections = PLAIN_CONNECTIONS
                for algorithm in ("jacobi", "gauss-seidel"):
                    for h in steps:
                        values = {"Road": road_vals, "HersController": {"controller": LAWS[law]}}
                        try:
                            r = Master(system, h, T, algorithm=algorithm, values=values, cache=cache).run()
                            b = r["QuarterCar.z2ddot"]
                            a = np.interp(r.time, ref["time"], ref["z2ddot"])
                            pk = 100 * (np.abs(b).max() / np.abs(a).max() - 1)
                            rms = 100 * (np.sqrt(np.mean(b ** 2)) / np.sqrt(np.mean(a ** 2)) - 1)
                            if not (np.isfinite(pk) and np.isfinite(rms)) or abs(pk) > 1e4:
                                pk, rms = float("inf"), float("inf")
                        except Exception:
                            pk = rms = float("inf")
                        out.append(dict(profile=name, law=law, coupling=coupling, algorithm=algorithm, step_ms=h * 1e3,
                                        peak_err_pct=float(pk), rms_err_pct=float(rms)))
                        print(f"  {name:15s} {law:8s} {coupling:8s} {algorithm:12s} {h * 1e3:5.1f} ms "
                              f"peak {pk:+9.2f} %  rms {rms:+9.2f} %", flush=True)
    cache.close()
    return out


def plot_accuracy(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
    for ax, profile in zip(axes, ("bump", "random")):
        for coupling, ls in (("plain", "--"), ("implicit", "-")):
            for algorithm, color in (("jacobi", "C0"), ("gauss-seidel", "C1")):
                sel = [r for r in rows if r["profile"] == profile and r["law"] == "passive"
                       and r["coupling"] == coupling and r["algorithm"] == algorithm]
                h = [r["step_ms"] for r in sel]
                err = [min(max(abs(r["peak_err_pct"]), abs(r["rms_err_pct"])), 1e3) for r in sel]
                ax.loglog(h, err, ls, color=color, marker="o", ms=3, label=f"{algorithm}, {coupling}")
        ax.set_title(f"{profile} (open-circuit HESA): max(|peak|, |RMS|) error of z2''", fontsize=9)
        ax.set_xlabel("communication step [ms]")
        ax.grid(alpha=0.3, which="both")
    axes[0].set_ylabel("error vs continuous reference [%] (capped at 1000 %)")
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--json", default=None)
    ap.add_argument("--seconds", type=float, default=20.0, help="simulated time of the speed runs [s]")
    ap.add_argument("--quick", action="store_true", help="short runs, passive only")
    ap.add_argument("--skip-accuracy", action="store_true")
    ap.add_argument("--skip-memory", action="store_true")
    ap.add_argument("--plot", default=str(ROOT / "docs" / "accuracy.png"))
    args = ap.parse_args(argv)
    seconds = 4.0 if args.quick else args.seconds
    results = {"scenario": "random road G_q = 256e-6 m^3, 20 m/s, NPC, h = 1 ms", "seconds": seconds,
               "load_average_before": os.getloadavg()}
    with tempfile.TemporaryDirectory(prefix="bench_cosim_") as tmp:
        builds = {"": build(tmp), "_native": build(Path(tmp) / "native", native=True)}
        fmi3 = Path(tmp) / "native3"
        subprocess.run([sys.executable, str(ROOT / "build_fmu.py"), "--native", "--fmi", "3", "--out", str(fmi3)],
                       check=True, capture_output=True)
        ssp = builds[""]
        from cosim.master import FmuCache
        import hosts as masters
        masters.defuse_pythonfmu_exit()
        cache = FmuCache()
        us, cpu = {}, {}
        os.sched_setaffinity(0, {0})   # one core for every engine: a fair, repeatable comparison

        def row(name, fn):
            try:
                us[name], cpu[name] = fn()[:2]
            except Exception as e:  # Ecos needs libtbb12; report, do not hide
                results.setdefault("errors", {})[name] = str(e)

        def trace(tr):
            return tr.us_per_step, tr.cpu_us_per_step
        for suffix, path in builds.items():
            us_cosim(path, 0.2, "jacobi", cache)  # warm-up: the first run pays for loading each FMU library
            results[f"stepper{suffix}"] = us_cosim(path, 0.05, "jacobi", cache)[2]
            for alg in ("gauss_seidel", "jacobi"):
                row(f"cosim_{alg}{suffix}", lambda: us_cosim(path, seconds, alg.replace("_", "-"), cache))
            for alg in ("gauss_seidel", "jacobi"):
                row(f"cosim_python_loop_{alg}{suffix}",
                    lambda: us_cosim(path, seconds, alg.replace("_", "-"), cache, kernel=False))
            row(f"simulate_ssp{suffix}", lambda: trace(masters.run_simulate_ssp(path, 1e-3, seconds, VALUES)))
            row(f"ecos_pinned{suffix}", lambda: trace(masters.run_ecos(path, 1e-3, seconds, VALUES, pin=True)))
            row(f"ecos_pinned_norecord{suffix}",
                lambda: trace(masters.run_ecos(path, 1e-3, seconds, VALUES, pin=True, record=False)))
            row(f"libcosim{suffix}", lambda: trace(masters.run_libcosim(path, 1e-3, seconds, VALUES, workers=0)))
            row(f"libcosim_norecord{suffix}",
                lambda: trace(masters.run_libcosim(path, 1e-3, seconds, VALUES, workers=0, record=False)))
        from hosts.fmi3_loop import run_fmi3
        row("fmpy_fmi3_loop_native", lambda: trace(run_fmi3(fmi3 / "HersSystem.ssp", 1e-3, seconds, VALUES,
                                                            algorithm="gauss-seidel")))
        row("ecos_pinned_norecord_native_fmi3", lambda: trace(masters.run_ecos(
            fmi3 / "HersSystem.ssp", 1e-3, seconds, VALUES, pin=True, record=False)))
        row("monolithic_python", lambda: us_monolithic(seconds))
        cache.close()
        results["sweep_run"] = {"pythonfmu": sweep_overhead(Path(tmp), 4 if args.quick else 8),
                                "native": sweep_overhead(Path(tmp) / "native", 8 if args.quick else 24)}
        results["native_calls"] = dict(zip(("getReal_us", "doStep_us"), call_floor(Path(tmp) / "native")))
        get_us, step_us = call_floor(tmp)
        calls = {"Road": 2, "QuarterCar": 3, "HersController": 4}  # set/doStep/get(+getBoolean) per step
        floor = get_us * (sum(calls.values()) - 3) + step_us * 3
        results.update(us_per_step=us, cpu_us_per_step=cpu, real_time_factor_1kHz={k: 1e3 / v for k, v in us.items()},
                       native_speedup={k: us[k[:-len("_native")]] / v for k, v in us.items()
                                       if k.endswith("_native") and k[:-len("_native")] in us},
                       native_speedup_cpu={k: cpu[k[:-len("_native")]] / v for k, v in cpu.items()
                                           if k.endswith("_native") and k[:-len("_native")] in cpu},
                       floor={"getReal_us": get_us, "doStep_us": step_us, "calls_per_step": sum(calls.values()),
                              "floor_us_per_step": floor}, load_average_after=os.getloadavg())
        print(f"\nload average before {results['load_average_before'][0]:.1f}, after "
              f"{results['load_average_after'][0]:.1f} (2 cores); cosim stepped in {results['stepper_native']}")
        print("engine                              wall us/step  CPU us/step  RTF@1kHz  native x (wall, CPU)")
        for k, v in us.items():
            sp = results["native_speedup"].get(k)
            extra = f"{sp:6.1f} {results['native_speedup_cpu'][k]:6.1f}" if sp else ""
            print(f"{k:36s} {v:10.1f}  {cpu[k]:11.1f}  {1e3 / v:8.1f}  {extra}")
        for b, o in results["sweep_run"].items():
            print(f"sweep run of 10 s ({b}): {o['wall_ms_per_run']:.0f} ms wall, {o['cpu_ms_per_run']:.0f} ms CPU, "
                  f"of which Master.run {o['master_run_ms']:.0f} ms")
        print(f"floor: {sum(calls.values())} FMU calls/step, getReal {get_us:.2f} us, doStep {step_us:.2f} us "
              f"-> {floor:.1f} us/step before any master work")
        nc = results["native_calls"]
        print(f"native Road FMU through ctypes: getReal {nc['getReal_us']:.2f} us, doStep {nc['doStep_us']:.2f} us")
        # where the Python loop's time goes (the kernel is one call per 1024 steps)
        prof = profile_cosim(builds["_native"], 1.0 if args.quick else 3.0, kernel=False)
        results["profile_top"] = "\n".join(prof.splitlines()[:40])
        print(results["profile_top"])
        if not args.skip_memory:
            results["memory"] = {"in_memory": memory(ssp, stream=False), "streamed": memory(ssp, stream=True)}
            print("memory (600 s at 1 ms, all outputs):", results["memory"])
        if not args.skip_accuracy:
            print("\naccuracy vs the continuous reference:")
            results["accuracy"] = accuracy(ssp, [5e-4, 1e-3, 2e-3, 5e-3, 1e-2, 2e-2], args.quick)
            plot_accuracy(results["accuracy"], args.plot)
            print(f"wrote {args.plot}")
    if args.json:
        path = Path(args.json)
        if path.exists():  # a speed-only run keeps the accuracy and memory figures of the last full run
            kept = json.loads(path.read_text())
            results = {**{k: kept[k] for k in ("accuracy", "memory") if k in kept}, **results}
        path.write_text(json.dumps(results, indent=2) + "\n")
        print(f"wrote {args.json}")
    return results


if __name__ == "__main__":
    main()
