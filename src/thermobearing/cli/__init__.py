"""Command line: ``thermobearing <command> ...``.

Each command lives in its own module of this package and exposes ``register(subparsers)``, which
adds its sub-parser and sets ``func``, a callable taking the parsed arguments and returning an
exit code. Errors meant for the user (:class:`~thermobearing.errors.ThermobearingError`) become a
one-line message on stderr and exit code 2, never a traceback.
"""
from __future__ import annotations

import argparse
import importlib
import os
import re
import sys
import warnings

from thermobearing._version import __version__
from thermobearing.errors import InputError, OutputExistsError, ThermobearingError
from thermobearing.renames import RenamedWarning, resolve_aliases

COMMANDS = ("config", "simulate", "reproduce", "sweep", "dataset", "frequencies", "diagnose", "creep", "thermometry", "calibrate", "data")


class HelpFormatter(argparse.HelpFormatter):
    """argparse's formatter, except that a text starting with ``example`` (a command's
    ``EXAMPLES`` epilog) is printed as written, one command per line."""

    def _fill_text(self, text, width, indent):
        if text.startswith("example"):
            return "".join(indent + line for line in text.splitlines(keepends=True))
        return super()._fill_text(text, width, indent)


class OneLineParser(argparse.ArgumentParser):
    """argparse, with a bad command line reported like every other input error: one line on stderr
    starting with ``error:``, exit code 2 (argparse prints its usage block). Numbers such as
    ``-1e3``, ``-inf`` and ``-nan`` are read as values (to be refused by the option's own range
    check, naming the value), not as unknown options."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = re.compile(r"^-((\d+\.?\d*|\.\d+)([eE][-+]?\d+)?|inf|infinity|nan)$",
                                                   re.IGNORECASE)

    def error(self, message):
        self.exit(2, f"error: {' '.join(str(message).split())} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    """The ``thermobearing`` argument parser, with one sub-parser per command of :data:`COMMANDS`.

    Returns
    -------
    argparse.ArgumentParser
        Each sub-parser sets ``func``, the command's ``run(args) -> int``. The documentation's
        command-line reference is generated from this parser (``docs/generate.py``).
    """
    parser = OneLineParser(
        prog="thermobearing",
        description="Full-ceramic ball bearings with temperature-related fit clearance: "
                    "simulation, reproduction of Shock and Vibration 2021 6650798, diagnosis.")
    parser.add_argument("--version", action="version", version=f"thermobearing {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMANDS:
        module = importlib.import_module(f"{__name__}.{name}")
        module.register(sub)
        # Every command ends its --help with runnable examples (the module's EXAMPLES).
        sub.choices[name].formatter_class = HelpFormatter
        sub.choices[name].epilog = getattr(module, "EXAMPLES", None)
    parser.formatter_class = HelpFormatter
    parser.epilog = "examples:\n" + "".join(
        f"  {line}\n" for line in ("thermobearing reproduce", "thermobearing frequencies --bearing 6205-2RS --speed-rpm 1797",
                                    "thermobearing data fetch cwru/130.mat",
                                    "thermobearing <command> --help"))
    return parser


def check_speed_option(speed_rpm: float | None, flag: str = "--speed-rpm") -> None:
    """Refuse a shaft speed given on the command line that no recording could carry, naming the
    option (read_signal would name the file and the key instead: 'rec.csv: speed_rpm = inf')."""
    import math

    from thermobearing.io.readers import SPEED_MAX_RPM

    if speed_rpm is not None and not (math.isfinite(speed_rpm) and 0 < speed_rpm <= SPEED_MAX_RPM):
        raise InputError(f"{flag} {speed_rpm!r} is not allowed: a finite shaft speed > 0 and <= "
                         f"{SPEED_MAX_RPM:g} rpm")


def check_fs_option(fs_Hz: float | None) -> None:
    """Refuse a ``--fs-Hz`` no reader accepts, naming the option (the reader would name the file and
    the key: 'rec.csv: sampling rate fs_Hz = 0.5')."""
    from thermobearing.io.readers import FS_MAX_HZ, FS_MIN_HZ

    if fs_Hz is not None and not FS_MIN_HZ <= fs_Hz <= FS_MAX_HZ:
        raise InputError(f"--fs-Hz {fs_Hz!r} is not allowed: the sampling rate must be >= {FS_MIN_HZ:g} and "
                         f"<= {FS_MAX_HZ:g} Hz")


def channel_text(sig, chosen: bool) -> str:
    """The channel read, and why when the reader chose it (a CWRU record: the faulted bearing's
    channel, with the others in the file), as ``diagnose``, ``creep`` and ``thermometry`` print it."""
    chan = sig.channel
    source = sig.metadata.get("channel_source")
    if source and not chosen:
        also = sig.metadata.get("other_channels") or ()
        chan += f" ({source}" + (f"; also in the file: {', '.join(also)}" if also else "") + ")"
    return chan


#: Python keyword -> option ``dest`` where the API names a value differently from the command line;
#: a command adds its own with ``set_defaults(_keyword_dests=...)`` (simulate: ``operating.load_N``).
KEYWORD_DESTS = {"band_Hz": "band"}
_KEYWORD_ERROR = re.compile(r"(?P<kw>[A-Za-z_][\w.]*) = (?P<value>.+?) (?P<tail>is not allowed.*)", re.DOTALL)


def name_the_option(message: str, args, parser: argparse.ArgumentParser) -> str:
    """``message`` with a leading ``keyword = value is not allowed`` (the Python API's wording) said
    as the option the user typed: ``--slip 2.0 is not allowed``. Only where the keyword is one of
    the command's options and the value is the one given to it, so a file's key (``rec.csv:
    speed_rpm = ...``) or another quantity of the same name is left as it is."""
    m = _KEYWORD_ERROR.fullmatch(message)
    if m is None:
        return message
    kw = m["kw"]
    dest = {**KEYWORD_DESTS, **(getattr(args, "_keyword_dests", None) or {})}.get(kw, kw)
    flags = {a.dest: a.option_strings[0] for a in parser._actions
             if a.option_strings and a.help != argparse.SUPPRESS and a.dest != "help"}
    if dest not in flags or getattr(args, dest, None) is None:
        return message
    value = getattr(args, dest)
    if isinstance(value, (list, tuple)):
        said, shown = (repr(tuple(value)), repr(list(value))), " ".join(repr(v) for v in value)
    else:
        said, shown = (repr(value),), repr(value)
    if m["value"] not in said:
        return message
    return f"{flags[dest]} {shown} {m['tail']}"


def _command_parser(parser: argparse.ArgumentParser, command: str) -> argparse.ArgumentParser | None:
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return action.choices.get(command)
    return None


def _one_line_notice(message, category, filename, lineno, file=None, line=None):
    if issubclass(category, RenamedWarning):
        print(f"warning: {message}", file=sys.stderr)
    else:
        sys.stderr.write(warnings.formatwarning(message, category, filename, lineno, line))


def main(argv: list[str] | None = None) -> int:
    """Run the command line.

    Parameters
    ----------
    argv : list of str, optional
        Arguments without the program name; default ``sys.argv[1:]``.

    Returns
    -------
    int
        Exit code: 0 success, 1 the command's own failure (e.g. failed sweep points), 2 an input
        error (one-line message on stderr) or no command, 130 interrupted, 141 the reader of the
        output closed it (``| head``; nothing printed).
    """
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, --version (0) and command-line mistakes (2, one line printed)
        return int(exc.code or 0)
    if not getattr(args, "func", None):
        parser.print_help()
        print(f"error: a command is required: one of {', '.join(COMMANDS)}", file=sys.stderr)
        return 2
    try:
        with warnings.catch_warnings():
            # An old spelling (--rpm, key 'rpm' in a file): one line on stderr naming the new one.
            warnings.simplefilter("always", RenamedWarning)
            warnings.showwarning = _one_line_notice
            resolve_aliases(args)
            code = int(args.func(args) or 0)
        sys.stdout.flush()  # here, not at exit: a reader that closed the pipe is handled below
        return code
    except BrokenPipeError:
        # `thermobearing frequencies ... | head -1`: the reader has what it wanted. Quiet, with the
        # usual exit status of a program stopped by SIGPIPE; stdout goes to /dev/null so that the
        # interpreter's final flush does not complain either.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 141
    except ThermobearingError as exc:
        message = exc.cli_message() if isinstance(exc, OutputExistsError) else str(exc)
        command = _command_parser(parser, args.command)
        if command is not None:  # the API names its keywords; the user typed options
            message = name_the_option(message, args, command)
        print(f"error: {message}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
