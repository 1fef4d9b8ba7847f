"""Writing outputs without ever destroying an input or leaving half a file under the final name.

:func:`atomic_output` opens ``NAME`` as a hidden temporary file beside it and renames it to
``NAME`` only when the block completes; on an error (a full disk, a read-only folder) the
temporary file is removed and :class:`OutputError` says why, and an existing ``NAME`` is left
as it was. An output that is one of the inputs (the same file by inode, whatever the path) is
refused before anything is opened.
"""

from __future__ import annotations

import os
from contextlib import contextmanager
from pathlib import Path

from turboshaft.errors import TurboshaftError


class OutputError(TurboshaftError, OSError):
    """An output that cannot be written, or that would overwrite an input."""


def cache_dir() -> Path:
    """The project's cache folder (created): ``$TURBOSHAFT_CACHE``, else ``~/.cache/turboshaft`` —
    the training grid, trained baselines, node logs of a launch run outside the project."""
    d = Path(os.environ.get("TURBOSHAFT_CACHE", Path.home() / ".cache" / "turboshaft"))
    d.mkdir(parents=True, exist_ok=True)
    return d


def regular_file(path, what: str = "a file") -> Path:
    """``path`` if it is (or links to) a regular file; a ValueError saying what it is instead
    (missing, a folder, a FIFO or a device: reading one blocks or never ends)."""
    import stat

    path = Path(path)
    try:
        mode = path.stat().st_mode
    except FileNotFoundError:
        raise ValueError(f"no such file (wanted {what})") from None
    except OSError as exc:
        raise ValueError(f"cannot look at it: {exc.strerror or exc}") from None
    if not stat.S_ISREG(mode):
        kind = ("a folder" if stat.S_ISDIR(mode) else "a FIFO" if stat.S_ISFIFO(mode)
                else "a device" if stat.S_ISCHR(mode) or stat.S_ISBLK(mode) else "a socket" if stat.S_ISSOCK(mode)
                else "not a regular file")
        raise ValueError(f"it is {kind}, not {what}")
    return path


def read_text_file(path, limit: int, what: str = "a file") -> str:
    """A regular file's UTF-8 text (a byte-order mark dropped), at most ``limit`` bytes, read
    without trusting its size (a ValueError beyond it, or for what :func:`regular_file` refuses)."""
    with open(regular_file(path, what), "rb") as f:
        data = f.read(limit + 1)
    if len(data) > limit:
        raise ValueError(f"more than {limit:,} bytes: more than {what} holds")
    return data.decode("utf-8-sig")


def to_stderr(message: str) -> None:
    """A one-line note on stderr (where a caller gave no log)."""
    import sys

    print(message, file=sys.stderr, flush=True)


def load_cache(path, names, log=None) -> dict | None:
    """The arrays ``names`` of a cache file (``np.savez``), or None where it is missing or
    damaged — truncated, a bit flipped (the zip's CRC), a member missing or not finite — so that
    the caller rebuilds it; a damaged file is removed, with a one-line note to ``log``."""
    import zipfile
    import zlib

    import numpy as np

    path = Path(path)
    if not path.is_file():
        return None
    try:
        with np.load(path, allow_pickle=False) as z:
            out = {n: z[n] for n in names}
        bad = [n for n, a in out.items() if a.dtype.kind == "f" and not np.isfinite(a).all()]
        if bad:
            raise ValueError(f"{bad[0]} holds non-finite values")
        return out
    except (zipfile.BadZipFile, zlib.error, EOFError, OSError, KeyError, ValueError) as exc:
        if log is not None:
            log(f"cache file {path} is damaged ({type(exc).__name__}: {exc}): rebuilding it")
        path.unlink(missing_ok=True)
        return None


def same_file(a, b) -> bool:
    try:
        return os.path.samefile(a, b)
    except OSError:
        return Path(a).resolve() == Path(b).resolve()


def check_paths(outputs: dict, inputs: dict | None = None) -> None:
    """Refuse a command whose outputs (``{"--out": path, ...}``, None entries ignored) name one
    of its inputs or each other — by inode where the file exists, else by resolved path — with
    an OutputError naming both flags, before anything runs."""
    outs = [(k, v) for k, v in outputs.items() if v is not None]
    ins = [(k, v) for k, v in (inputs or {}).items() if v is not None and Path(str(v)).exists()]
    for i, (name, path) in enumerate(outs):
        for other, src in ins:
            if same_file(src, path):
                raise OutputError(f"{name} {path} is the input {other}: refusing to overwrite what is being read")
        for other, dst in outs[i + 1:]:
            if same_file(dst, path):
                raise OutputError(f"{name} and {other} are the same file ({path}): each output needs its own")


def partial_name(path) -> Path:
    """Where :func:`atomic_output` keeps what was written before a failed write: ``NAME.partial.EXT``."""
    path = Path(path)
    return path.with_name(f"{path.stem}.partial{path.suffix}")


def _close_quietly(f) -> None:
    try:
        f.close()          # on a full disk the close's own flush fails again
    except OSError:
        pass


@contextmanager
def atomic_output(path, mode: str = "w", inputs=(), keep_partial: bool = False, **open_kwargs):
    """Context manager yielding an open file that becomes ``path`` when the block ends.

    ``keep_partial``: when writing fails (a full disk), what reached the disk is kept as
    :func:`partial_name` (``NAME.partial.EXT``, its last record maybe cut) and the OutputError
    names it — for outputs streamed as they are computed, where that is every frame computed
    until then; otherwise the temporary file is removed. ``path`` is never half-written."""
    path = Path(path)
    for src in inputs:
        if src is not None and same_file(src, path):
            raise OutputError(f"the output {path} is the input {src}: refusing to overwrite what is being read")
    if path.is_dir():
        raise OutputError(f"the output {path} is a folder; give a file name")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(f".{path.name}.partial-{os.getpid()}")
        f = open(tmp, mode, **open_kwargs)
    except OSError as exc:
        raise OutputError(f"cannot write {path}: {exc.strerror or exc}") from None
    try:
        yield f
        f.close()
        os.replace(tmp, path)
    except OSError as exc:
        _close_quietly(f)
        kept = None
        if keep_partial and tmp.exists() and tmp.stat().st_size > 0:
            kept = partial_name(path)
            os.replace(tmp, kept)          # a rename needs no space
        tmp.unlink(missing_ok=True)
        where = (f"what was written before it ({kept.stat().st_size:,} bytes, the last line maybe cut) is in {kept}"
                 if kept else "nothing was written there")
        raise OutputError(f"writing {path} failed: {exc.strerror or exc}; {where}") from None
    except BaseException:
        _close_quietly(f)
        tmp.unlink(missing_ok=True)
        raise
