"""Issue 33 (8): a damaged cache file (grid-*.npz, gain-*.npz: truncated, one bit flipped) ended
in a zipfile.BadZipFile traceback naming no file and was never rebuilt. Read through
:func:`turboshaft.fileio.load_cache`, it is verified, removed with a one-line note, and rebuilt."""

import numpy as np
import pytest

from turboshaft.fileio import load_cache


@pytest.fixture
def cache(tmp_path):
    path = tmp_path / "grid-0123.npz"
    np.savez(path, health=np.arange(12.0).reshape(4, 3), Ng=np.linspace(80, 100, 4))
    return path


def _damaged(path, how):
    data = bytearray(path.read_bytes())
    if how == "truncated":
        data = data[: len(data) // 2]
    elif how == "bit-flipped":
        data[len(data) // 3] ^= 0x10          # inside the first member's data: its CRC fails
    path.write_bytes(bytes(data))


def test_a_sound_cache_file_is_read(cache):
    got = load_cache(cache, ("health", "Ng"))
    assert got["health"].shape == (4, 3) and got["Ng"][-1] == 100.0


@pytest.mark.parametrize("how", ["truncated", "bit-flipped"])
def test_a_damaged_cache_file_is_removed_with_a_note(cache, how):
    _damaged(cache, how)
    notes = []
    assert load_cache(cache, ("health", "Ng"), log=notes.append) is None
    assert not cache.exists() and len(notes) == 1
    assert str(cache) in notes[0] and "rebuilding it" in notes[0]


def test_a_cache_file_missing_a_member_or_holding_nan_is_rebuilt(cache, tmp_path):
    notes = []
    assert load_cache(cache, ("health", "Ng", "T44"), log=notes.append) is None and "T44" in notes[0]
    bad = tmp_path / "gain-nan.npz"
    np.savez(bad, X=np.array([1.0, np.nan]))
    assert load_cache(bad, ("X",), log=notes.append) is None and "non-finite" in notes[1]
    assert load_cache(tmp_path / "missing.npz", ("X",), log=notes.append) is None and len(notes) == 2
