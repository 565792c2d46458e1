"""What the sanitizer tests of FMI 2.0 and 3.0 share: clang 14 from Debian (fuzz/build.py) and the harness runs."""
import os
import re
import subprocess

import pytest

from fuzz import build as fb


def require_clang():
    """Skip the calling test module without clang, or fail if HERS_REQUIRE_SANITIZERS=1 (.ci/run sets it).

    Call it at module level, before anything that builds.
    """
    try:
        fb.clang()
        return
    except fb.BuildError:
        pass
    if os.environ.get("HERS_REQUIRE_SANITIZERS") == "1":
        raise RuntimeError(f"clang is required (HERS_REQUIRE_SANITIZERS=1): apt-get install {fb.APT_PACKAGES}")
    pytest.skip(f"clang not found (apt-get install {fb.APT_PACKAGES})", allow_module_level=True)


#: any sanitizer's or oracle's report (the FMI 2.0 and 3.0 engines, the C stub's own checks)
REPORT = re.compile(r"ERROR: (AddressSanitizer|LeakSanitizer|UndefinedBehaviorSanitizer|libFuzzer)|"
                    r"runtime error:|==fmi[23]-oracle==|==stub==")


def run(cmd, target_dir, timeout=300, **env_extra):
    """Run a sanitized host on a target: the process and its output (stdout + stderr)."""
    env = fb.sanitizer_env(target_dir)
    env.update(env_extra)
    proc = subprocess.run([str(c) for c in cmd], capture_output=True, text=True, timeout=timeout, env=env)
    return proc, proc.stdout + proc.stderr


def assert_clean(proc, output):
    found = REPORT.search(output)
    assert proc.returncode == 0 and not found, f"exit {proc.returncode}:\n{output[-6000:]}"


def assert_battery_ran_in_full(built, target, calls, ok, error):
    """The harness's battery on a target of built (tools, targets) ends clean, with more FMI calls, OK and
    Error statuses than given (it ran in full, both ways)."""
    tools, targets = built
    proc, out = run([tools["harness"], targets[target]], targets[target])
    assert_clean(proc, out)
    m = re.search(r"battery: (\d+) FMI calls \(OK (\d+), Warning \d+, Discard \d+, Error (\d+)", out)
    assert m, out
    got_calls, got_ok, got_error = map(int, m.groups())
    assert got_calls > calls and got_ok > ok and got_error > error, out


def replay_corpus_clean(built, target):
    """Replay every file of the target's committed corpus through the harness, which must end clean: the
    names replayed."""
    tools, targets = built
    files = sorted((fb.CORPUS / target).iterdir())
    proc, out = run([tools["harness"], targets[target], "--replay", *files], targets[target])
    assert_clean(proc, out)
    return {f.name for f in files}
