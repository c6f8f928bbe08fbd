"""Exceptions that carry a one-line message meant for the user.

The command line turns every :class:`ThermobearingError` into ``error: <message>`` and exit code 2.
"""


class ThermobearingError(Exception):
    """Base class: the message is one line, names the offending value and what is allowed."""


class InputError(ThermobearingError, ValueError):
    """Bad user input: a parameter, a file, a signal, an option."""


class DivergenceError(ThermobearingError, RuntimeError):
    """The integration produced NaN/inf or left the physically possible region."""
