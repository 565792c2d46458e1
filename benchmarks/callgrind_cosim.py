"""Instructions per co-simulation step, counted by valgrind's callgrind: a figure the machine's load cannot change.

    python benchmarks/callgrind_cosim.py [--seconds 1.0] [--engines cosim-gs,cosim-jacobi,...]

Each engine runs the random road with NPC at h = 1 ms (the scenario of benchmarks/bench_cosim.py) in a child
process under ``valgrind --tool=callgrind``, once for T and once for 2 T of simulated time; the difference of
the two instruction counts divided by T / h is the cost of one communication step, start-up, loading and
initialization cancelled out.  Where the steps run in C on the calling thread, called through ctypes (cosim's
C kernel, libcosim's ``simulate_until``), only the instructions inside libffi's ``ffi_call`` are counted
(callgrind's ``--toggle-collect``): the steps and every other C call of the run, which cancel in the
difference, but not the Python around them (its garbage collector, its hashing), which put thousands of
instructions of noise into a step's figure.  The Python loop and Ecos (which steps on worker threads) are
counted whole, with PYTHONHASHSEED fixed; take their figures to a few percent.  Engines: cosim's master with its C kernel (``cosim-gs``, ``cosim-jacobi``) and
its Python loop (``cosim-python-gs``) on the native build, cosim on the pythonfmu build (``cosim-gs-pythonfmu``),
libcosim on the calling thread without recording (``libcosim``) and Ecos without recording (``ecos``).
Divided by the instructions per microsecond a core retires on such code (from a timed run of the same
engine), it gives the time per step an unloaded core would take.  This is a benchmark: it prints figures
and asserts nothing.
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

CHILD = r"""
import sys
sys.path.insert(0, {root!r})
import hosts as M
M.defuse_pythonfmu_exit()
V = {{"Road": {{"profile": 2, "Gq": 256e-6, "v0": 20.0, "seed": 1}}, "HersController": {{"controller": 1}}}}
engine, ssp, seconds = {engine!r}, {ssp!r}, {seconds!r}
if engine.startswith("cosim"):
    from cosim.master import Master
    from cosim.ssp import read_ssp
    alg = "jacobi" if "jacobi" in engine else "gauss-seidel"
    Master(read_ssp(ssp), 1e-3, seconds, algorithm=alg, values=V, kernel="python" not in engine).run()
elif engine == "libcosim":
    M.run_libcosim(ssp, 1e-3, seconds, V, workers=0, record=False)
elif engine == "ecos":
    M.run_ecos(ssp, 1e-3, seconds, V, pin=False, record=False)
"""

ENGINES = ("cosim-gs", "cosim-jacobi", "cosim-python-gs", "cosim-gs-pythonfmu", "libcosim", "ecos")
#: the engines whose steps run in C on the calling thread, called through ctypes
IN_FFI_CALL = ("cosim-gs", "cosim-jacobi", "cosim-gs-pythonfmu", "libcosim")


def instructions(engine, ssp, seconds, work):
    out = work / f"{engine}-{seconds}.out"
    code = CHILD.format(root=str(ROOT), engine=engine, ssp=str(ssp), seconds=float(seconds))
    toggle = ["--collect-atstart=no", "--toggle-collect=ffi_call*"] if engine in IN_FFI_CALL else []
    proc = subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", *toggle, sys.executable,
                           "-c", code], capture_output=True, text=True, env={**os.environ, "PYTHONHASHSEED": "0"})
    if proc.returncode:
        raise RuntimeError(f"{engine}: {proc.stderr[-800:]}")
    return int(re.search(r"Collected : (\d+)", proc.stderr).group(1))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seconds", type=float, default=1.0, help="T [s]: runs of T and 2 T")
    ap.add_argument("--engines", default=",".join(ENGINES))
    args = ap.parse_args(argv)
    n = round(args.seconds / 1e-3)
    with tempfile.TemporaryDirectory(prefix="callgrind_cosim_") as tmp:
        tmp = Path(tmp)
        for native in (False, True):
            subprocess.run([sys.executable, str(ROOT / "build_fmu.py"), "--out", str(tmp / ("n" if native else "p"))]
                           + (["--native"] if native else []), check=True, capture_output=True)
        print(f"instructions per step (callgrind, {n} steps: the runs of {args.seconds:g} s and {2 * args.seconds:g} s "
              f"subtracted)")
        for engine in args.engines.split(","):
            ssp = tmp / ("p" if engine.endswith("pythonfmu") else "n") / "HersSystem.ssp"
            a = instructions(engine, ssp, args.seconds, tmp)
            b = instructions(engine, ssp, 2 * args.seconds, tmp)
            per = (b - a) / n
            print(f"  {engine:22s} {per:10.0f} instructions/step", flush=True)


if __name__ == "__main__":
    main()
