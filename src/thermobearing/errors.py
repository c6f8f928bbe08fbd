"""Exceptions that carry a one-line message meant for the user.

The command line turns every :class:`ThermobearingError` into ``error: <message>`` and exit code 2.
"""


class ThermobearingError(Exception):
    """Base class: the message is one line, names the offending value and what is allowed."""


class InputError(ThermobearingError, ValueError):
    """Bad user input: a parameter, a file, a signal, an option."""


class DivergenceError(ThermobearingError, RuntimeError):
    """The integration produced NaN/inf or left the physically possible region."""


class OutputExistsError(InputError, FileExistsError):
    """An output file is already there and ``overwrite`` was not asked for.

    The message is worded for Python (``overwrite=True``); the command line words it for itself
    (``--overwrite``) from :attr:`path`.
    """

    def __init__(self, path, state: str = "already exists", note: str = ""):
        self.path, self.state, self.note = str(path), state, note
        super().__init__(self._message("overwrite=True"))

    def _message(self, switch: str) -> str:
        return f"output {self.path!r} {self.state}: choose another name or pass {switch}{self.note}"

    def cli_message(self) -> str:
        return self._message("--overwrite")
