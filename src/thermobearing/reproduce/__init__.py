"""Reproduction of the paper's results (Tables 3-5, Figs 5-9): the runs, the comparison with the
published values, the report and its figures.

``from thermobearing.reproduce import reproduce`` gives :func:`thermobearing.reproduce.run.reproduce`
(loaded on first use, as the names of ``thermobearing`` itself).
"""


def __getattr__(name: str):
    if name in ("reproduce", "Reproduction"):
        from thermobearing.reproduce import run

        return getattr(run, name)
    raise AttributeError(f"module 'thermobearing.reproduce' has no attribute {name!r}")
