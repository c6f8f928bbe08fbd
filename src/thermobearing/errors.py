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


class MissingDependencyError(ThermobearingError, ImportError):
    """An optional feature whose packages are not installed; the message says what to install."""


def require(module: str, extra: str, feature: str):
    """Import ``module`` for ``feature``, or raise :class:`MissingDependencyError` naming the extra.

    >>> require("math", "none", "arithmetic").sqrt(4.0)
    2.0
    """
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError:
        raise MissingDependencyError(f"{feature} needs the optional package {module!r}, which is not installed: "
                                     f"pip install 'thermobearing[{extra}]'") from None


def did_you_mean(word, options) -> str:
    """``"; did you mean 'x'?"`` for the option closest to a misspelt ``word``, or ``""``.

    >>> did_you_mean("bearing.nballs", ["bearing.n_balls", "bearing.name"])
    "; did you mean 'bearing.n_balls'?"
    """
    import difflib

    if not isinstance(word, str):
        return ""
    options = [str(o) for o in options]
    close = difflib.get_close_matches(word, options, n=1, cutoff=0.6) or difflib.get_close_matches(
        word.lower(), [o.lower() for o in options], n=1, cutoff=0.6)
    if not close:
        return ""
    best = next((o for o in options if o.lower() == close[0].lower()), close[0])
    return f"; did you mean {best!r}?"
