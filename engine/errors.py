"""The one exception type that the command line turns into a one-line message and exit status 2."""


class InputError(ValueError):
    """Bad input: overlapping disks, a disk outside the box, a bad parameter, a missing variable.

    The command line prints ``error: <message>`` on one line and exits with status 2.
    """
