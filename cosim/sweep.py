"""Parameter sweeps and Monte Carlo studies: many runs of one scenario, in parallel, into one table.

A sweep file (TOML) names a base scenario and what to vary::

    [sweep]
    name = "speed_class"                    # default: the file's stem
    description = "..."
    scenario = "../scenarios/random_C_20.toml"   # relative to this file
    controllers = ["passive", "skyhook", "npc"]  # variants of the scenario (default: its compare list)
    realisations = 3                        # road seeds per point: first_seed, first_seed + 1, ...
    first_seed = 1
    # seeds = [1, 7, 42]                    # or the seeds themselves
    samples = 20                            # [random] only: number of sampled points
    sampling_seed = 0                       # [random] only: seed of the sampler

    [set]                                   # fixed values, applied to every run
    "scenario.stop_time" = 10.0

    [grid]                                  # every combination of these lists
    "road.v0" = [10.0, 20.0, 30.0]
    "road.class" = ["A", "B", "C", "D"]     # ISO 8608 class -> road.Gq
    "controllers.skyhook.c_sky" = {from = 1000.0, to = 4000.0, num = 4, scale = "log"}

    [random]                                # `samples` draws, crossed with the grid
    "controller.I_max" = {dist = "uniform", low = 3.0, high = 5.0}
    "vehicle.m_b" = {dist = "loguniform", low = 300.0, high = 500.0}
    "road.class" = {dist = "choice", values = ["B", "C"]}

    [plot]                                  # `--plot` (all optional)
    x = "road.v0"                           # default: the first varied parameter
    facet = "road.class"                    # one panel column per value (default: the second one)
    metrics = ["rms_z2ddot_m_s2", "mean_p_elec_W"]

A parameter is ``section.key`` as in scenario files: ``road.*``, ``vehicle.*``
(the plant), ``controller.*`` (every variant), ``controllers.NAME.*`` (one
variant: other variants' runs ignore it), ``values.COMPONENT.*`` and
``scenario.stop_time / step / algorithm / t_metrics_from``; ``road.class``
(A..H) sets ``road.Gq`` from `ROAD_CLASSES`.  The road seed is set by
``realisations`` / ``seeds``, never as a parameter.  Dotted keys may be
quoted (``"road.v0" = ...``) or written as TOML tables (``road.v0 = ...``).

Every run is one row of the result table: a stable ``run_id`` (a hash of the
base scenario's text, the controller and every value set), ``controller``,
``seed``, one column per varied parameter, ``status`` (ok / failed),
``error``, the metrics of `cosim.run.run_variant`, ``wall_s``, and
``scenario`` / ``fmu_dir`` / ``overrides`` (JSON), which are enough to re-run
the row alone (`rerun_row`, ``hers-cosim run --from-sweep TABLE ROW``).
Rows are appended to ``NAME.parts.jsonl`` as runs finish and consolidated
into ``NAME.parquet`` (``NAME.csv`` without pyarrow); a re-run of the sweep
skips the rows whose status is ok.
"""
import atexit
import hashlib
import itertools
import json
import math
import os
import random as _random
import sys
import tempfile
import time as _time
import warnings
import zipfile
from dataclasses import dataclass, field
from pathlib import Path


from .contract import ContractError, CouplingWarning
from .scenario import SECTIONS, ScenarioError, load_scenario, read_toml

__all__ = ["Sweep", "SweepError", "SweepResult", "ROAD_CLASSES", "load_sweep", "run_sweep", "run_task",
           "read_table", "write_table", "table_path", "find_row", "rerun_row", "plot_sweep", "METRICS"]

#: ISO 8608 road classes: G_q(n0) at n0 = 0.1 1/m [m^3], geometric mean of each class (A = 16e-6, x4 per class).
ROAD_CLASSES = {c: 16e-6 * 4 ** i for i, c in enumerate("ABCDEFGH")}
#: Metric columns drawn by `plot_sweep` by default.
METRICS = ("rms_z2ddot_m_s2", "mean_p_elec_W")

_SWEEP_KEYS = {"name": str, "description": str, "scenario": str, "controllers": list, "realisations": int,
               "first_seed": int, "seeds": list, "samples": int, "sampling_seed": int}
_TOP = {"sweep", "set", "grid", "random", "plot"}
_SCENARIO_PARAMS = {"stop_time", "step", "algorithm", "t_metrics_from"}
_DISTS = {"uniform": ("low", "high"), "loguniform": ("low", "high"), "choice": ("values",)}
_PLOT_KEYS = {"x": str, "facet": str, "metrics": list}
#: Table columns that are not parameters or metrics.
_META = ("run_id", "controller", "seed", "status", "error", "wall_s", "scenario", "fmu_dir", "overrides",
         "system_sha")


class SweepError(ScenarioError):
    """A sweep file is invalid; the message names the file and the key."""


def _err(path, key, msg):
    return SweepError(f"{path}: {key}: {msg}")


