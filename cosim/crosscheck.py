"""The FMI cross-check reference sets, run: each set of `fmus.crosscheck` through `cosim.master.replay`.

    python -m cosim.crosscheck OUT/cross-check --fmu-dir OUT [--build native]

fmus.crosscheck defines the sets and writes their files; the references come from the FMUs
themselves, run standalone by this master.  The FMU build (build_fmu.py --cross-check) imports no
cosim, so it runs this module as a program.
"""
import argparse
import sys

import numpy as np

from fmus.build import BuildError
from fmus.crosscheck import STEP, TOOLS, prepare, write_set

from .master import FmuCache, replay

__all__ = ["build_cross_check", "main"]


def build_cross_check(root, fmu_dir=None, only=None, case_list=None, build="pythonfmu"):
    """Write the cross-check tree under `root` and return the model folders.

    Parameters
    ----------
    root : path-like
        The tree starts at ``root/fmus/2.0/cs/linux64/...``.
    fmu_dir : path-like or None
        Folder with the FMUs ``python build_fmu.py`` (or ``--native``) built; a case whose FMU is there is
        copied instead of rebuilt.  Variants are always built.
    only : iterable of str or None
        Model names to write (default: all).
    case_list : list of fmus.crosscheck.Case or None
        Default ``fmus.crosscheck.cases(build)``.
    build : str
        "pythonfmu" or "native", for the default case list.
    """
    out = []
    with FmuCache() as cache:
        for plan in prepare(root, fmu_dir, only, case_list, build):
            time = plan.time
            res = replay(plan.fmu, {"time": time, **plan.inputs}, STEP, cache=cache, name=plan.case.model)
            if len(res.time) != len(time) or np.max(np.abs(res.time - time)) > 1e-12:
                raise RuntimeError(f"{plan.case.model}: the run gave {len(res.time)} rows, expected {len(time)}")
            out.append(write_set(plan, res))
    return out


def main(argv=None):
    """Write the sets and print each folder; on failure print one line and return 1."""
    ap = argparse.ArgumentParser(prog="python -m cosim.crosscheck", description=__doc__.split("\n\n")[0])
    ap.add_argument("root", help="the cross-check tree (OUT/cross-check)")
    ap.add_argument("--fmu-dir", help="folder of the built FMUs, copied instead of rebuilt")
    ap.add_argument("--build", choices=sorted(TOOLS), default="pythonfmu")
    ap.add_argument("--prog", default=ap.prog, help=argparse.SUPPRESS)  # the caller named in a failure's line
    args = ap.parse_args(argv)
    try:
        folders = build_cross_check(args.root, fmu_dir=args.fmu_dir, build=args.build)
    except (BuildError, RuntimeError, FileNotFoundError) as e:
        print(f"{args.prog}: {e}", file=sys.stderr)
        return 1
    print("".join(f"built {d}\n" for d in folders), end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
