"""The committed fuzz corpora decode to the call sequences they decoded to when they were recorded.

tests/data/fuzz_corpus_calls.json holds, per target and corpus file, the sha256 of the FMI calls the
harness made for it (fuzz/corpus_calls.py: every call with its arguments, its status and the oracle's
state).  It was recorded with the engines as they were before they shared one host: a change of the byte
decoder, of the sequences or of the oracle's state machine changes a fingerprint.
"""
from __future__ import annotations

import json

import pytest

from fuzz import build as fb
from fuzz import corpus_calls as cc
from tests.support.sanitizers import require_clang

require_clang()
TARGETS = (*fb.FUZZ_TARGETS, *fb.FUZZ_TARGETS3)
REFERENCE = json.loads(cc.REFERENCE.read_text(encoding="ascii"))


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    out = tmp_path_factory.mktemp("corpus_calls")
    for version in (2, 3):
        fb.build_tools(out, fmi_version=version)
    for name in TARGETS:
        fb.build_target(name, out)
    return out


def test_every_corpus_file_has_a_reference():
    """A corpus file added without its fingerprint (or a fingerprint left for a removed file) is caught."""
    assert set(REFERENCE) == set(TARGETS)
    for target in TARGETS:
        assert set(REFERENCE[target]) == {p.name for p in (fb.CORPUS / target).iterdir()}, target
        # distinct inputs decode to distinct calls: the fingerprints depend on what was called
        assert len(set(REFERENCE[target].values())) > len(REFERENCE[target]) // 2, target


@pytest.mark.parametrize("target", TARGETS)
def test_corpus_decodes_to_the_recorded_calls(built, target):
    got = cc.fingerprints(built, (target,))[target]
    changed = sorted(name for name, digest in REFERENCE[target].items() if got.get(name) != digest)
    assert not changed, f"{target}: these inputs now decode to other calls: {changed}"