@dataclass
class Sweep:
    """A validated sweep (see the module docstring for the file format)."""

    path: Path
    name: str
    description: str
    scenario: Path
    controllers: list
    seeds: list
    fixed: dict
    grid: dict
    random: dict
    samples: int
    sampling_seed: int
    plot: dict
    fmu_dir: str = None
    scenario_sha: str = ""
    system_sha: str = ""
    params: list = field(default_factory=list)

    def points(self):
        """The parameter points: dicts key -> value, grid product crossed with the random samples."""
        keys = list(self.grid)
        grid = [dict(zip(keys, combo)) for combo in itertools.product(*(self.grid[k] for k in keys))]
        if not self.random:
            return grid
        rng = _random.Random(self.sampling_seed)
        draws = [{k: _draw(rng, spec) for k, spec in self.random.items()} for _ in range(self.samples)]
        return [dict(g, **d) for d in draws for g in grid]

    def runs(self):
        """Every run (a task dict for `run_task`), in table order, duplicates removed."""
        tasks, seen = [], set()
        for point in self.points():
            for ctl in self.controllers:
                for seed in self.seeds:
                    params = {k: (v if _applies(k, ctl) else None) for k, v in point.items()}
                    assign = dict(self.fixed)
                    assign.update({k: v for k, v in params.items() if v is not None})
                    assign["road.seed"] = seed
                    overrides = _overrides(assign)
                    run_id = hashlib.sha1(json.dumps({"scenario": self.scenario_sha, "controller": ctl,
                                                      "overrides": overrides}, sort_keys=True).encode()
                                          ).hexdigest()[:12]
                    if run_id in seen:
                        continue
                    seen.add(run_id)
                    cols = {}
                    for k in self.params:
                        cols[k] = params.get(k)
                        if k == "road.class":
                            cols["road.Gq"] = ROAD_CLASSES[params[k]] if params.get(k) is not None else None
                    tasks.append({"run_id": run_id, "controller": ctl, "seed": seed, "params": cols,
                                  "scenario": str(self.scenario), "fmu_dir": self.fmu_dir,
                                  "overrides": overrides, "system_sha": self.system_sha})
        return tasks


def _applies(key, controller):
    parts = key.split(".")
    return not (parts[0] == "controllers" and parts[1] != controller)


def _draw(rng, spec):
    d = spec["dist"]
    if d == "uniform":
        return rng.uniform(spec["low"], spec["high"])
    if d == "loguniform":
        return math.exp(rng.uniform(math.log(spec["low"]), math.log(spec["high"])))
    return spec["values"][rng.randrange(len(spec["values"]))]


def _overrides(assign):
    """{"road.v0": 20.0, "controllers.npc.I_max": 4.0, ...} -> the nested `load_scenario` overrides."""
    out = {}
    for key, value in assign.items():
        parts = key.split(".")
        if parts == ["road", "class"]:
            parts, value = ["road", "Gq"], ROAD_CLASSES[value]
        table = out
        for p in parts[:-1]:
            table = table.setdefault(p, {})
        table[parts[-1]] = value
    return out


def _flatten(table, leaf=lambda v: not isinstance(v, dict), prefix=""):
    """{"road": {"v0": x}} and {"road.v0": x} -> {"road.v0": x}; `leaf(v)` stops the descent."""
    out = {}
    for k, v in table.items():
        key = f"{prefix}{k}"
        if leaf(v):
            out[key] = v
        else:
            out.update(_flatten(v, leaf, key + "."))
    return out


def _check_key(path, where, key, controllers):
    parts = key.split(".")
    if parts[0] == "scenario":
        if len(parts) != 2 or parts[1] not in _SCENARIO_PARAMS:
            raise _err(path, where, f"scenario parameters are {', '.join(sorted(_SCENARIO_PARAMS))}")
    elif parts[0] in SECTIONS:
        if len(parts) != 2:
            raise _err(path, where, f"must be {parts[0]}.KEY")
        if parts == ["road", "seed"]:
            raise _err(path, where, "the road seed is set by [sweep] realisations / first_seed or seeds")
    elif parts[0] == "controllers":
        if len(parts) != 3:
            raise _err(path, where, "must be controllers.NAME.KEY")
        if parts[1] not in controllers:
            raise _err(path, where, f"{parts[1]!r} is not a swept controller; swept: {', '.join(controllers)}")
    elif parts[0] == "values":
        if len(parts) != 3:
            raise _err(path, where, "must be values.COMPONENT.KEY")
    else:
        raise _err(path, where, "unknown parameter; use road.*, vehicle.*, controller.*, controllers.NAME.*, "
                                "values.COMPONENT.*, scenario.* or road.class")


def _check_value(path, where, key, value, base, fixed, fmu_dir):
    """Validate one value by loading the base scenario with it; return it (floats as float)."""
    if key == "road.class":
        if value not in ROAD_CLASSES:
            raise _err(path, where, f"must be one of {', '.join(ROAD_CLASSES)} (ISO 8608) but was {value!r}")
    if isinstance(value, (dict, list)):
        raise _err(path, where, f"must be a number, string or boolean but was {value!r}")
    assign = dict(fixed)
    assign[key] = value
    try:
        sc = load_scenario(base, fmu_dir=fmu_dir, overrides=_overrides(assign))
    except ScenarioError as e:
        msg = str(e)
        prefix = f"{base}: "
        raise _err(path, where, f"{value!r} is rejected by the scenario: "
                                f"{msg[len(prefix):] if msg.startswith(prefix) else msg}") from None
    # a Real given as an integer (v0 = 10) is the float the run uses, so 10 and 10.0 are one run
    parts = key.split(".")
    if parts[0] in SECTIONS and parts[1] != "class":
        checked = sc.values.get(SECTIONS[parts[0]], {}).get(parts[1])
    elif parts[0] == "controllers":
        checked = sc.controllers.get(parts[1], {}).get(parts[2])
    elif parts[0] == "values":
        checked = sc.values.get(parts[1], {}).get(parts[2])
    else:
        checked = getattr(sc, parts[1], None)
    if isinstance(checked, float) and _is_num(value):
        return float(value)
    return value


