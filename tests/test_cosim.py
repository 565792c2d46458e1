"""cosim (issue 4): master vs a hand-written loop, convergence, scenarios, CLI, errors, result files."""
import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

from cosim.cli import main as cli
from cosim.master import Master, make_callbacks
from cosim.results import read_csv
from cosim.scenario import ScenarioError, load_scenario
from cosim.ssp import PLAIN_CONNECTIONS, read_ssp
from hers_fmu.road import Road, RoadParams
from hers_fmu.simulate import simulate

ROOT = Path(__file__).resolve().parent.parent
SCENARIOS = sorted((ROOT / "cosim" / "scenarios").glob("*.toml"))
VALUES = {"Road": {"profile": 1}, "HersController": {"controller": 1}}


def _hand_loop(fmu_dir, n, h, gauss_seidel=True):
    """The calling sequence written out by hand with fmpy's high-level FMU2Slave methods."""
    comps = {}
    for name in ("QuarterCar", "HersController", "Road"):
        path = str(fmu_dir / f"{name}.fmu")
        md = read_model_description(path)
        s = FMU2Slave(guid=md.guid, unzipDirectory=extract(path), modelIdentifier=name, instanceName=name)
        cb = make_callbacks([])
        s.instantiate(callbacks=cb)
        s._keep_cb = cb
        s.setupExperiment(startTime=0.0, stopTime=n * h)
        comps[name] = (s, {v.name: v.valueReference for v in md.modelVariables})
    (car, cv), (ctl, kv), (road, rv) = comps["QuarterCar"], comps["HersController"], comps["Road"]
    road.setInteger([rv["profile"]], [1])
    ctl.setInteger([kv["controller"]], [1])
    for s, _ in comps.values():
        s.enterInitializationMode()
    plant_out = ["fd", "vd", "z2dot", "z1dot"]

    from_ctl = ["F", "dF_dvd", "F_0"] + [f"fv_{k}_{j}" for j in range(1, 18) for k in ("vd", "F")]

    def to_car():
        vals = ctl.getReal([kv[n] for n in from_ctl]) + road.getReal([rv["q"], rv["qdot"]])
        car.setReal([cv[n] for n in from_ctl + ["q", "qdot"]], vals)

    def to_ctl():
        ctl.setReal([kv[n] for n in plant_out], car.getReal([cv[n] for n in plant_out]))

    to_car()
    car.exitInitializationMode()
    to_ctl()
    ctl.exitInitializationMode()
    road.exitInitializationMode()
    z2ddot = [car.getReal([cv["z2ddot"]])[0]]
    for k in range(n):
        t = k * h
        if gauss_seidel:
            to_car()
            car.doStep(t, h)
            to_ctl()
            ctl.doStep(t, h)
            road.doStep(t, h)
        else:
            to_car()
            to_ctl()
            for s in (car, ctl, road):
                s.doStep(t, h)
        z2ddot.append(car.getReal([cv["z2ddot"]])[0])
    for s, _ in comps.values():
        s.terminate()
        s.freeInstance()
    return np.array(z2ddot)


@pytest.mark.parametrize("algorithm", ["gauss-seidel", "jacobi"])
def test_master_equals_hand_written_loop(fmu_dir, algorithm):
    n, h = 400, 1e-3
    ref = _hand_loop(fmu_dir, n, h, gauss_seidel=algorithm == "gauss-seidel")
    r = Master(read_ssp(fmu_dir / "HersSystem.ssp"), h, n * h, algorithm=algorithm, values=VALUES).run()
    assert np.max(np.abs(r["QuarterCar.z2ddot"] - ref)) <= 1e-12 * np.max(np.abs(ref))


@pytest.mark.parametrize("algorithm", ["gauss-seidel", "jacobi"])
def test_converges_to_monolithic_reference(fmu_dir, algorithm):
    """Plain F coupling: the error against the continuous closed loop shrinks with the step."""
    ref = simulate(Road(RoadParams(profile="bump")), 0.6, 1e-3, law="npc", mode="continuous", h_int=1e-5)
    system = read_ssp(fmu_dir / "HersSystem.ssp")
    system.connections = PLAIN_CONNECTIONS
    errors = []
    for h in (4e-3, 2e-3, 1e-3, 5e-4):
        r = Master(system, h, 0.6, algorithm=algorithm, values=VALUES).run()
        a = np.interp(r.time, ref["time"], ref["z2ddot"])
        errors.append(np.sqrt(np.mean((r["QuarterCar.z2ddot"] - a) ** 2)) / np.sqrt(np.mean(a ** 2)))
    assert all(e2 < e1 for e1, e2 in zip(errors, errors[1:])), errors
    assert errors[-1] < 0.02, errors


def test_time_grid_is_exact(fmu_dir):
    r = Master(read_ssp(fmu_dir / "HersSystem.ssp"), 1e-3, 1.0, values=VALUES).run()
    assert np.array_equal(r.time, 0.0 + 1e-3 * np.arange(1001))


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.stem)
def test_every_scenario_parses_and_runs(fmu_dir, path):
    sc = load_scenario(path, fmu_dir=fmu_dir, overrides={"scenario": {"stop_time": 0.2, "t_metrics_from": 0.0}})
    for v in sc.compare:
        from cosim.run import run_variant
        out = run_variant(sc, v)
        assert np.all(np.isfinite(out.result.data)) and out.metrics["rms_z2ddot_m_s2"] >= 0


