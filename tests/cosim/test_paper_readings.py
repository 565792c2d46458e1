"""The readings of the paper (cosim/paper_readings.py): the algebra, and the committed report's table.

The --quick report is recomputed once per test session by tests/cosim/test_cli.py::test_cli_reproduce_quick, which
compares every cell that --quick does not change (the bump, the algebra, the fits on the bump) with the committed
docs/reproduction.md through `assert_matches_committed` below, to the printed digits.
"""
import math
import re
from pathlib import Path

import numpy as np
import pytest

from cosim.paper_readings import COLUMNS, EQ37, car_matrix, fit, identify_eq37, matches_eq38, roots_text

ROOT = Path(__file__).resolve().parent.parent.parent
REPORT = ROOT / "docs" / "reproduction.md"
MARK = "†"


def readings_table(text):
    """{reading: [cells...]} of the "Readings of the paper" table of a report, and its header."""
    section = text.split("## Readings of the paper", 1)[1]
    lines = [ln for ln in section.splitlines() if ln.startswith("| ")]
    split = (lambda ln: [c.strip() for c in ln.strip().strip("|").split(" | ")])
    head, body = split(lines[0]), [split(ln) for ln in lines[1:]]
    assert all(len(r) == len(head) for r in body), "a cell contains a '|'"
    return head, {r[0]: r[1:] for r in body}


def assert_matches_committed(quick_text, committed_text=None):
    """Every cell of the quick report without the quick mark equals the committed report's cell."""
    head_q, quick = readings_table(quick_text)
    head_c, full = readings_table(committed_text if committed_text is not None else REPORT.read_text())
    assert head_q == head_c
    compared = 0
    for name, cells in quick.items():
        if MARK in name:
            continue
        assert name in full, f"row {name!r} of the quick report is missing from docs/reproduction.md"
        for col, got, want in zip(head_q[1:], cells, full[name]):
            if MARK not in got:
                assert got == want, f"{name} / {col}: quick {got!r} != committed {want!r} (regenerate the report)"
                compared += 1
    assert compared >= 60, compared


# ---- the algebra ---------------------------------------------------------------------------------
def test_eq37_identification_reproduces_its_roots():
    car = identify_eq37(400.0)
    a = car_matrix(**car)
    assert np.poly(a) == pytest.approx(EQ37, rel=1e-9)
    assert matches_eq38(np.linalg.eigvals(a))
    assert car["m_w"] == pytest.approx(40.0, rel=1e-4) and car["k_t"] == pytest.approx(2.0e5, rel=1e-4)
    # the 21.32 rad/s pair is the whole car on its tyre, the suspension locked by the damper
    assert math.sqrt(car["k_t"] / (car["m_b"] + car["m_w"])) == pytest.approx(21.319, rel=2e-4)
    assert car["k_s"] / car["c"] == pytest.approx(0.0237, rel=2e-3)


def test_table1_is_not_eq37():
    a = car_matrix(400.0, 50.0, 15000.0, 1e5, 16214.22)
    assert not matches_eq38(np.linalg.eigvals(a))
    assert roots_text(np.linalg.eigvals(a)) == "-358.9, -2.469 ± 14.65j, -0.9472"


def test_eq1_as_printed_mirrors_every_root():
    ours = np.sort_complex(np.linalg.eigvals(car_matrix(400.0, 50.0, 15000.0, 1e5, 16214.22)))
    literal = np.sort_complex(np.linalg.eigvals(car_matrix(400.0, 50.0, 15000.0, 1e5, 16214.22, body_sign=1.0)))
    assert np.allclose(np.sort_complex(-ours), literal) and np.all(literal.real > 0)


def test_spring_cancellation_leaves_the_body_free():
    z = np.linalg.eigvals(car_matrix(400.0, 50.0, 15000.0, 1e5, 0.0, f_fd=-15000.0))
    assert roots_text(z) == "0, 0, 0 ± 44.72j"


def test_fit_finds_both_roots_of_a_valley():
    grid = list(np.geomspace(1.0, 1000.0, 7))
    fn = (lambda x: (math.log10(x) - 1.5) ** 2)
    roots = fit(fn, 0.2, grid, [fn(x) for x in grid], rtol=1e-12)
    assert roots == pytest.approx([10 ** (1.5 - math.sqrt(0.2)), 10 ** (1.5 + math.sqrt(0.2))], rel=1e-8)
    assert fit(fn, 0.2, grid, [fn(x) for x in grid]) == pytest.approx(roots, rel=0.2)  # --quick: interpolated
    assert fit(fn, 0.25, grid, [fn(x) for x in grid], rtol=1e-12) == pytest.approx([10.0, 100.0])  # on the grid
    assert fit(fn, -1.0, grid, [fn(x) for x in grid], rtol=1e-10) == []


# ---- the committed report --------------------------------------------------------------------------
def test_committed_report_has_every_reading_and_no_quick_cells():
    text = REPORT.read_text()
    assert MARK not in text and "--quick" not in text.split("\n", 3)[2]
    head, rows = readings_table(text)
    assert head == ["reading", "what it changes"] + [t for _, t in COLUMNS] + ["verdict"]
    groups = {re.match(r"(\d+)\. ", n).group(1) for n in rows if re.match(r"\d+\. ", n)}
    assert groups == {str(k) for k in range(1, 8)}
    assert {r[-1] for r in rows.values()} <= {"consistent", "partly", "ruled out"}
    assert "inference from numbers, not the authors' statement" in text and "**Closing.**" in text
    assert (ROOT / "docs" / "figures" / "readings.png").exists()


def test_committed_report_states_its_conventions():
    text = REPORT.read_text()
    assert "Eq. 43 as printed" in text.split("|", 1)[0] and "RMS over t = 2-20 s" in text.split("|", 1)[0]
    assert "RMS body acceleration per law over t = 2-20 s" in text
    assert "depends on the ratio |vd| / |fd|, never on the amplitude" in text