def load_sweep(path, fmu_dir=None):
    """Read and check a sweep file.

    Every fixed value, every grid value and the bounds and choices of every
    distribution are checked against the base scenario (`load_scenario` with
    that value), so a run can fail only for a reason found at run time (an
    FMU refusing a combination, a failed step).

    Raises
    ------
    SweepError
        Unknown key, wrong type or a value the scenario rejects (one line naming the file and key).
    FileNotFoundError
        The sweep file, the base scenario or the FMUs are missing.
    """
    path = Path(path)
    raw = read_toml(path, "sweep", SweepError)
    for key, value in raw.items():
        if key not in _TOP:
            raise _err(path, key, f"unknown table; allowed: {', '.join(sorted(_TOP))}")
        if not isinstance(value, dict):
            raise _err(path, key, f"must be a table but was {value!r}")
    sw = raw.get("sweep", {})
    for key, value in sw.items():
        if key not in _SWEEP_KEYS:
            raise _err(path, f"sweep.{key}", f"unknown key; allowed: {', '.join(sorted(_SWEEP_KEYS))}")
        want = _SWEEP_KEYS[key]
        if not isinstance(value, want) or isinstance(value, bool):
            raise _err(path, f"sweep.{key}", f"must be a{'n' if want is int else ''} {want.__name__} but was {value!r}")
    if "scenario" not in sw:
        raise _err(path, "sweep.scenario", "is required (the base scenario file, relative to this file)")
    base = (path.parent / sw["scenario"]).resolve()
    if not base.exists():
        raise FileNotFoundError(f"{path}: sweep.scenario: scenario file {base} does not exist")
    try:
        sc = load_scenario(base, fmu_dir=fmu_dir)
    except ScenarioError as e:
        raise _err(path, "sweep.scenario", str(e)) from None
    controllers = sw.get("controllers", list(sc.compare) or list(sc.controllers))
    if not controllers:
        raise _err(path, "sweep.controllers", f"no controller variant: {base} has no [controllers.*] table")
    for c in controllers:
        if not isinstance(c, str) or c not in sc.controllers:
            raise _err(path, "sweep.controllers", f"{c!r} is not a [controllers.*] table of {base.name}; "
                                                  f"defined: {', '.join(sc.controllers)}")
    if len(set(controllers)) != len(controllers):
        raise _err(path, "sweep.controllers", f"lists a controller twice: {controllers!r}")
    for c in controllers:  # a law without its measured signal is refused here, not in every row
        try:
            sc.check_variant(c)
        except ContractError as e:
            raise _err(path, "sweep.controllers", f"{c!r}: {e}") from None

    if "seeds" in sw:
        if "realisations" in sw or "first_seed" in sw:
            raise _err(path, "sweep.seeds", "give either seeds or realisations / first_seed, not both")
        seeds = sw["seeds"]
        if not seeds or not all(isinstance(s, int) and not isinstance(s, bool) for s in seeds):
            raise _err(path, "sweep.seeds", f"must be a non-empty list of integers but was {seeds!r}")
        if len(set(seeds)) != len(seeds):
            raise _err(path, "sweep.seeds", f"lists a seed twice: {seeds!r}")
    else:
        n = sw.get("realisations", 1)
        if n < 1:
            raise _err(path, "sweep.realisations", f"must be >= 1 but was {n!r}")
        first = sw.get("first_seed", int(sc.raw.get("road", {}).get("seed", 1)))
        seeds = list(range(first, first + n))
    for s in (seeds[0], seeds[-1]) if "seeds" not in sw else seeds:
        try:
            load_scenario(base, fmu_dir=fmu_dir, overrides={"road": {"seed": s}})
        except ScenarioError as e:
            raise _err(path, "sweep.seeds" if "seeds" in sw else "sweep.first_seed",
                       f"seed {s!r} is rejected by the scenario: {e}") from None

    fixed = _flatten(raw.get("set", {}))
    grid = _flatten(raw.get("grid", {}), leaf=lambda v: not isinstance(v, dict) or "from" in v or "values" in v)
    rand = _flatten(raw.get("random", {}), leaf=lambda v: not isinstance(v, dict) or "dist" in v)
    seen = {}
    for table, items in (("set", fixed), ("grid", grid), ("random", rand)):
        for key in items:
            _check_key(path, f"{table}.{key}", key, controllers)
            if key in seen:
                raise _err(path, f"{table}.{key}", f"is also given in [{seen[key]}]")
            seen[key] = table
            parts = key.split(".")
            if parts[0] == "controller":
                own = [c for c in controllers if parts[1] in sc.raw.get("controllers", {}).get(c, {})]
                if own:
                    raise _err(path, f"{table}.{key}", f"[controllers.{own[0]}] of {base.name} sets {parts[1]} "
                                                       f"itself and wins; vary controllers.{own[0]}.{parts[1]}")
    for key, value in list(fixed.items()):  # each in the context of all the others
        fixed[key] = _check_value(path, f"set.{key}", key, value, base, fixed, fmu_dir)

    for key, spec in grid.items():
        where = f"grid.{key}"
        if isinstance(spec, dict):
            spec = _range(path, where, spec)
        if not isinstance(spec, list) or not spec:
            raise _err(path, where, f"must be a non-empty list of values (or a {{from, to, num}} table) "
                                    f"but was {spec!r}")
        if len(set(map(repr, spec))) != len(spec):
            raise _err(path, where, f"lists a value twice: {spec!r}")
        grid[key] = [_check_value(path, f"{where}[{i}]", key, v, base, fixed, fmu_dir) for i, v in enumerate(spec)]

    samples = sw.get("samples")
    if rand:
        if samples is None or samples < 1:
            raise _err(path, "sweep.samples", f"must be an integer >= 1 with a [random] table but was {samples!r}")
    elif samples is not None or "sampling_seed" in sw:
        raise _err(path, "sweep.samples" if samples is not None else "sweep.sampling_seed",
                   "is used only with a [random] table")
    for key, spec in rand.items():
        where = f"random.{key}"
        if not isinstance(spec, dict):
            raise _err(path, where, f"must be a table {{dist = ..., ...}} but was {spec!r}")
        dist = spec.get("dist")
        if dist not in _DISTS:
            raise _err(path, f"{where}.dist", f"must be one of {', '.join(_DISTS)} but was {dist!r}")
        for k in spec:
            if k != "dist" and k not in _DISTS[dist]:
                raise _err(path, f"{where}.{k}", f"unknown key for {dist}; allowed: {', '.join(_DISTS[dist])}")
        for k in _DISTS[dist]:
            if k not in spec:
                raise _err(path, f"{where}.{k}", f"is required for dist = {dist!r}")
        if dist == "choice":
            vals = spec["values"]
            if not isinstance(vals, list) or not vals:
                raise _err(path, f"{where}.values", f"must be a non-empty list but was {vals!r}")
            spec["values"] = [_check_value(path, f"{where}.values[{i}]", key, v, base, fixed, fmu_dir)
                              for i, v in enumerate(vals)]
        else:
            lo, hi = spec["low"], spec["high"]
            for k, v in (("low", lo), ("high", hi)):
                if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                    raise _err(path, f"{where}.{k}", f"must be a finite number but was {v!r}")
            if not lo < hi:
                raise _err(path, where, f"low must be < high but was low = {lo!r}, high = {hi!r}")
            if dist == "loguniform" and not lo > 0:
                raise _err(path, f"{where}.low", f"must be > 0 for loguniform but was {lo!r}")
            spec["low"], spec["high"] = float(lo), float(hi)
            for k in ("low", "high"):
                _check_value(path, f"{where}.{k}", key, spec[k], base, fixed, fmu_dir)

    plot = raw.get("plot", {})
    for key, value in plot.items():
        if key not in _PLOT_KEYS:
            raise _err(path, f"plot.{key}", f"unknown key; allowed: {', '.join(sorted(_PLOT_KEYS))}")
        if not isinstance(value, _PLOT_KEYS[key]):
            raise _err(path, f"plot.{key}", f"must be a {_PLOT_KEYS[key].__name__} but was {value!r}")
    params = list(grid) + [k for k in rand if k not in grid]
    if "road.class" in seen and "road.Gq" in seen:
        raise _err(path, f"{seen['road.Gq']}.road.Gq", "road.class sets road.Gq; give one of them")
    for key in ("x", "facet"):
        if key in plot and plot[key] not in params + ["controller", "seed"] + ["road.Gq"] * ("road.class" in params):
            raise _err(path, f"plot.{key}", f"{plot[key]!r} is not a varied parameter; varied: "
                                            f"{', '.join(params) or 'none'}")
    name = sw.get("name", path.stem)
    if not name or any(c in name for c in "/\\") or name.startswith("."):
        raise _err(path, "sweep.name", f"must be a plain file name but was {name!r}")
    return Sweep(path=path, name=name, description=sw.get("description", ""), scenario=base,
                 controllers=list(controllers), seeds=list(seeds), fixed=fixed, grid=grid, random=rand,
                 samples=samples or 0, sampling_seed=sw.get("sampling_seed", 0), plot=plot,
                 fmu_dir=str(Path(fmu_dir).resolve()) if fmu_dir is not None else None,
                 scenario_sha=hashlib.sha1(base.read_bytes()).hexdigest(),
                 system_sha=hashlib.sha1(Path(sc.system).read_bytes()).hexdigest()[:12], params=params)


