"""Atomic file output, and the check that an output path can be written.

Every file the project writes goes through :func:`atomic_path`: the data is written to a
temporary file in the destination folder and moved into place with ``os.replace`` only when
the writer returned without error, so an interrupted job never leaves a partial file under
the final name.

The temporary file is ``.<name>.<pid>-<random>.partial``: hidden, and with no extension a
reader of results would take for one (``*.nc`` does not match it).  It is removed on any
exception and on SIGINT, SIGTERM and SIGHUP (turned into :class:`Interrupted` while a write
is under way).  A SIGKILL cannot be caught: the next write to the same path removes the
temporary files of writers that are no longer running.

``tempfile.mkstemp`` creates files with mode 0600; the mode is reset to what the user's
umask gives a normal file.
"""

from __future__ import annotations

import contextlib
import os
import signal
import tempfile
import threading
from pathlib import Path

from .errors import InputError

#: signals that interrupt a write cleanly (SIGINT already raises KeyboardInterrupt)
_SIGNALS = tuple(getattr(signal, s) for s in ("SIGTERM", "SIGHUP") if hasattr(signal, s))
PARTIAL = ".partial"


class Interrupted(KeyboardInterrupt):
    """A catchable signal arrived; ``signum`` says which.  The command line exits 128 + signum."""

    def __init__(self, signum: int):
        super().__init__(f"signal {signum}")
        self.signum = signum


def _raise_interrupted(signum, frame):
    raise Interrupted(signum)


@contextlib.contextmanager
def catch_signals():
    """Turn SIGTERM and SIGHUP into :class:`Interrupted` inside the block (main thread only;
    handlers that someone else installed are left alone)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {}
    for s in _SIGNALS:
        if signal.getsignal(s) in (signal.SIG_DFL, None):
            previous[s] = signal.signal(s, _raise_interrupted)
    try:
        yield
    finally:
        for s, h in previous.items():
            signal.signal(s, h)


def _umask_mode() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def remove_stale(path: Path) -> list[Path]:
    """Remove the temporary files that dead writers left for ``path``; return them."""
    gone = []
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        return gone
    for p in folder.glob(f".{path.name}.*{PARTIAL}"):
        pid = p.name[len(path.name) + 2 :].split("-", 1)[0]
        if pid.isdigit() and not _alive(int(pid)):
            with contextlib.suppress(FileNotFoundError):
                p.unlink()
                gone.append(p)
    return gone


def _temporary(p: Path, folder: Path) -> str:
    """A new empty temporary file for ``p`` in ``folder`` (closed); a folder that refuses it
    (permissions, ACLs, a read-only mount, a full disk) is an :class:`InputError`."""
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.{os.getpid()}-", suffix=PARTIAL, dir=folder)
    except OSError as exc:
        raise InputError(f"cannot write {p}: {exc.strerror}") from None
    os.close(fd)
    return tmp


def check_writable(path, probe: bool = True) -> Path:
    """Raise :class:`InputError` unless ``path`` names a file that can be written.

    Called before any long work, so that a bad ``--out`` costs nothing: the path must be
    non-empty, not a folder, and its folder (or the nearest existing parent, where the
    missing folders would be made) must be a writable folder.  With ``probe`` an existing
    folder is tried with the temporary file the write will make.
    """
    if path is None or str(path).strip() == "":
        raise InputError("the output path is empty")
    p = Path(path)
    if p.is_dir():
        raise InputError(f"output path {p} is a folder, not a file")
    folder = p.parent if str(p.parent) else Path(".")
    parent = folder
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir():
        raise InputError(f"cannot write {p}: {parent} is not a folder")
    if parent != folder:
        if not os.access(parent, os.W_OK | os.X_OK):
            raise InputError(f"cannot write {p}: folder {parent} is not writable")
    elif probe:
        os.unlink(_temporary(p, folder))
    return p


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike):
    """Yield a temporary path next to ``path``; on success move it onto ``path``.

    On any exception or caught signal the temporary file is removed and ``path`` is left
    untouched.  Writers must not rely on the temporary file's extension (pass the format to
    the writer explicitly).
    """
    path = check_writable(path, probe=False)  # the temporary file below is the probe
    folder = path.parent if str(path.parent) else Path(".")
    folder.mkdir(parents=True, exist_ok=True)
    remove_stale(path)
    with catch_signals():
        tmp = _temporary(path, folder)
        try:
            yield Path(tmp)
            os.chmod(tmp, _umask_mode())
            os.replace(tmp, path)
        except BaseException:
            with contextlib.suppress(FileNotFoundError):
                os.unlink(tmp)
            raise


def write_text(path, text: str) -> None:
    """Write a text file atomically."""
    with atomic_path(path) as tmp:
        tmp.write_text(text)


def to_netcdf(ds, path) -> None:
    """Write an xarray Dataset atomically (netCDF4 engine)."""
    with atomic_path(path) as tmp:
        ds.to_netcdf(tmp, engine="netcdf4", format="NETCDF4")
