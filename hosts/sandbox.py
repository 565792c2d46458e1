"""The process sandbox of the runs of third-party masters: a CPU-pinned thread, a private TMPDIR, and a
`Sandbox` that records and removes what a master's processes and files left behind.

    with pinned():                  # the calling thread on CPU 0, restored afterwards
        ...
    with scratch_tmpdir() as tmp:   # TMPDIR and tempfile.tempdir, removed afterwards
        ...
    with Sandbox(tmp_path) as box:  # cwd, TMPDIR, child processes, affinities; box.leftovers afterwards
        ...
"""
from __future__ import annotations

import contextlib
import glob
import os
import shutil
import signal
import tempfile
from pathlib import Path

__all__ = ["ROOT", "thread_affinities", "pinned", "scratch_tmpdir", "kill_tree", "Sandbox"]

#: The repository: where a master was seen to leave its logs/ folder.
ROOT = Path(__file__).resolve().parents[1]


def thread_affinities():
    """``{thread id: CPU list}`` of every thread of this process (from /proc/self/task)."""
    out = {}
    for f in glob.glob("/proc/self/task/*/status"):
        try:
            with open(f) as fh:
                for line in fh:
                    if line.startswith("Cpus_allowed_list"):
                        out[int(f.split("/")[4])] = line.split()[1]
        except OSError:  # the thread ended meanwhile
            pass
    return out


@contextlib.contextmanager
def pinned(cpus=(0,)):
    """Pin the calling thread to `cpus` and restore its affinity afterwards, even on error.

    Pin before Ecos steps for the first time. TBB sizes its thread pool from the affinity mask,
    so under a 1-CPU mask Ecos steps the FMUs sequentially on the calling thread and starts no
    worker. Then its pythonfmu FMUs do not fight over the GIL (docs/fmi-tools.md). Threads
    started while pinned inherit the mask, so if Ecos was first used here, no thread stays pinned.
    """
    before = os.sched_getaffinity(0)
    os.sched_setaffinity(0, set(cpus))
    try:
        yield
    finally:
        os.sched_setaffinity(0, before)


@contextlib.contextmanager
def scratch_tmpdir(prefix="hers_master_"):
    """A fresh folder used as ``TMPDIR`` (native code) and ``tempfile.tempdir`` (Python) inside the
    block, removed afterwards. Yields the folder's Path."""
    path = Path(tempfile.mkdtemp(prefix=prefix))
    old_env, old_tempdir = os.environ.get("TMPDIR"), tempfile.tempdir
    os.environ["TMPDIR"] = str(path)
    tempfile.tempdir = str(path)
    try:
        yield path
    finally:
        tempfile.tempdir = old_tempdir
        if old_env is None:
            os.environ.pop("TMPDIR", None)
        else:
            os.environ["TMPDIR"] = old_env
        shutil.rmtree(path, ignore_errors=True)


def kill_tree(pid):
    """SIGKILL process `pid` and every process below it, and wait for them."""
    try:
        import psutil
    except ImportError:  # pragma: no cover - psutil is a test dependency
        with contextlib.suppress(ProcessLookupError):
            os.killpg(pid, signal.SIGKILL)
        return
    with contextlib.suppress(psutil.NoSuchProcess):
        p = psutil.Process(pid)
        procs = p.children(recursive=True) + [p]
        for q in procs:
            with contextlib.suppress(psutil.NoSuchProcess):
                q.kill()
        psutil.wait_procs(procs, timeout=5)


class Sandbox:
    """Private working folder, ``TMPDIR`` and process bookkeeping for a test that starts a master.

    Use it as a context manager (the test modules wrap it in a pytest fixture). ``__enter__`` makes
    ``work/`` the cwd and ``tmp/`` the TMPDIR and ``tempfile.tempdir``. It records the child
    processes, the thread affinities, and the ``/tmp/ecos_*`` and ``logs/`` entries that already
    exist. ``__exit__`` runs even if the test failed. It kills the child processes started since
    (and their children), removes everything inside ``work/`` and ``tmp/`` and restores cwd, TMPDIR
    and affinity. What it had to remove goes in ``cleaned``. What was still there afterwards goes in
    ``leftovers``. A check test asserts that ``leftovers`` stays empty.
    """

    #: global places where Ecos / proxyfmu were seen to leave files
    GLOBAL_PATTERNS = ("/tmp/ecos_*", "/tmp/HersController_*", "/tmp/QuarterCar_*", "/tmp/Road_*")
    # (/tmp/<Instance>_<uuid> is proxyfmu's socket file; it ignores TMPDIR)

    def __init__(self, base):
        self.base = Path(base)
        self.work, self.tmp = self.base / "work", self.base / "tmp"
        self.cleaned, self.leftovers = [], []

    @staticmethod
    def _children():
        import psutil
        return {p.pid for p in psutil.Process().children(recursive=True)}

    @staticmethod
    def _globals():
        found = set()
        for pat in Sandbox.GLOBAL_PATTERNS:
            found.update(glob.glob(pat))
        for d in (ROOT, ROOT / "tests"):
            if (d / "logs").exists():
                found.add(str(d / "logs"))
        return found

    def __enter__(self):
        self.work.mkdir(parents=True, exist_ok=True)
        self.tmp.mkdir(parents=True, exist_ok=True)
        self._cwd = os.getcwd()
        self._env = os.environ.get("TMPDIR")
        self._tempdir = tempfile.tempdir
        self._children0 = self._children()
        self._globals0 = self._globals()
        self._affinity0 = thread_affinities()
        self._mask0 = os.sched_getaffinity(0)
        os.chdir(self.work)
        os.environ["TMPDIR"] = str(self.tmp)
        tempfile.tempdir = str(self.tmp)
        return self

    def __exit__(self, *exc):
        try:
            for pid in self._children() - self._children0:
                self.cleaned.append(f"process {pid}")
                kill_tree(pid)
            still = self._children() - self._children0
            self.leftovers += [f"process {pid} survived SIGKILL" for pid in still]
            for d in (self.work, self.tmp):
                for p in sorted(d.iterdir()):
                    self.cleaned.append(str(p.relative_to(self.base)))
                    shutil.rmtree(p, ignore_errors=True) if p.is_dir() else p.unlink()
                self.leftovers += [str(p) for p in d.iterdir()]
            new = self._globals() - self._globals0
            self.leftovers += sorted(new)
            if os.sched_getaffinity(0) != self._mask0:
                self.leftovers.append(f"affinity {os.sched_getaffinity(0)} instead of {self._mask0}")
        finally:
            os.chdir(self._cwd)
            tempfile.tempdir = self._tempdir
            if self._env is None:
                os.environ.pop("TMPDIR", None)
            else:
                os.environ["TMPDIR"] = self._env
            os.sched_setaffinity(0, self._mask0)
        return False

