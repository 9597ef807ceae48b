"""The one error type for input that is not what a command expected (a damaged file, a file of
another kind, a bad value): its message reads `PATH: what is wrong, what was expected`.

It survives pickling (multiprocessing sends a worker's exception back to the parent by pickle;
an exception whose constructor takes other arguments than its message cannot be rebuilt there).
"""
from __future__ import annotations


class InputError(ValueError):
    """`path: message`; `path` and `message` are kept as attributes."""

    def __init__(self, path, message: str):
        super().__init__(f"{path}: {message}")
        self.path, self.message = str(path), message

    def __reduce__(self):
        return type(self), (self.path, self.message)


def first_line(err: BaseException | str, limit: int = 160) -> str:
    """The first line of an exception's message (libraries' messages run to paragraphs)."""
    text = str(err).strip()
    return (text.splitlines() or [type(err).__name__ if isinstance(err, BaseException) else ""])[0][:limit]
