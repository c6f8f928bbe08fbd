"""Reproduction of the paper's results (Tables 3-5, Figs 5-9): the runs, the comparison with the
published values, the report and its figures."""