def _range(path, where, spec):
    for k in spec:
        if k not in ("from", "to", "num", "scale", "values"):
            raise _err(path, f"{where}.{k}", "unknown key; allowed: from, to, num, scale (or values)")
    if "values" in spec:
        if len(spec) != 1:
            raise _err(path, where, "give either values or from / to / num")
        return spec["values"]
    for k in ("from", "to", "num"):
        if k not in spec:
            raise _err(path, f"{where}.{k}", "is required")
    a, b, n, scale = spec["from"], spec["to"], spec["num"], spec.get("scale", "linear")
    for k, v in (("from", a), ("to", b)):
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise _err(path, f"{where}.{k}", f"must be a finite number but was {v!r}")
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise _err(path, f"{where}.num", f"must be an integer >= 1 but was {n!r}")
    if scale not in ("linear", "log"):
        raise _err(path, f"{where}.scale", f"must be 'linear' or 'log' but was {scale!r}")
    if scale == "log" and not (a > 0 and b > 0):
        raise _err(path, where, f"from and to must be > 0 for scale = 'log' but were {a!r}, {b!r}")
    if n == 1:
        return [float(a)]
    if scale == "log":
        la, lb = math.log(a), math.log(b)
        vals = [math.exp(la + (lb - la) * i / (n - 1)) for i in range(n)]
    else:
        vals = [a + (b - a) * i / (n - 1) for i in range(n)]
    vals[0], vals[-1] = float(a), float(b)
    return vals


