"""What every command (`python -m umcvae.*`) does with a failure it expects.

A damaged or missing file, a file of another kind, a bad config or argument ends the command
with one line on stderr, `error: PATH: what is wrong and what was expected`, and exit status 2.
`--debug` anywhere on the command line shows the full traceback instead. Anything else (a bug)
keeps Python's traceback.

    @command
    def main(argv=None) -> int: ...
"""
from __future__ import annotations

import functools
import sys

from umcvae.errors import InputError

# Expected failures: our own InputError, the OS's file errors, and ValueErrors (the config and
# argument checks raise ValueError with the path or field first).
EXPECTED = (InputError, OSError, ValueError)


def describe(err: BaseException) -> str:
    """The text after `error: ` for an expected failure."""
    if isinstance(err, OSError) and err.filename is not None and err.strerror:
        return f"{err.filename}: {err.strerror}"
    return str(err) or type(err).__name__


def command(main):
    """Wraps main(argv) -> int: takes `--debug` out of argv, turns an EXPECTED exception into
    the one-line message and exit status 2 (or re-raises it under --debug)."""

    @functools.wraps(main)
    def wrapper(argv=None) -> int:
        args = list(sys.argv[1:] if argv is None else argv)
        debug = "--debug" in args
        args = [a for a in args if a != "--debug"]
        try:
            return main(args)
        except EXPECTED as err:
            if debug:
                raise
            print(f"error: {describe(err)}", file=sys.stderr)
            return 2

    return wrapper
