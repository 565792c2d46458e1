"""fmu-manipulation-toolbox's check of an FMU (``fmutool -input FMU -check``), run in a child process."""
from __future__ import annotations

import subprocess
import sys

__all__ = ["fmutool_check"]

_FMUTOOL = ("import sys; from fmu_manipulation_toolbox.cli.fmutool import fmutool; "
            "sys.argv[0] = 'fmutool'; sys.exit(fmutool())")


def fmutool_check(fmu, cwd, timeout=120):
    """Run ``fmutool -input FMU -check`` (fmu-manipulation-toolbox) in `cwd` and return (returncode,
    combined output). It is the console script's entry point run with this interpreter, so no PATH
    lookup is needed."""
    proc = subprocess.run([sys.executable, "-c", _FMUTOOL, "-input", str(fmu), "-check"], cwd=cwd,
                          capture_output=True, text=True, timeout=timeout)
    return proc.returncode, proc.stdout + proc.stderr