# ---- one run (the task function, in a worker process) ---------------------------------------------

_WORKER = {}


def _worker_cache():
    """This process's FmuCache, created on first use, closed when the process exits."""
    if "cache" not in _WORKER:
        from multiprocessing import util

        from .master import FmuCache
        cache = FmuCache()
        _WORKER.update(cache=cache, root=tempfile.mkdtemp(prefix="hers_sweep_"), ssp={})
        util.Finalize(None, _close_worker, exitpriority=10)  # pool workers leave through os._exit
        atexit.register(_close_worker)
    return _WORKER["cache"]


def _close_worker():
    """Remove this process's extracted FMUs (idempotent)."""
    import shutil
    cache = _WORKER.pop("cache", None)
    if cache is not None:
        cache.close()
        shutil.rmtree(_WORKER.pop("root"), ignore_errors=True)
        _WORKER.pop("ssp", None)
    return os.getpid()


def _pin_components(sc):
    """Point the SSP's FMUs at one extraction per process, so the FmuCache hits on every run.

    `cosim.ssp.read_ssp` extracts the archive into a new temporary folder on
    every `load_scenario`; FmuCache keys on the path, so without this each run
    would extract the FMUs again and load a new copy of each FMU library.
    """
    tmp = getattr(sc.system_obj, "_tmp", None)
    if tmp is None:
        return sc
    _worker_cache()
    ssp = Path(sc.system)
    key = (str(ssp), ssp.stat().st_mtime_ns)
    target = _WORKER["ssp"].get(key)
    if target is None:
        target = Path(tempfile.mkdtemp(dir=_WORKER["root"]))
        with zipfile.ZipFile(ssp) as z:
            z.extractall(target)
        _WORKER["ssp"][key] = target
    base = Path(tmp.name)
    for name, fmu in list(sc.components.items()):
        try:
            rel = Path(fmu).relative_to(base)
        except ValueError:
            continue  # a [system.components] swap: a real file already
        sc.components[name] = target / rel
    return sc


def _one_line(e):
    text = f"{type(e).__name__}: {e}" if not isinstance(e, ScenarioError) else str(e)
    return " ".join(text.split())


def run_task(task):
    """Run one sweep row in this process and return the row (never raises).

    `task` is one element of `Sweep.runs()`.  The same function runs in a
    process pool and on Dask workers; each process keeps one FmuCache.
    """
    from .run import run_variant
    row = {"run_id": task["run_id"], "controller": task["controller"], "seed": task["seed"]}
    row.update(task["params"])
    t0 = _time.perf_counter()
    try:
        sc = load_scenario(task["scenario"], fmu_dir=task["fmu_dir"], overrides=task["overrides"])
        with warnings.catch_warnings():  # dropped optional connections: the CLI prints that once, not per worker
            warnings.simplefilter("ignore", CouplingWarning)
            out = run_variant(_pin_components(sc), task["controller"], cache=_worker_cache(), plots=False)
        row.update(status="ok", error="")
        row.update(out.metrics)
        row["wall_s"] = out.wall_s
    except Exception as e:  # recorded in the row; the sweep goes on
        row.update(status="failed", error=_one_line(e), wall_s=_time.perf_counter() - t0)
    row.update(scenario=task["scenario"], fmu_dir=task["fmu_dir"] or "",
               overrides=json.dumps(task["overrides"], sort_keys=True), system_sha=task["system_sha"])
    return row


# ---- tables ---------------------------------------------------------------------------------------

def _have_arrow():
    try:
        import pyarrow  # noqa: F401
        import pyarrow.parquet  # noqa: F401
        return True
    except ImportError:  # pragma: no cover
        return False


def table_path(out_dir, name):
    """OUT/NAME.parquet (NAME.csv without pyarrow)."""
    return Path(out_dir) / f"{name}.{'parquet' if _have_arrow() else 'csv'}"


def _columns(rows):
    cols = []
    for r in rows:
        cols += [k for k in r if k not in cols]
    head = [c for c in ("run_id", "controller", "seed") if c in cols]
    tail = [c for c in ("scenario", "fmu_dir", "overrides", "system_sha") if c in cols]
    status = [c for c in ("status", "error") if c in cols]
    rest = [c for c in cols if c not in head + tail + status + ["wall_s"]]
    params = [c for c in rest if "." in c]
    metrics = [c for c in rest if "." not in c]
    return head + params + status + metrics + (["wall_s"] if "wall_s" in cols else []) + tail


