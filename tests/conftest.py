"""Shared pytest configuration."""


# --- recorded data (tests/datafiles.py): @pytest.mark.data tests need the whole registered set -----
def pytest_configure(config):
    config.addinivalue_line("markers", "data: needs the recorded CWRU/MFPT/IMS files (skipped without them, "
                                       "failed with THERMOBEARING_REQUIRE_DATA=1)")


def pytest_runtest_setup(item):
    if item.get_closest_marker("data") is not None:
        import datafiles

        datafiles.need_all()


# --- fuzz counts (tests/fuzzstats.py): summary table at the end of the session ---------------
def pytest_terminal_summary(terminalreporter, exitstatus, config):
    import fuzzstats

    if fuzzstats.STATS:
        terminalreporter.write_sep("=", "fuzz cases per target")
        terminalreporter.write_line(fuzzstats.table())


# --- benchmarks/bench_fuzz.py: cases under a time limit are not shrunk (a hang would repeat) -----
def _bench_profile():
    import os

    if float(os.environ.get("THERMOBEARING_FUZZ_CASE_LIMIT_S", "0") or 0) > 0:
        from hypothesis import Phase, settings

        settings.register_profile("thermobearing-bench", phases=[Phase.explicit, Phase.reuse, Phase.generate])
        settings.load_profile("thermobearing-bench")


_bench_profile()