def _short(tmp_path, src="bump.toml", stop=0.3):
    text = (ROOT / "cosim" / "scenarios" / src).read_text().replace("stop_time = 2.0", f"stop_time = {stop}")
    text = text.replace('algorithm = "gauss-seidel"', 'algorithm = "gauss-seidel"\nsystem = "HersSystem.ssp"')
    p = tmp_path / src
    p.write_text(text)
    return p


def test_cli_run_writes_csv_json_png(fmu_dir, tmp_path, capsys):
    sc = _short(tmp_path)
    assert cli(["run", str(sc), "--controller", "npc", "--fmus", str(fmu_dir), "--out", str(tmp_path / "r")]) == 0
    cols, units = read_csv(tmp_path / "r" / "bump_npc.csv")
    assert units["time"] == "s" and units["QuarterCar.z2ddot"] == "m/s2" and units["HersController.F"] == "N"
    assert np.array_equal(cols["time"], 1e-3 * np.arange(301))
    meta = json.loads((tmp_path / "r" / "bump_npc.json").read_text())
    assert meta["complete"] and meta["metrics"]["peak_z2ddot_m_s2"] == pytest.approx(cols["QuarterCar.z2ddot"][
        np.argmax(np.abs(cols["QuarterCar.z2ddot"]))])
    assert (tmp_path / "r" / "bump_npc.png").stat().st_size > 1000


def test_cli_compare(fmu_dir, tmp_path, capsys):
    sc = _short(tmp_path)
    assert cli(["compare", str(sc), "--fmus", str(fmu_dir), "--out", str(tmp_path / "c")]) == 0
    table = (tmp_path / "c" / "bump_compare.md").read_text()
    assert "| metric | passive | skyhook | npc |" in table
    assert (tmp_path / "c" / "bump_compare.png").exists()


def test_cli_info(fmu_dir, capsys):
    assert cli(["info", str(fmu_dir / "HersController.fmu")]) == 0
    out = capsys.readouterr().out
    assert "HersController" in out and "P_elec" in out and "W" in out


def test_cli_reproduce_quick(fmu_dir, tmp_path):
    assert cli(["reproduce", "--quick", "--fmus", str(fmu_dir), "--out", str(tmp_path)]) == 0
    text = (tmp_path / "reproduction.md").read_text()
    assert "| quantity | paper | this project | difference | baseline |" in text
    for fig in ("fig7_hesa_loops", "fig8_impulse", "fig9_amplitude_frequency", "fig13_bump", "fig14_random",
                "fig15_current_map"):
        assert (tmp_path / "figures" / f"{fig}.png").exists()
    assert (tmp_path / "figures" / "fig15_current_map.csv").exists()
    # every row of the main table names its baseline
    main = text.split("\n## ", 1)[0]
    rows = [ln for ln in main.splitlines() if ln.startswith("| ") and "quantity" not in ln]
    assert rows and all(ln.rstrip(" |").split("|")[-1].strip() for ln in rows)
    # the readings: what --quick does not change is the committed report, to the printed digits
    assert (tmp_path / "figures" / "readings.png").exists()
    from test_readings import assert_matches_committed
    assert_matches_committed(text)


@pytest.mark.parametrize("edit,key", [
    ("[road]\nprofile = \"bump\"", "road.amplitud"),
    ("step = 0.001", "scenario.step"),
    ("\na = 0.1", "road.a"),
    ("m_b = 400.0", "vehicle.m_b"),
    ("[scenario]", "scenario.colour"),
    ("controller = \"npc\"", "controllers.npc.controller"),
])
def test_bad_scenario_one_line_exit_2(fmu_dir, tmp_path, capsys, edit, key):
    sc = _short(tmp_path)
    text = sc.read_text()
    replacement = {"road.amplitud": "[road]\nprofile = \"bump\"\namplitud = 0.01", "scenario.step": "step = -0.001",
                   "road.a": "\na = \"tall\"", "vehicle.m_b": "m_b = 0.0", "scenario.colour": "[scenario]\ncolour = 1",
                   "controllers.npc.controller": "controller = \"fuzzy\""}[key]
    sc.write_text(text.replace(edit, replacement, 1))
    assert cli(["run", str(sc), "--fmus", str(fmu_dir), "--out", str(tmp_path / "r")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and str(sc) in err and key in err


def test_missing_fmu_says_build(tmp_path, capsys):
    sc = _short(tmp_path)
    assert cli(["run", str(sc), "--fmus", str(tmp_path / "nowhere")]) == 2
    assert "python build_fmu.py" in capsys.readouterr().err


def test_python_m_cosim(fmu_dir):
    proc = subprocess.run([sys.executable, "-m", "cosim", "info", str(fmu_dir / "Road.fmu")], capture_output=True,
                          text=True, cwd=ROOT)
    assert proc.returncode == 0 and "profile" in proc.stdout


def test_swap_by_scenario(fmu_dir, tmp_path):
    """[system.components] replaces one FMU: here the same plant under another file name."""
    shutil.copy(fmu_dir / "QuarterCar.fmu", tmp_path / "OtherPlant.fmu")
    sc = _short(tmp_path)
    sc.write_text(sc.read_text() + '\n[system.components]\nQuarterCar = "OtherPlant.fmu"\n')
    s = load_scenario(sc, fmu_dir=fmu_dir)
    assert s.components["QuarterCar"].name == "OtherPlant.fmu"
    with pytest.raises(ScenarioError, match="system.components.Gearbox"):
        sc.write_text(sc.read_text() + 'Gearbox = "OtherPlant.fmu"\n')
        load_scenario(sc, fmu_dir=fmu_dir)
