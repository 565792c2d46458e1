"""A Python host for the pythonfmu FMUs, run by another interpreter in its own venv (tests/system/test_python_hosts.py).

    python tests/support/python_host.py SSP OUT.npz [--probe FMU_DIR]

Runs HersSystem.ssp for 1 s at h = 1 ms on the bump (Road.profile = 1, NPC) with this project's master
(cosim.master, Gauss-Seidel) on this interpreter's fmpy, and saves every Real output (rows t_k) to
OUT.npz with the column names.  The FMUs run their Python code in this interpreter: that is what is
tested.  Prints one JSON line: the interpreter, fmpy and numpy versions and, with --probe, the result
of each fmpy API the project's code and tests rely on (to test the fmpy floor of pyproject.toml).

Needs only numpy and fmpy besides the repository (cosim.master and cosim.ssp import nothing else).
"""
import json
import sys
import traceback
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))


def bump(ssp, out):
    import numpy as np

    from cosim.master import Master, defuse_pythonfmu_exit
    from cosim.ssp import read_ssp

    defuse_pythonfmu_exit()
    system = read_ssp(ssp)
    res = Master(system, 1e-3, 1.0, algorithm="gauss-seidel",
                 values={"Road": {"profile": 1}, "HersController": {"controller": 1}}).run()
    np.savez(out, data=res.data, time=res.time, names=np.array(res.names))
    return {"rows": int(len(res.time)), "columns": len(res.names), "complete": bool(res.complete)}


def _check(name, fn, report):
    try:
        value = fn()
        report[name] = {"ok": True, "value": value}
    except Exception as e:  # the probe reports every failing API, not just the first
        report[name] = {"ok": False, "error": f"{type(e).__name__}: {e}",
                        "where": traceback.format_exc(limit=-2).splitlines()[-3:]}


def probe(fmu_dir, ssp, work):
    """Each fmpy API the project's code and tests use, on this interpreter's fmpy."""
    import numpy as np

    fmu_dir, work = Path(fmu_dir), Path(work)
    report = {}

    def build_module():
        from fmpy.build import build_platform_binary  # tests/system/test_vendor_swap.py, the vendor fixtures
        return callable(build_platform_binary)

    def validation():
        from fmpy.validation import validate_fmu  # tests/fmus/test_fmus.py: "No problems found"
        return {n: validate_fmu(str(fmu_dir / f"{n}.fmu")) for n in ("HersController", "QuarterCar", "Road")}

    def low_level():
        from fmpy.fmi1 import FMICallException  # noqa: F401  (cosim.master, tests/support/fmi.py)
        from fmpy.fmi2 import FMU2Slave, calloc, fmi2CallbackFunctions, free  # noqa: F401
        from fmpy import extract, read_model_description  # noqa: F401
        return True

    def simulate_with_input():
        from fmpy import simulate_fmu  # the cross-check test's importer run, with an input table
        t = np.linspace(0.0, 0.1, 101)
        table = np.array(list(zip(t, 100.0 * t, 0.001 * t)), dtype=[("time", float), ("F", float), ("q", float)])
        res = simulate_fmu(str(fmu_dir / "QuarterCar.fmu"), stop_time=0.1, output_interval=1e-3, input=table,
                           output=["z2", "F_tire"])
        return [len(res), float(res["F_tire"][-1])]

    def cross_check_helpers():
        from fmpy.cross_check.validate_vendor_repo import validate_repo  # noqa: F401
        from fmpy.util import read_csv, read_ref_opt_file, validate_result, write_csv  # noqa: F401
        return True

    def simulate_ssp():
        from fmpy.ssp.simulation import simulate_ssp  # hosts/masters.py:run_simulate_ssp
        from fmpy.ssp.ssd import Parameter, ParameterSet
        ps = ParameterSet(parameters=[Parameter(name="Road.profile", type="Integer", value=1)])
        res = simulate_ssp(str(ssp), stop_time=0.0995, step_size=1e-3, parameter_set=ps)
        return [len(res), float(res["QuarterCar.z2ddot"][-1])]

    for name, fn in [("fmpy.build", build_module), ("fmpy.validation", validation), ("fmpy.fmi2", low_level),
                     ("simulate_fmu(input=)", simulate_with_input), ("cross-check helpers", cross_check_helpers),
                     ("fmpy.ssp.simulate_ssp", simulate_ssp)]:
        _check(name, fn, report)
    return report


def main(argv):
    import fmpy
    import numpy

    ssp, out = argv[0], argv[1]
    info = {"python": sys.version.split()[0], "fmpy": fmpy.__version__, "numpy": numpy.__version__,
            "bump": bump(ssp, out)}
    if "--probe" in argv:
        info["probe"] = probe(argv[argv.index("--probe") + 1], ssp, Path(out).parent)
    print(json.dumps(info))


if __name__ == "__main__":
    main(sys.argv[1:])
