"""The call sequence each committed corpus input decodes to, as a short fingerprint.

    python -m fuzz.corpus_calls OUT_DIR [--write]   # OUT_DIR: what ``python -m fuzz.build OUT_DIR`` built

The harness replays one input with ``HERS_FUZZ_VERBOSE=1`` and prints every FMI call it makes, with its
arguments, the status and the oracle's state; the pointers an instance gets are masked, as they differ
from run to run.  The sha256 of those lines is the input's fingerprint.  tests/data/fuzz_corpus_calls.json
holds the fingerprints the engines gave when the corpora were committed: a change of the byte decoder, of
the sequences or of the oracle's states shows as a file whose fingerprint differs.  ``--write`` records
them again, which is only right after a deliberate change of what an input means.
"""
from __future__ import annotations

import hashlib
import json
import re
import subprocess
import sys
from pathlib import Path

from fuzz import build as fb

__all__ = ["REFERENCE", "calls_of", "fingerprint", "fingerprints", "main"]

REFERENCE = Path(__file__).resolve().parent.parent / "tests" / "data" / "fuzz_corpus_calls.json"
_POINTER = re.compile(r"0x[0-9a-f]+")


def calls_of(harness: Path, target_dir: Path, path: Path) -> list[str]:
    """The calls the harness makes for one corpus input (pointers masked).

    Parameters
    ----------
    harness : Path
        fmi2_harness or fmi3_harness, as ``fuzz.build.build_tools`` built it.
    target_dir : Path
        The built target directory.
    path : Path
        One corpus file.

    Returns
    -------
    list of str
        One line per call, in order.
    """
    env = fb.sanitizer_env(target_dir)
    env["HERS_FUZZ_VERBOSE"] = "1"
    proc = subprocess.run([str(harness), str(target_dir), "--replay", str(path)], capture_output=True, text=True,
                          timeout=300, env=env)
    if proc.returncode != 0:
        raise RuntimeError(f"{harness.name} {path}: exit {proc.returncode}\n{proc.stderr[-3000:]}")
    return [_POINTER.sub("0x?", line) for line in proc.stderr.splitlines()]


def fingerprint(lines: list[str]) -> str:
    """sha256 (hex) of the call lines, one per line."""
    return hashlib.sha256("".join(line + "\n" for line in lines).encode()).hexdigest()


def fingerprints(out: Path, targets: tuple[str, ...] | None = None) -> dict[str, dict[str, str]]:
    """{target: {corpus file name: fingerprint}} for the targets built in out (default: all fuzzed ones)."""
    result: dict[str, dict[str, str]] = {}
    for target in targets or (*fb.FUZZ_TARGETS, *fb.FUZZ_TARGETS3):
        harness = Path(out) / "bin" / f"fmi{fb.fmi_version_of(target)}_harness"
        files = sorted((fb.CORPUS / target).iterdir())
        result[target] = {f.name: fingerprint(calls_of(harness, Path(out) / target, f)) for f in files}
    return result


def main(argv: list[str] | None = None) -> int:
    import argparse

    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out", type=Path, help="the directory fuzz.build built the tools and targets into")
    ap.add_argument("--write", action="store_true", help=f"record the fingerprints in {REFERENCE.name}")
    args = ap.parse_args(argv)
    got = fingerprints(args.out)
    if args.write:
        REFERENCE.write_text(json.dumps(got, indent=1, sort_keys=True) + "\n", encoding="ascii")
        return 0
    want = json.loads(REFERENCE.read_text(encoding="ascii"))
    bad = [f"{t}/{n}" for t in want for n in want[t] if got.get(t, {}).get(n) != want[t][n]]
    print("\n".join(bad) or "every corpus input decodes to the recorded calls")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
