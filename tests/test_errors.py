"""One exception family for user errors: the CLI exits 2 on it alone, and a bug shows its traceback."""
import pytest

from cosim import cli
from cosim.contract import ContractError
from cosim.errors import CosimInputError, MissingFileError, ScenarioError
from cosim.fmu import CosimError
from cosim.sweep import SweepError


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
