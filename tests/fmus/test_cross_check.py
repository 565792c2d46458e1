"""The FMI cross-check reference sets (`python build_fmu.py --cross-check`, fmus/crosscheck.py).

Each set is run again the way a cross-check importer runs it: fmpy.simulate_fmu, standalone, driven by
<Model>_in.csv, for StartTime..StopTime of <Model>_ref.opt with the communication step StepSize, nothing
else set.  The result is checked against <Model>_ref.csv twice:

* with fmpy's own helpers: fmpy.util.validate_result (the fraction of samples outside a band of 10 % of
  each signal's range around the reference) below 0.1, the threshold at which fmpy's cross-check tool
  writes ``passed``; then the whole tree, FMUs and results, with fmpy's cross-check validator
  (fmpy.cross_check.validate_vendor_repo.validate_repo) with no problem;
* strictly: every signal within 1e-12 of its peak.  The band check alone is too loose to tell laws apart
  (it passes the ADD FMU against the SH-ADD reference), and it flags isolated one-sample spikes even in a
  reference compared with itself (measured: 1 or 2 samples of 1001 for I and dF_dvd).  The references
  were written by another driver (cosim.master.replay, exact steps h); fmpy's steps are
  (k + 1) h - k h, which differ from h in the last bits, so the plant and the road agree to ~1e-13 of
  the peak and the controller, whose outputs do not depend on h, bit for bit.
"""
import re
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from fmus.crosscheck import (CONTROLLER_OUTPUTS, START, STEP, STOP, TOOL, cases,  # noqa: E402
                             model_dir, regimes)

CASES = {c.model: c for c in cases()}
STRICT = 1e-12
#: The pass threshold of fmpy's cross-check tool (fmpy/cross_check/cross_check.py: rel_out < 0.1 -> passed).
BAND_PASS = 0.1


@pytest.fixture(scope="module")
def tree(cross_check_tree):
    """`python build_fmu.py --out DIR --cross-check`, once per session (tests/fmus/conftest.py): DIR/cross-check."""
    return cross_check_tree


def _files(tree, model, tool=TOOL):
    d = model_dir(tree, model, tool=tool)
    return d, d / f"{model}.fmu", d / f"{model}_in.csv", d / f"{model}_ref.csv", d / f"{model}_ref.opt"


def _simulate(fmu, in_csv, names, opt):
    """What a cross-check importer does: simulate_fmu standalone, driven by the input file."""
    from fmpy import simulate_fmu
    from fmpy.util import read_csv

    inputs = read_csv(str(in_csv)) if in_csv.exists() else None
    return simulate_fmu(str(fmu), start_time=opt["StartTime"], stop_time=opt["StopTime"],
                        output_interval=opt["StepSize"], input=inputs, output=names)


@pytest.fixture(scope="module")
def runs(tree):
    """{model: (result, reference)}: every set simulated once with fmpy, its result written to the
    cross-check results layout (results/2.0/cs/linux64/FMPy/<version>/<tool>/<version>/<Model>/) with
    `passed` where fmpy's band check passes, as fmpy's cross-check tool does."""
    import fmpy
    from fmpy.util import read_csv, read_ref_opt_file, validate_result, write_csv

    out = {}
    for model in CASES:
        d, fmu, in_csv, ref_csv, opt_file = _files(tree, model)
        ref = read_csv(str(ref_csv))
        opt = read_ref_opt_file(str(opt_file))
        res = _simulate(fmu, in_csv, list(ref.dtype.names[1:]), opt)
        res_dir = tree / "results" / "2.0" / "cs" / "linux64" / "FMPy" / fmpy.__version__ / TOOL[0] / TOOL[1] / model
        res_dir.mkdir(parents=True, exist_ok=True)
        write_csv(str(res_dir / f"{model}_out.csv"), res)
        (res_dir / ("passed" if validate_result(res, ref) < BAND_PASS else "failed")).touch()
        out[model] = (res, ref)
    return out


def _strict(res, ref):
    """{signal: max |res - ref| / peak |ref|}."""
    out = {}
    for n in ref.dtype.names[1:]:
        y, r = res[n].astype(float), ref[n]
        out[n] = float(np.max(np.abs(y - r)) / max(np.max(np.abs(r)), 1e-300)) if np.any(y != r) else 0.0
    return out


