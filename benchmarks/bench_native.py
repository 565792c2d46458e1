"""Cost of the native FMUs with no Python anywhere: hosts/platform_host.c (built with gcc) runs the three native FMUs of
HersSystem.ssp (all 45 connections, cosim's Gauss-Seidel scheme) on the random road with NPC.

    python benchmarks/bench_native.py [--seconds 20] [--repeat 5]

Prints us per communication step of the C host (best of --repeat runs) and that figure divided by the FMI
calls it makes per step (one fmi2GetReal and one fmi2SetReal per connection, one fmi2DoStep per FMU), i.e.
the cost of one native FMU call.  cosim's rows with the native SSP are in benchmarks/bench_cosim.py.  This is a
benchmark: it prints figures and asserts nothing.
"""
import argparse
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path[:0] = [str(ROOT)]

VALUES = {"Road": {"profile": 2, "Gq": 256e-6, "v0": 20.0, "seed": 1}, "HersController": {"controller": 1}}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seconds", type=float, default=20.0, help="simulated time [s] at h = 1 ms")
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args(argv)
    from hosts.native_host import compile_host, host_plan
    with tempfile.TemporaryDirectory(prefix="bench_native_") as tmp:
        tmp = Path(tmp)
        subprocess.run([sys.executable, str(ROOT / "build_fmu.py"), "--native", "--out", str(tmp / "fmus")],
                       check=True, capture_output=True)
        exe = compile_host(tmp)
        work = tmp / "ssp"
        work.mkdir()
        (work / "HersSystem.ssp").write_bytes((tmp / "fmus" / "HersSystem.ssp").read_bytes())
        n = int(round(args.seconds / 1e-3))
        plan = host_plan(work, VALUES, [], 1e-3, n) + "time\n"
        (tmp / "plan.txt").write_text(plan)
        links = sum(1 for line in plan.splitlines() if line.startswith("link "))
        calls = 2 * links + 3
        best = min(float(subprocess.run([str(exe), str(tmp / "plan.txt")], capture_output=True, text=True,
                                        check=True).stderr.split()[-1]) for _ in range(args.repeat))
    print(f"C host, 3 native FMUs, {links} connections, random road + NPC, h = 1 ms, {args.seconds:g} s:")
    print(f"  {best:.2f} us/step (real-time factor {1e3 / best:.0f} at 1 kHz), {calls} FMI calls/step, "
          f"{best / calls * 1e3:.0f} ns per call")


if __name__ == "__main__":
    main()
