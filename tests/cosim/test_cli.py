"""The hers-cosim CLI: run, compare, info, reproduce, python -m cosim; one error family, one line and exit 2."""
import json
import subprocess
import sys

import numpy as np
import pytest

from cosim import cli
from cosim.cli import main
from cosim.contract import ContractError
from cosim.errors import CosimInputError, MissingFileError, ScenarioError
from cosim.fmu import CosimError
from cosim.results import read_csv
from cosim.sweep import SweepError
from tests.support.scenarios import ROOT, short_scenario


@pytest.mark.parametrize("cls", [ScenarioError, SweepError, ContractError, MissingFileError])
def test_user_errors_are_one_family(cls):
    assert issubclass(cls, CosimInputError) and issubclass(cls, ValueError)


def test_a_missing_file_is_still_a_file_not_found_error():
    assert issubclass(MissingFileError, FileNotFoundError)


def test_a_failed_fmu_call_is_not_a_user_error():
    assert not issubclass(CosimError, CosimInputError)


def test_the_cli_reports_a_user_error_in_one_line_with_exit_2(monkeypatch, capsys):
    def bad_input(args):
        raise CosimInputError("road.v0: must be > 0 but was -1.0 (m/s)\n(second line)")
    monkeypatch.setitem(cli._COMMANDS, "info", bad_input)
    assert cli.main(["info", "x.fmu"]) == 2
    err = capsys.readouterr().err
    assert err == "hers-cosim: road.v0: must be > 0 but was -1.0 (m/s) (second line)\n"


@pytest.mark.parametrize("bug", [KeyError("x"), ValueError("x"), ZeroDivisionError()])
def test_a_bug_in_the_cli_shows_its_traceback(monkeypatch, bug):
    def broken(args):
        raise bug
    monkeypatch.setitem(cli._COMMANDS, "info", broken)
    with pytest.raises(type(bug)):
        cli.main(["info", "x.fmu"])


def test_cli_run_writes_csv_json_png(fmu_dir, tmp_path, capsys):
    sc = short_scenario(tmp_path)
    assert main(["run", str(sc), "--controller", "npc", "--fmus", str(fmu_dir), "--out", str(tmp_path / "r")]) == 0
    cols, units = read_csv(tmp_path / "r" / "bump_npc.csv")
    assert units["time"] == "s" and units["QuarterCar.z2ddot"] == "m/s2" and units["HersController.F"] == "N"
    assert np.array_equal(cols["time"], 1e-3 * np.arange(301))
    meta = json.loads((tmp_path / "r" / "bump_npc.json").read_text())
    assert meta["complete"] and meta["metrics"]["peak_z2ddot_m_s2"] == pytest.approx(cols["QuarterCar.z2ddot"][
        np.argmax(np.abs(cols["QuarterCar.z2ddot"]))])
    assert (tmp_path / "r" / "bump_npc.png").stat().st_size > 1000


def test_cli_compare(fmu_dir, tmp_path, capsys):
    sc = short_scenario(tmp_path)
    assert main(["compare", str(sc), "--fmus", str(fmu_dir), "--out", str(tmp_path / "c")]) == 0
    table = (tmp_path / "c" / "bump_compare.md").read_text()
    assert "| metric | passive | skyhook | npc |" in table
    assert (tmp_path / "c" / "bump_compare.png").exists()


def test_cli_info(fmu_dir, capsys):
    assert main(["info", str(fmu_dir / "HersController.fmu")]) == 0
    out = capsys.readouterr().out
    assert "HersController" in out and "P_elec" in out and "W" in out


def test_cli_reproduce_quick(reproduction_quick):
    tmp_path = reproduction_quick.parent
    text = reproduction_quick.read_text()
    assert "| quantity | paper | this project | difference | baseline |" in text
    for fig in ("fig7_hesa_loops", "fig8_impulse", "fig9_amplitude_frequency", "fig13_bump", "fig14_random",
                "fig15_current_map"):
        assert (tmp_path / "figures" / f"{fig}.png").exists()
    assert (tmp_path / "figures" / "fig15_current_map.csv").exists()
    # every row of the main table names its baseline
    main_table = text.split("\n## ", 1)[0]
    rows = [ln for ln in main_table.splitlines() if ln.startswith("| ") and "quantity" not in ln]
    assert rows and all(ln.rstrip(" |").split("|")[-1].strip() for ln in rows)
    # the readings: what --quick does not change is the committed report, to the printed digits
    assert (tmp_path / "figures" / "readings.png").exists()
    from tests.cosim.test_paper_readings import assert_matches_committed
    assert_matches_committed(text)


def test_missing_fmu_says_build(tmp_path, capsys):
    sc = short_scenario(tmp_path)
    assert main(["run", str(sc), "--fmus", str(tmp_path / "nowhere")]) == 2
    assert "python build_fmu.py" in capsys.readouterr().err


def test_python_m_cosim(fmu_dir):
    proc = subprocess.run([sys.executable, "-m", "cosim", "info", str(fmu_dir / "Road.fmu")], capture_output=True,
                          text=True, cwd=ROOT)
    assert proc.returncode == 0 and "profile" in proc.stdout
