"""Which build of the FMUs a command runs on: the pythonfmu build (fmus/) or the native C build (fmus/native/).

Both builds have the same FMU and component names and an SSP with the same connections
(``HersSystem.ssp``), so choosing a build is choosing the folder the system file is taken from, the
``fmu_dir`` that every command already passes down (scenarios, sweeps, the benchmark, the paper
reproduction).  `fmu_dir_of` is the one place where ``--native`` becomes that folder; a sweep row
records it (column ``fmu_dir``), so ``hers-cosim run --from-sweep`` re-runs a row on the build it ran on.
"""
from pathlib import Path

from .errors import CosimInputError, MissingFileError
from .scenario_checks import PROJECT_FMUS

__all__ = ["NATIVE_DIR", "BUILT_FILES", "fmu_dir_of", "native_dir", "build_of"]

#: Where `python build_fmu.py --native` writes the native FMI 2.0 FMUs and their HersSystem.ssp.
NATIVE_DIR = PROJECT_FMUS / "native"
#: What a command needs from a build folder.
BUILT_FILES = ("HersSystem.ssp", "HersController.fmu", "QuarterCar.fmu", "Road.fmu")


def native_dir():
    """fmus/native/, after checking that it is built (MissingFileError naming the build command if not)."""
    missing = [n for n in BUILT_FILES if not (NATIVE_DIR / n).exists()]
    if missing:
        raise MissingFileError(f"--native: the native FMUs are not built ({', '.join(missing)} missing in "
                               f"{NATIVE_DIR}); run `python build_fmu.py --native`")
    return NATIVE_DIR


def fmu_dir_of(fmus=None, native=False):
    """The ``fmu_dir`` of a command's ``--fmus DIR`` and ``--native`` options (None: the default lookup)."""
    if native and fmus is not None:
        raise CosimInputError(f"--native and --fmus {fmus} cannot be combined: --native takes the FMUs from "
                              f"{NATIVE_DIR}")
    return str(native_dir()) if native else fmus


def build_of(fmu_dir):
    """'native' when `fmu_dir` is the native build's folder, else 'pythonfmu' (the default) or the folder."""
    if not fmu_dir:
        return "pythonfmu"
    folder = Path(fmu_dir).resolve()
    if folder == NATIVE_DIR.resolve():
        return "native"
    return "pythonfmu" if folder == PROJECT_FMUS.resolve() else str(fmu_dir)