def assert_reproduces(res, ref, model):
    """fmpy's result `res` of `model` matches its reference `ref`: fmpy's band check and, strictly, STRICT of each
    signal's peak; the controller (no step-size dependence) bit for bit."""
    from fmpy.util import validate_result

    assert np.array_equal(res["time"], ref["time"])
    assert len(ref) == int(round((STOP - START) / STEP)) + 1
    assert validate_result(res, ref) < BAND_PASS
    worst = _strict(res, ref)
    assert max(worst.values()) <= STRICT, worst
    if CASES[model].outputs is CONTROLLER_OUTPUTS:
        assert max(worst.values()) == 0.0, worst


@pytest.mark.parametrize("model", list(CASES))
def test_fmpy_reproduces_the_reference(runs, model):
    assert_reproduces(*runs[model], model)


@pytest.mark.filterwarnings("ignore:Please import:DeprecationWarning")
def test_fmpys_cross_check_validator_finds_no_problem(tree, runs):
    from fmpy.cross_check.validate_vendor_repo import validate_repo

    fmu_count, result_count, problems = validate_repo(str(tree))
    assert (fmu_count, result_count) == (len(CASES), len(CASES))
    assert problems == []
    passed = sorted(p.parent.name for p in (tree / "results").rglob("passed"))
    assert passed == sorted(CASES)


@pytest.mark.filterwarnings("ignore:Please import:DeprecationWarning")  # fmpy.cross_check uses scipy.ndimage.filters
def test_the_checks_tell_wrong_results_apart(tree):
    """Both checks can fail. fmpy's validators reject the NPC FMU against the skyhook reference; only the
    strict check rejects the ADD FMU against the SH-ADD reference (two two-state laws that mostly agree)."""
    from fmpy.cross_check import validate_result as xc_validate
    from fmpy.util import read_csv, read_ref_opt_file, validate_result

    def run(fmu_of, ref_of):
        _, _, in_csv, ref_csv, opt_file = _files(tree, ref_of)
        ref = read_csv(str(ref_csv))
        opt = read_ref_opt_file(str(opt_file))
        return _simulate(_files(tree, fmu_of)[1], in_csv, list(ref.dtype.names[1:]), opt), ref

    res, ref = run("HersController", "HersController_skyhook")
    assert validate_result(res, ref) > BAND_PASS
    assert "outside epsilon band" in (xc_validate(res, ref, START, STOP) or "")
    assert max(_strict(res, ref).values()) > 0.1
    res, ref = run("HersController_add", "HersController_sh_add")
    assert validate_result(res, ref) < BAND_PASS  # fmpy's band check passes it ...
    assert max(_strict(res, ref).values()) > 0.1  # ... the strict one does not


@pytest.mark.parametrize("model", list(CASES))
def test_files_follow_the_cross_check_rules(tree, model):
    """Section 9.1.4 and appendix B: names, quoted header, time first and increasing, numbers only,
    Booleans 0/1, at most 10 reference variables, files below 1 MB, the _ref.opt elements."""
    from fmpy import read_model_description
    from fmpy.util import read_ref_opt_file

    d, fmu, in_csv, ref_csv, opt_file = _files(tree, model)
    assert {p.name for p in d.iterdir()} == {fmu.name, ref_csv.name, opt_file.name, "ReadMe.md"} | \
        ({in_csv.name} if in_csv.exists() else set())
    md = read_model_description(str(fmu))
    assert md.modelName == model == md.coSimulation.modelIdentifier
    variables = {v.name: v for v in md.modelVariables}
    inputs = [v.name for v in md.modelVariables if v.causality == "input"]
    opt = read_ref_opt_file(str(opt_file))
    assert (opt["StartTime"], opt["StopTime"], opt["StepSize"]) == (START, STOP, STEP)
    assert 0 < opt["RelTol"] <= 1e-4
    for path, allowed in ((ref_csv, "output"), (in_csv, "input")):
        if not path.exists():
            assert inputs == [], f"{model} has inputs but no {path.name}"
            continue
        assert path.stat().st_size < 1_000_000
        lines = path.read_text().splitlines()
        names = re.findall(r'"([^"]*)"', lines[0])
        assert lines[0] == ",".join(f'"{n}"' for n in names) and names[0] == "time"
        assert all(variables[n].causality == allowed for n in names[1:])
        if allowed == "input":
            assert names[1:] == inputs  # every input of the FMU, in its order
        else:
            assert 1 <= len(names) - 1 <= 10
        data = np.array([[float(x) for x in line.split(",")] for line in lines[1:]])
        assert data.shape[1] == len(names) and np.all(np.isfinite(data))
        assert np.all(np.diff(data[:, 0]) > 0)
        for j, n in enumerate(names[1:], 1):
            if variables[n].type == "Boolean":
                assert set(np.unique(data[:, j])) <= {0.0, 1.0}
    if CASES[model].variant:
        for var, value in CASES[model].variant.starts.items():
            assert type(value)(variables[var].start) == value


