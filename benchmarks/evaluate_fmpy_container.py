"""Evaluate fmpy's container FMU (fmpy.container_fmu) on fmus/HersSystem.ssp; prints what happens.

    python benchmarks/evaluate_fmpy_container.py [--ssp fmus/HersSystem.ssp]

The container of docs/fmi-tools.md ("The whole system as one FMU") is fmu-manipulation-toolbox's; this
script shows why not fmpy's.  It builds fmpy's container the only way fmpy 0.3.32 offers, a hand-made
`Configuration` (the SSP's components and connections, the six outputs and two parameters as variable
mappings) passed to `fmpy.container_fmu.cli.create_container_fmu`, then runs it with fmpy.simulate_fmu
(1 s at 1 ms, bump, NPC):

1. as fmpy writes it;
2. with the connection types of its container.json renamed to the runtime's (Real -> Float64,
   Integer -> Int32), with and without setting ``Road.profile``;

and compares each run that completes with cosim's Jacobi run of the same SSP.  Nothing is asserted.
"""
import argparse
import copy
import json
import sys
import tempfile
import uuid
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

OUTPUTS = [("QuarterCar", "z2ddot"), ("QuarterCar", "fd"), ("QuarterCar", "F_tire"), ("HersController", "I"),
           ("HersController", "F"), ("HersController", "P_elec")]
PARAMETERS = [("Road", "profile"), ("HersController", "controller")]


def build(ssp, target, patch_types):
    import fmpy.container_fmu.cli as cli
    from fmpy import read_model_description
    from fmpy.container_fmu import Configuration
    from fmpy.container_fmu.config import Component, Connection
    from fmpy.model_description import CoSimulation, DefaultExperiment, ModelDescription

    from cosim.ssp import read_ssp

    system = read_ssp(ssp)
    comps = {n: Component(name=n, filename=Path(system.components[n]),
                          modelDescription=read_model_description(str(system.components[n]))) for n in system.order()}

    def var(c, n):
        return next(v for v in comps[c].modelDescription.modelVariables if v.name == n)

    md = ModelDescription()
    md.fmiVersion, md.modelName = "2.0", "HersSystemFmpy"
    md.guid = md.instantiationToken = "{" + str(uuid.uuid4()) + "}"
    md.coSimulation = CoSimulation(modelIdentifier="container_fmu")
    md.coSimulation.fixedInternalStepSize = 1e-3
    md.defaultExperiment = DefaultExperiment()
    md.defaultExperiment.stopTime, md.defaultExperiment.stepSize = "1.0", "0.001"
    mappings = {}
    for c, n in OUTPUTS + PARAMETERS:
        v = copy.copy(var(c, n))
        v.name, v.unit, v.declaredType = f"{c}.{n}", None, None  # fmpy writes no UnitDefinitions
        md.modelVariables.append(v)
        mappings[v] = [(comps[c], var(c, n))]
    conns = [Connection(comps[k.start], [var(k.start, k.start_connector)], comps[k.end], [var(k.end, k.end_connector)])
             for k in system.connections]
    cfg = Configuration(parallelDoStep=False, modelDescription=md, components=list(comps.values()), connections=conns,
                        variableMappings=mappings)
    original = cli.write_configuration

    def renamed_types(config, filename):
        original(config, filename)
        data = json.loads(Path(filename).read_text())
        for c in data["connections"]:
            c["variableType"] = {"Real": "Float64", "Integer": "Int32"}.get(c["variableType"], c["variableType"])
        Path(filename).write_text(json.dumps(data, indent=1))

    cli.write_configuration = renamed_types if patch_types else original
    try:
        unzip = Path(tempfile.mkdtemp(prefix="fmpy_container_"))
        cli.create_container_fmu(cfg, unzip, target)
    finally:
        cli.write_configuration = original
    return target


def run(fmu, start_values):
    from fmpy import simulate_fmu

    log = []
    try:
        res = simulate_fmu(str(fmu), stop_time=1.0, output_interval=1e-3, start_values=start_values,
                           output=[f"{c}.{n}" for c, n in OUTPUTS], debug_logging=True,
                           logger=lambda *a: log.append(a[-1].decode(errors="replace") if a[-1] else ""))
        return res, None
    except Exception as e:
        errors = [m for m in log if "rror" in m or "ail" in m][-2:]
        return None, f"{type(e).__name__}: {e} {errors}"


def main(argv=None):
    import hosts as M

    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--ssp", default=str(ROOT / "fmus" / "HersSystem.ssp"))
    args = ap.parse_args(argv)
    M.defuse_pythonfmu_exit()
    import fmpy
    print(f"fmpy {fmpy.__version__}, {args.ssp}")
    ref = M.run_cosim(args.ssp, 1e-3, 1.0, {"Road": {"profile": 1}, "HersController": {"controller": 1}},
                      signals=[f"{c}.{n}" for c, n in OUTPUTS], algorithm="jacobi")
    out = Path(tempfile.mkdtemp(prefix="fmpy_container_eval_"))
    for label, patch, starts in [("as fmpy writes it", False, {}),
                                 ("connection types renamed, Road.profile = 1 set", True, {"Road.profile": 1}),
                                 ("connection types renamed, nothing set", True, {})]:
        fmu = build(args.ssp, out / f"c{int(patch)}{len(starts)}.fmu", patch)
        res, error = run(fmu, starts)
        if error:
            print(f"{label}: {error}")
            continue
        worst = max(float(np.max(np.abs(res[s] - ref[s])) / np.max(np.abs(ref[s]))) for s in ref.signals)
        print(f"{label}: ran; largest difference to cosim's Jacobi run {worst:.3g} of the peak")


if __name__ == "__main__":
    main()
