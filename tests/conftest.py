"""Shared pytest configuration."""


# --- fuzz counts (tests/fuzzstats.py): summary table at the end of the session ---------------
def pytest_terminal_summary(terminalreporter, exitstatus, config):
    import fuzzstats

    if fuzzstats.STATS:
        terminalreporter.write_sep("=", "fuzz cases per target")
        terminalreporter.write_line(fuzzstats.table())
