"""Fixtures the system tests share: a clean sandbox per test and one FMU cache per module."""
import pytest


@pytest.fixture
def sandbox(tmp_path):
    """A hosts.Sandbox in tmp_path (pinned CPU, own TMPDIR) that must leave nothing behind."""
    import hosts

    with hosts.Sandbox(tmp_path) as box:
        yield box
    assert not box.leftovers, box.leftovers


@pytest.fixture(scope="module")
def cache():
    """One extraction per FMU for all cosim runs of a module."""
    from cosim.master import FmuCache

    c = FmuCache()
    yield c
    c.close()
