"""The one log idiom of every script in workflow/scripts::

    from logs import logged

    with logged(snakemake):
        ...                      # the script

Inside the block stdout and stderr (prints, warnings) go to the rule's log file
(``snakemake.log[0]``).  An exception leaves its traceback in that log before the file is
closed, then goes on to Snakemake, which reports the failed job; ``SystemExit`` leaves its
message (a non-zero status only).  stdout and stderr are restored on the way out.
"""

from __future__ import annotations

import contextlib
import sys
import traceback


@contextlib.contextmanager
def logged(snakemake):
    """Send the script's output, warnings and any traceback to the rule's log file."""
    with open(snakemake.log[0], "w") as log:
        old = sys.stdout, sys.stderr
        sys.stdout = sys.stderr = log
        try:
            yield log
        except SystemExit as e:
            if e.code not in (0, None):
                print(f"exit: {e.code}", file=log)
            raise
        except BaseException:
            traceback.print_exc(file=log)
            raise
        finally:
            log.flush()
            sys.stdout, sys.stderr = old