def write_table(path, rows):
    """Write rows (dicts) to a Parquet or CSV table, atomically; return the path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    cols = _columns(rows)
    metric_cols = {c for c in cols if c not in _META and "." not in c}
    tmp = path.with_name(path.name + ".tmp")
    if path.suffix == ".parquet":
        import pyarrow as pa
        import pyarrow.parquet as pq
        arrays = []
        for c in cols:
            vals = [r.get(c) for r in rows]
            if c in metric_cols or c == "wall_s":
                vals = [float("nan") if v is None else float(v) for v in vals]
            try:
                arrays.append(pa.array(vals))
            except (pa.ArrowInvalid, pa.ArrowTypeError, TypeError):  # mixed types: keep them readable
                arrays.append(pa.array([None if v is None else str(v) for v in vals]))
        pq.write_table(pa.Table.from_arrays(arrays, names=cols), tmp)
    else:
        import csv
        with open(tmp, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(cols)
            for r in rows:
                w.writerow(["" if r.get(c) is None else repr(r[c]) if isinstance(r[c], float) else r[c]
                            for c in cols])
    os.replace(tmp, path)
    return path


def _parse_cell(s):
    if s == "":
        return None
    for conv in (int, float):
        try:
            return conv(s)
        except ValueError:
            pass
    return s


def read_table(path):
    """Rows (dicts) of a sweep table (.parquet or .csv)."""
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"sweep table {path} does not exist")
    if path.suffix == ".parquet":
        import pyarrow.parquet as pq
        try:
            return pq.read_table(path).to_pylist()
        except Exception as e:
            raise ValueError(f"{path}: not a readable Parquet table ({e})") from None
    import csv
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    text = set(_META) - {"seed", "wall_s"}
    return [{k: (v if k in text else _parse_cell(v)) for k, v in r.items()} for r in rows]


def _parts_path(table):
    return table.with_name(table.stem + ".parts.jsonl")


def _read_parts(path):
    rows = []
    if path.exists():
        for line in path.read_text().splitlines():
            try:
                rows.append(json.loads(line))
            except json.JSONDecodeError:
                pass  # a line cut by a kill
    return rows


# ---- the sweep ------------------------------------------------------------------------------------

@dataclass
class SweepResult:
    """What `run_sweep` did: the table, how many runs, and the rows."""

    table: Path
    total: int
    skipped: int
    ran: int
    failed: int
    wall_s: float
    rows: list
    interrupted: bool = False
    plot: Path = None

    @property
    def failed_in_table(self):
        return sum(1 for r in self.rows if r.get("status") != "ok")


def _executor(workers, dask, scheduler):
    """(submit_all(tasks) -> iterator of rows, close(), label)."""
    if dask or scheduler:
        import logging

        from distributed import Client, LocalCluster, as_completed
        if scheduler:
            try:
                client, cluster = Client(scheduler, timeout=20), None
            except (OSError, ValueError, TypeError) as e:  # unreachable, or not an address
                raise ValueError(f"--scheduler {scheduler}: cannot connect ({_one_line(e)})") from None
            label = f"Dask scheduler {scheduler}"
        else:  # loopback only; no dashboard, its HTTP server (health routes) on a free loopback port
            cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                                   dashboard_address=None, silence_logs=logging.ERROR,
                                   scheduler_kwargs={"dashboard": False, "dashboard_address": "127.0.0.1:0"})
            client = Client(cluster)
            label = f"Dask LocalCluster {cluster.scheduler_address}, {workers} worker{'s' * (workers != 1)}"
        state = {}

        def submit_all(tasks):
            futs = client.map(run_task, tasks, key=[f"hers-run-{t['run_id']}" for t in tasks], pure=False)
            state["futs"] = dict(zip(futs, tasks))
            for f in as_completed(futs):
                try:
                    yield f.result()
                except Exception as e:  # the worker died (KilledWorker) or the cluster went away
                    yield _failed(state["futs"][f], e)
                f.release()

        def close():
            for f in state.get("futs", {}):
                f.cancel()
            try:
                client.run(_close_worker)
            except Exception:
                pass
            client.close()
            if cluster is not None:
                cluster.close()
        return submit_all, close, label

    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed
    # spawn: the parent may hold FMU libraries with their own threads, which fork does not survive
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"),
                               initializer=_ignore_sigint)

    def submit_all(tasks):
        futs = {pool.submit(run_task, t): t for t in tasks}
        for f in as_completed(futs):
            try:
                yield f.result()
            except Exception as e:  # BrokenProcessPool: a worker crashed (e.g. a segfault in an FMU)
                yield _failed(futs[f], e)

    def close():
        pool.shutdown(wait=True, cancel_futures=True)
    return submit_all, close, f"process pool, {workers} worker{'s' * (workers != 1)}"


def _ignore_sigint():
    """Pool workers leave Ctrl-C to the parent, which stops the sweep and writes the table."""
    import signal
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _failed(task, e):
    row = {"run_id": task["run_id"], "controller": task["controller"], "seed": task["seed"]}
    row.update(task["params"])
    row.update(status="failed", error=f"worker lost: {_one_line(e)}", wall_s=float("nan"),
               scenario=task["scenario"], fmu_dir=task["fmu_dir"] or "",
               overrides=json.dumps(task["overrides"], sort_keys=True), system_sha=task["system_sha"])
    return row


def run_sweep(sweep, out_dir="results", workers=None, dask=False, scheduler=None, limit=None, progress=True,
              plot=False, log=print):
    """Run a sweep (a `Sweep` or a sweep file path), skipping the rows already done.

    Parameters
    ----------
    workers : int or None
        Worker processes (default: os.cpu_count()).  Ignored with `scheduler`.
    dask : bool
        Run on a Dask LocalCluster on 127.0.0.1 (processes, one thread each).
    scheduler : str or None
        Address of a running Dask scheduler (its workers must import `cosim`
        and see the scenario and FMU paths).
    limit : int or None
        Run at most this many of the pending runs, then stop (resume later).

    Returns
    -------
    SweepResult
        An interrupted sweep (KeyboardInterrupt) returns with ``interrupted``
        set after writing the table of the rows done so far.
    """
    if not isinstance(sweep, Sweep):
        sweep = load_sweep(sweep)
    workers = (os.cpu_count() or 1) if workers is None else workers
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ValueError(f"--workers must be an integer >= 1 but was {workers!r}")
    if limit is not None and limit < 0:
        raise ValueError(f"--limit must be >= 0 but was {limit!r}")
    t_start = _time.perf_counter()
    table = table_path(out_dir, sweep.name)
    parts = _parts_path(table)
    tasks = sweep.runs()
    order = {t["run_id"]: i for i, t in enumerate(tasks)}
    rows = {}
    other_table = table.with_suffix(".csv" if table.suffix == ".parquet" else ".parquet")
    for src in (other_table, table):
        if src.exists():
            rows.update({r["run_id"]: r for r in read_table(src)})
    rows.update({r["run_id"]: r for r in _read_parts(parts)})
    dropped = [k for k in rows if k not in order]
    rows = {k: v for k, v in rows.items() if k in order}
    pending = [t for t in tasks if rows.get(t["run_id"], {}).get("status") != "ok"]
    skipped = len(tasks) - len(pending)
    stale = sum(1 for r in rows.values() if r.get("status") == "ok" and r.get("system_sha") != sweep.system_sha)
    if limit is not None:
        pending = pending[:limit]
    n_points = len(sweep.points())
    log(f"sweep {sweep.name}: {len(tasks)} runs ({n_points} point{'s' * (n_points != 1)} x "
        f"{len(sweep.controllers)} controller{'s' * (len(sweep.controllers) != 1)} x "
        f"{len(sweep.seeds)} seed{'s' * (len(sweep.seeds) != 1)}); {skipped} already done, "
        f"{len(pending)} to run" + (f"; {len(dropped)} rows no longer in the sweep dropped" if dropped else ""))
    if stale:
        log(f"warning: {stale} of the rows done were run with another system file (system_sha differs: "
            f"the FMUs were rebuilt?); they are kept: use a new --out to run them again")

    ran = failed = 0
    interrupted = False
    if pending:
        submit_all, close, label = _executor(min(workers, len(pending)) if not scheduler else workers,
                                             dask, scheduler)
        log(f"running on {label}")
        bar = None
        if progress:
            from tqdm import tqdm
            bar = tqdm(total=len(tasks), initial=skipped, unit="run", desc=sweep.name, smoothing=0.1,
                       file=sys.stderr)
            bar.set_postfix(failed=0)
        parts.parent.mkdir(parents=True, exist_ok=True)
        try:
            with open(parts, "a") as f:
                for row in submit_all(pending):
                    f.write(json.dumps(row) + "\n")
                    f.flush()
                    os.fsync(f.fileno())
                    rows[row["run_id"]] = row
                    ran += 1
                    failed += row["status"] != "ok"
                    if bar is not None:
                        bar.update(1)
                        bar.set_postfix(failed=failed)
        except KeyboardInterrupt:
            interrupted = True
        finally:
            if bar is not None:
                bar.close()
            close()
    done = sorted(rows.values(), key=lambda r: order[r["run_id"]])
    write_table(table, done)
    if parts.exists():
        parts.unlink()
    wall = _time.perf_counter() - t_start
    res = SweepResult(table, len(tasks), skipped, ran, failed, wall, done, interrupted)
    if plot and not interrupted:
        res.plot = plot_sweep(sweep, done, table.with_suffix(".png"))
    return res


# ---- one row again --------------------------------------------------------------------------------

def find_row(rows, row, table="table"):
    """The row at index `row` (an int or a numeric string) or with run_id `row`."""
    if isinstance(row, int) or (isinstance(row, str) and row.lstrip("-").isdigit()):
        i = int(row)
        if not 0 <= i < len(rows):
            raise ValueError(f"{table}: row {i} does not exist; the table has rows 0..{len(rows) - 1}")
        return rows[i]
    for r in rows:
        if r["run_id"] == row:
            return r
    raise ValueError(f"{table}: no row with run_id {row!r}")


def rerun_row(table, row, fmu_dir=None, out_dir=None, plots=False, cache=None):
    """Run one row of a sweep table again, alone, in this process.

    Returns
    -------
    (row dict, RunOutput)
    """
    from .run import run_variant
    r = find_row(read_table(table), row, table)
    for key in ("scenario", "overrides", "controller"):
        if not r.get(key):
            raise ValueError(f"{table}: column {key!r} is missing; not a sweep table")
    fmu_dir = fmu_dir or r.get("fmu_dir") or None
    sc = load_scenario(r["scenario"], fmu_dir=fmu_dir, overrides=json.loads(r["overrides"]))
    return r, run_variant(sc, r["controller"], out_dir=out_dir, plots=plots, cache=cache)


# ---- plot -----------------------------------------------------------------------------------------

def _is_num(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def plot_sweep(sweep, rows, path, metrics=None):
    """Metric against the swept parameter, one line per controller, mean +- std over the seeds; PNG.

    The x parameter and the panel columns (`facet`) come from [plot] or are
    the first two varied parameters; rows that differ in anything else are
    pooled into the spread.  Failed rows are left out.
    """
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    ok = [r for r in rows if r.get("status") == "ok"]
    varied = [k for k in sweep.params if len({repr(r.get(k)) for r in rows}) > 1]
    x = sweep.plot.get("x") or (varied[0] if varied else "seed")
    facet = sweep.plot.get("facet") or next((k for k in varied if k != x and k in sweep.grid
                                              and len(sweep.grid[k]) <= 6), None)
    metrics = list(metrics or sweep.plot.get("metrics") or [m for m in METRICS if any(m in r for r in ok)])
    metrics = [m for m in metrics if any(_is_num(r.get(m)) for r in ok)]
    if not metrics:
        raise ValueError(f"sweep {sweep.name}: no metric to plot (no successful run?)")
    facets = [None] if facet is None else sorted({r.get(facet) for r in ok if r.get(facet) is not None},
                                                   key=_sort_key)
    xs_all = sorted({r.get(x) for r in ok if r.get(x) is not None}, key=_sort_key)
    numeric = all(_is_num(v) for v in xs_all)
    pos = {v: (v if numeric else i) for i, v in enumerate(xs_all)}
    fig, axes = plt.subplots(len(metrics), len(facets), figsize=(max(6.5, 3.2 * len(facets) + 1.5), 2.6 * len(metrics)),
                             squeeze=False, sharex=True)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    styles = [("o", "-"), ("s", "--"), ("^", "-."), ("D", ":"), ("v", "-"), ("P", "--")]
    random_x = x in sweep.random
    spread = None
    for j, fv in enumerate(facets):
        for i, m in enumerate(metrics):
            ax = axes[i, j]
            for c, ctl in enumerate(sweep.controllers):
                groups = {}
                for r in ok:
                    if r["controller"] == ctl and (facet is None or r.get(facet) == fv) and _is_num(r.get(m)) \
                            and r.get(x) is not None:
                        groups.setdefault(r[x], []).append(r[m])
                if not groups:  # the controller ignores x (controllers.OTHER.*): its level as a reference band
                    ref = [r[m] for r in ok if r["controller"] == ctl and (facet is None or r.get(facet) == fv)
                           and _is_num(r.get(m))]
                    if ref:
                        col = colors[c % len(colors)]
                        mu, sd = float(np.mean(ref)), float(np.std(ref))
                        ax.axhline(mu, color=col, lw=1.2, ls="--", label=f"{ctl} (does not use {x})")
                        ax.axhspan(mu - sd, mu + sd, color=col, alpha=0.12, lw=0)
                    continue
                keys = sorted(groups, key=_sort_key)
                px = np.array([pos[k] for k in keys], dtype=float)
                vals = [np.array(groups[k]) for k in keys]
                mean = np.array([v.mean() for v in vals])
                std = np.array([v.std() for v in vals])
                spread = max(len(v) for v in vals)
                col = colors[c % len(colors)]
                mk, ls = styles[c % len(styles)]
                if random_x:
                    ax.errorbar(px, mean, yerr=std, fmt=mk, ms=3.5, color=col, lw=0.8, label=ctl)
                else:
                    ax.plot(px, mean, marker=mk, ls=ls, ms=4, lw=1.2, color=col, label=ctl, mfc="none")
                    ax.fill_between(px, mean - std, mean + std, color=col, alpha=0.2, lw=0)
            ax.grid(alpha=0.3)
            if numeric and (x == "road.Gq" or sweep.random.get(x, {}).get("dist") == "loguniform"):
                from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter
                ax.set_xscale("log")
                ax.xaxis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0)))
                ax.xaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
                ax.xaxis.set_minor_formatter(NullFormatter())
            if j == 0:
                ax.set_ylabel(_label(m), fontsize=8)
            if i == 0 and facet is not None:
                ax.set_title(f"{facet} = {_fmt(fv)}", fontsize=9)
            if i == len(metrics) - 1:
                ax.set_xlabel(_label(x), fontsize=8)
                if not numeric:
                    ax.set_xticks(range(len(xs_all)), [_fmt(v) for v in xs_all])
    axes[0, 0].legend(fontsize=7)
    n_seeds = len(sweep.seeds)
    band = "mean and +-1 std" if not random_x else "mean +- 1 std"
    fig.suptitle(f"{sweep.name}: {band} over {n_seeds} seed{'s' * (n_seeds != 1)}"
                 + (f" (up to {spread} runs per point)" if spread and spread != n_seeds else ""), fontsize=10)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


_UNITS = {"m_s2": "m/s^2", "m": "m", "W": "W", "A": "A", "1": "1", "N": "N"}
_PARAM_LABELS = {"road.v0": "speed road.v0 [m/s]", "road.class": "ISO 8608 road class",
                 "road.Gq": "road.Gq [m^3]", "seed": "road seed"}


def _label(name):
    if name in _PARAM_LABELS:
        return _PARAM_LABELS[name]
    for suffix, unit in _UNITS.items():
        if name.endswith("_" + suffix):
            return f"{name[:-len(suffix) - 1]} [{unit}]"
    return name


def _fmt(v):
    return f"{v:g}" if isinstance(v, float) else str(v)


def _sort_key(v):
    return (0, v, "") if _is_num(v) else (1, 0, str(v))
