"""Command line: ``thermobearing <command> ...``.

Each command lives in its own module of this package and exposes ``register(subparsers)``, which
adds its sub-parser and sets ``func``, a callable taking the parsed arguments and returning an
exit code. Errors meant for the user (:class:`~thermobearing.errors.ThermobearingError`) become a
one-line message on stderr and exit code 2, never a traceback.
"""
from __future__ import annotations

import argparse
import importlib
import re
import sys

from thermobearing._version import __version__
from thermobearing.errors import OutputExistsError, ThermobearingError

COMMANDS = ("config", "simulate", "reproduce", "sweep", "frequencies", "diagnose")


class OneLineParser(argparse.ArgumentParser):
    """argparse, with a bad command line reported like every other input error: one line on stderr
    starting with ``error:``, exit code 2 (argparse prints its usage block). Numbers such as
    ``-1e3`` are read as values, not as unknown options."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")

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
        importlib.import_module(f"{__name__}.{name}").register(sub)
    return parser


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
        error (one-line message on stderr) or no command, 130 interrupted.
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
        return int(args.func(args) or 0)
    except ThermobearingError as exc:
        message = exc.cli_message() if isinstance(exc, OutputExistsError) else str(exc)
        print(f"error: {message}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