def _law_of(model):
    return model.split("_", 1)[1] if model.startswith("HersController_") else "npc"


@pytest.mark.parametrize("model", [m for m, c in CASES.items() if c.kind == "law"])
def test_controller_runs_cover_every_regime_of_their_law(tree, model):
    """fd vd of both signs, the linear segment, beyond the fitted range, and the law's current regimes:
    off (I = 0), saturated (I = I_max) and in between for the continuous laws; only the two states for
    ADD and SH-ADD; a constant current for the passive law; for the harvest blend, on and unsaturated."""
    from fmpy import read_model_description
    from fmpy.util import read_csv

    _, fmu, in_csv, ref_csv, _ = _files(tree, model)
    md = read_model_description(str(fmu))
    params = {v.name: float(v.start) for v in md.modelVariables if v.causality == "parameter" and v.type == "Real"}
    inp, ref = read_csv(str(in_csv)), read_csv(str(ref_csv))
    inputs = {n: inp[n] for n in inp.dtype.names[1:]}
    share = {label: int(np.count_nonzero(mask))
             for label, mask in regimes(CASES[model], inputs, {n: ref[n] for n in ref.dtype.names[1:]}, params)}
    law = _law_of(model)
    saturated = f"I = I_max = {params['I_max']} A (saturated)"
    expected_never = {"passive": {"I = 0 (open circuit)", saturated}, "add": {"0 < I < I_max"},
                      "sh_add": {"0 < I < I_max"}, "npc_harvest": {saturated}}.get(law, set())
    assert {label for label, count in share.items() if count == 0} == expected_never, share
    if law == "passive":
        assert params["I_passive"] > 0 and np.all(ref["I"] == params["I_passive"])
    if law == "sh_add":  # both branches of the frequency selector
        a = 2 * np.pi * params["f_cross"]
        slow = np.abs(inputs["z2ddot"]) <= a * np.abs(inputs["z2dot"])
        assert 0 < np.count_nonzero(slow) < slow.size


@pytest.mark.parametrize("model", [m for m, c in CASES.items() if c.kind != "law"])
def test_plant_and_road_runs_exercise_the_model(tree, model):
    """The plant: on and off the bump, force in tension and compression, both stroke directions.
    Each road profile moves (but the flat one, which stays at 0)."""
    from fmpy import read_model_description
    from fmpy.util import read_csv

    _, fmu, in_csv, ref_csv, _ = _files(tree, model)
    ref = read_csv(str(ref_csv))
    inputs = {}
    if in_csv.exists():
        inp = read_csv(str(in_csv))
        inputs = {n: inp[n] for n in inp.dtype.names[1:]}
    params = {v.name: float(v.start) for v in read_model_description(str(fmu)).modelVariables
              if v.causality == "parameter" and v.type == "Real"}
    share = {label: int(np.count_nonzero(mask))
             for label, mask in regimes(CASES[model], inputs, {n: ref[n] for n in ref.dtype.names[1:]}, params)}
    if model == "Road_flat":
        assert set(share.values()) == {0} and np.all(ref["q"] == 0.0)
    else:
        assert all(count > 0 for count in share.values()), share


def test_references_are_reproducible(tree, tmp_path):
    """A second, independent build of two sets (a variant FMU built again, and the road) writes the same
    _in.csv and _ref.csv, byte for byte: the references are the FMUs' output, not an accident of one run."""
    from cosim.crosscheck import build_cross_check

    build_cross_check(tmp_path, only={"HersController_lqr", "Road_random"})
    for model in ("HersController_lqr", "Road_random"):
        for suffix in ("_ref.csv", "_in.csv", "_ref.opt"):
            first, again = model_dir(tree, model) / f"{model}{suffix}", model_dir(tmp_path, model) / f"{model}{suffix}"
            if first.exists() or again.exists():
                assert first.read_bytes() == again.read_bytes(), f"{model}{suffix} differs between two builds"
