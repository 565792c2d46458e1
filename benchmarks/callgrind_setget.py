"""Instructions per value of the native FMUs' real setter and getter, counted by valgrind's callgrind.

    python benchmarks/callgrind_setget.py [--root REPO] [--model QuarterCar] [--calls 2000]

Builds the native FMU of --model (FMI 2.0 and FMI 3.0) from the checkout --root (default: this one), puts
it into step mode and calls fmi2SetReal / fmi2GetReal (fmi3SetFloat64 / fmi3GetFloat64) --calls times with
1 and with 64 values (the first Real input, repeated) from a small C host under ``valgrind --tool=callgrind``,
once K and once 2 K times: the difference of the two instruction counts over K is the cost of one call
(start-up and loading cancelled out), and from the calls of 1 and of 64 values, the cost of each further
value.  This is a benchmark: it
prints figures and asserts nothing.
"""
import argparse
import re
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path[:0] = [str(ROOT)]

from hers_io import model_description  # noqa: E402

HOST = r"""
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
typedef void *P;
typedef unsigned (*VrFn2)(P, const unsigned *, size_t, double *);
typedef unsigned (*VrFn3)(P, const unsigned *, size_t, double *, size_t);
int main(int argc, char **argv) {
    void *L = dlopen(argv[1], RTLD_NOW);
    const char *guid = argv[2];
    int fmi = atoi(argv[3]), n = atoi(argv[5]), calls = atoi(argv[6]), i, k;
    unsigned vr[64];
    double v[64];
    P c;
    for (i = 0; i < n; i++) vr[i] = (unsigned)atoi(argv[4]);
    if (L == NULL) return 2;
    if (fmi == 2) {
        P cb[5] = {0};
        VrFn2 set = (VrFn2)dlsym(L, "fmi2SetReal"), get = (VrFn2)dlsym(L, "fmi2GetReal");
        c = ((P(*)(const char *, int, const char *, const char *, P, int, int))dlsym(L, "fmi2Instantiate"))(
            "b", 1, guid, "file:///tmp", cb, 0, 0);
        ((int (*)(P, int, double, double, int, double))dlsym(L, "fmi2SetupExperiment"))(c, 0, 0, 0, 0, 0);
        ((int (*)(P))dlsym(L, "fmi2EnterInitializationMode"))(c);
        ((int (*)(P))dlsym(L, "fmi2ExitInitializationMode"))(c);
        get(c, vr, 1, v);
        for (i = 1; i < n; i++) v[i] = v[0];
        for (k = 0; k < calls; k++)
            if (argv[7][0] == 's' ? set(c, vr, (size_t)n, v) : get(c, vr, (size_t)n, v)) return 3;
    } else {
        VrFn3 set = (VrFn3)dlsym(L, "fmi3SetFloat64"), get = (VrFn3)dlsym(L, "fmi3GetFloat64");
        c = ((P(*)(const char *, const char *, const char *, int, int, int, int, P, size_t, P, P, P))dlsym(
            L, "fmi3InstantiateCoSimulation"))("b", guid, "/tmp", 0, 0, 0, 0, NULL, 0, NULL, NULL, NULL);
        ((int (*)(P, int, double, double, int, double))dlsym(L, "fmi3EnterInitializationMode"))(c, 0, 0, 0, 0, 0);
        ((int (*)(P))dlsym(L, "fmi3ExitInitializationMode"))(c);
        get(c, vr, 1, v, 1);
        for (i = 1; i < n; i++) v[i] = v[0];
        for (k = 0; k < calls; k++)
            if (argv[7][0] == 's' ? set(c, vr, (size_t)n, v, (size_t)n) : get(c, vr, (size_t)n, v, (size_t)n)) return 3;
    }
    return 0;
}
"""


def build(root, model, fmi, work):
    out = work / f"fmi{fmi}"
    subprocess.run([sys.executable, str(root / "build_fmu.py"), model, "--native", "--fmi", str(fmi), "--out", str(out)],
                   check=True, capture_output=True, cwd=root)
    fmu = next(out.glob(f"{model}*.fmu"))
    with zipfile.ZipFile(fmu) as z:
        z.extractall(work / f"x{fmi}")
    md = model_description.read(work / f"x{fmi}")
    vr = next(v.value_reference for v in md.variables if v.causality == "input" and v.type in ("Real", "Float64"))
    so = next((work / f"x{fmi}" / "binaries").glob(f"*linux*/{model}.so"))
    return so, md.guid, vr


def instructions(host, so, guid, fmi, vr, n, calls, which, work):
    out = work / "cg.out"
    proc = subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", str(host), str(so), guid,
                           str(fmi), str(vr), str(n), str(calls), which], capture_output=True, text=True)
    if proc.returncode:
        raise RuntimeError(proc.stderr[-800:])
    return int(re.search(r"Collected : (\d+)", proc.stderr).group(1))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--root", type=Path, default=ROOT, help="checkout to build the FMUs from")
    ap.add_argument("--model", default="QuarterCar")
    ap.add_argument("--calls", type=int, default=2000, help="K")
    args = ap.parse_args(argv)
    root = args.root.resolve()
    with tempfile.TemporaryDirectory(prefix="callgrind_setget_") as tmp:
        tmp = Path(tmp)
        print(f"instructions per call (callgrind, {args.model} native, built from {root})")
        (tmp / "host.c").write_text(HOST)
        host = tmp / "host"
        subprocess.run(["cc", "-O2", "-o", str(host), str(tmp / "host.c"), "-ldl"], check=True)
        k = args.calls
        for fmi, names in ((2, ("fmi2SetReal", "fmi2GetReal")), (3, ("fmi3SetFloat64", "fmi3GetFloat64"))):
            so, guid, vr = build(root, args.model, fmi, tmp)
            for name in names:
                which = "set" if "Set" in name else "get"
                count = {(n, c): instructions(host, so, guid, fmi, vr, n, c, which, tmp) for n in (1, 64) for c in (k, 2 * k)}
                one = (count[1, 2 * k] - count[1, k]) / k
                more = ((count[64, 2 * k] - count[64, k]) / k - one) / 63
                print(f"  {name:16s} {one:8.1f} per call of 1 value, {more:6.1f} per further value", flush=True)


if __name__ == "__main__":
    main()
