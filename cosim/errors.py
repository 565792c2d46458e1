"""The one exception family for user errors in cosim, and the one way an input file's problems are collected.

Every error a user can cause — a bad scenario or sweep file, a bad option, a
missing file, a system that breaks the FMU contract — is a `CosimInputError`
(a ValueError).  Its message names the file or option, the key, the value and
what is allowed, on one line.  The CLI catches this family alone and exits 2;
anything else is a bug and shows its traceback.  A failed FMU call during a
run is `cosim.fmu.CosimError` (a RuntimeError), which carries the partial result.

Scenario and sweep files are checked through `Problems`: every problem of a
file is reported at once, in one error whose message is
``FILE: KEY: WHAT; KEY: WHAT; ...`` (one line) and whose ``problems`` hold the
(key, message) pairs.
"""

__all__ = ["CosimInputError", "MissingFileError", "ScenarioError", "SweepError", "Problems"]


class CosimInputError(ValueError):
    """A user error: the message says what was given and what is allowed."""


class MissingFileError(CosimInputError, FileNotFoundError):
    """A file that a scenario, a sweep or an option names does not exist.

    Raised by `Problems` it also has ``problems`` and ``path``, like `ScenarioError`.
    """


class ScenarioError(CosimInputError):
    """A scenario file is invalid.

    The message names the file and every key at fault with what is allowed,
    joined by "; " (one line).  ``problems`` holds the (key, message) pairs and
    ``path`` the file.
    """

    def __init__(self, message, problems=(), path=None):
        super().__init__(message)
        self.problems, self.path = list(problems), path

    @classmethod
    def of(cls, path, problems):
        """The error of file `path` with its (key, message) `problems`, in one line."""
        return cls(_message(path, problems), problems, path)


class SweepError(ScenarioError):
    """A sweep file is invalid; the message names the file and every key at fault, as for a scenario."""


def _message(path, problems):
    return f"{path}: " + "; ".join(f"{k}: {m}" for k, m in problems)


class Problems:
    """The problems found in one input file, as (key, message) pairs, raised together.

    Parameters
    ----------
    path : Path
        The file; every message starts with it.
    error : type
        `ScenarioError` or a subclass (`SweepError`): what `raise_if_any` raises.

    A check adds its problem and goes on with what is left, so that one run of
    the checks reports everything; a check that cannot go on without what an
    earlier one refused calls `raise_if_any` there.
    """

    def __init__(self, path, error=ScenarioError):
        self.path, self.error, self.items = path, error, []
        self._missing = 0  # how many of the items are missing files

    def __len__(self):
        return len(self.items)

    def add(self, key, msg):
        """Record that `key` is at fault: `msg` says what it was and what is allowed."""
        self.items.append((key, msg))

    def missing(self, key, msg):
        """Record a missing file that `key` names: alone it raises as a `MissingFileError`."""
        self.add(key, msg)
        self._missing += 1

    def check(self, fn, *args):
        """Call fn; the `error` it raises becomes problems here.  Returns (ok, value)."""
        try:
            return True, fn(*args)
        except self.error as e:
            self.items += e.problems or [("", str(e))]
            return False, None

    def raise_if_any(self):
        """Raise every problem at once, if there is one.

        Raises
        ------
        MissingFileError
            Every problem is a missing file (also a FileNotFoundError).
        ScenarioError or SweepError
            Otherwise (``problems``: every (key, message) pair, in the order found).
        """
        if not self.items:
            return
        if self._missing == len(self.items):
            e = MissingFileError(_message(self.path, self.items))
            e.problems, e.path = list(self.items), self.path
            raise e
        raise self.error.of(self.path, self.items)
