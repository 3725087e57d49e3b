"""The command line as the tests run it: ``hardisks(ARGS)`` runs what ``python -m engine
ARGS`` runs, ``engine.cli.main(ARGS)``, in this process (its return value is the exit
status; stdout, stderr and warnings captured as a terminal shows them), which spares each
call the 1.5 s of a new interpreter loading its kernels; ``process=True`` runs ``python -m
engine`` in a subprocess, for the cases where the process itself matters (a FIFO that a
wrong open would block on, a closed pipe, the entry point).
"""

from __future__ import annotations

import contextlib
import io
import subprocess
import sys
import warnings
from typing import NamedTuple

from engine.cli import main as cli_main


class Result(NamedTuple):
    returncode: int
    stdout: str
    stderr: str


def hardisks(*args, timeout=600, cwd=None, process=False) -> Result:
    """``hardisks ARGS``: (status, stdout, stderr), in this process or with ``process`` in a
    subprocess (``timeout`` seconds)."""
    argv = [str(a) for a in args]
    if process:
        p = subprocess.run(
            [sys.executable, "-m", "engine", *argv],
            capture_output=True,
            text=True,
            timeout=timeout,
            cwd=cwd,
        )
        return Result(p.returncode, p.stdout, p.stderr)
    out, err = io.StringIO(), io.StringIO()

    def show(message, category, filename, lineno, file=None, line=None):
        err.write(warnings.formatwarning(message, category, filename, lineno, line))

    with contextlib.ExitStack() as stack:
        if cwd is not None:
            stack.enter_context(contextlib.chdir(cwd))
        stack.enter_context(contextlib.redirect_stdout(out))
        stack.enter_context(contextlib.redirect_stderr(err))
        stack.enter_context(warnings.catch_warnings())
        warnings.simplefilter("default")  # Python's own filters, not pytest's
        warnings.showwarning = show
        try:
            code = cli_main(argv)
        except SystemExit as exc:  # argparse: --help (0) and its errors (2)
            code = exc.code if isinstance(exc.code, int) else int(exc.code is not None)
    return Result(code, out.getvalue(), err.getvalue())
