"""Property-based fuzzing of parameters, TOML configurations and ``thermobearing simulate --config``.

Every generated case must end in exactly one of two ways:

* rejected with a :class:`~thermobearing.errors.ThermobearingError` (ParameterError, InputError,
  or DivergenceError during the run) whose message is one line and names a parameter key;
* accepted, and a tiny simulation gives finite numbers in every data variable and coordinate.

Any other exception, a multi-line message or a NaN is a failure. Cases are counted per target in
``tests/fuzzstats.py`` (table at the end of the session; ``benchmarks/bench_fuzz.py`` for more).
"""
from __future__ import annotations

import contextlib
import dataclasses
import io
import math
import re
import tempfile
from pathlib import Path

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import fuzzstats
from thermobearing.cli import main
from thermobearing.model.config import loads_toml, to_toml
from thermobearing.diagnosis.settings import Settings as DiagnosisSettings
from thermobearing.errors import DivergenceError, InputError, ThermobearingError
from thermobearing.model.params import FIELD_INDEX, SECTIONS, ParameterError, preset, with_overrides
from thermobearing.model.simulate import simulate

#: tiny runs: 0.02 s at 1 us is 20,000 RK4 steps, ~30 ms once compiled
TINY = {"numerics.duration_s": 0.02, "numerics.settle_time_s": 0.0, "numerics.output_rate_Hz": 2500.0,
        "numerics.record_rate_Hz": 50000.0}
MAX_STEPS = 60_000  # accepted configs costing more are counted but not simulated
FUZZ = settings(deadline=None, suppress_health_check=list(HealthCheck), database=None)

FIELDS = [(sec, f.name, f) for sec, cls in SECTIONS.items() for f in dataclasses.fields(cls)]
DOTTED = sorted(k for k in FIELD_INDEX if "." in k)
FLAT_ALIASES = sorted(k for k in FIELD_INDEX if "." not in k)

# Cheap in-range values for the numerics fields that set the cost of a run.
CHEAP = {
    "duration_s": st.floats(1e-4, 0.03),
    "settle_time_s": st.one_of(st.just(0.0), st.floats(0.0, 0.03)),
    "time_step_s": st.sampled_from([1e-6, 5e-7, 2e-6, 4e-6, 1e-5, 1.3e-6]),
    "record_rate_Hz": st.sampled_from([50000.0, 25000.0, 100000.0, 250000.0, 12500.0, 1e6]),
    "output_rate_Hz": st.sampled_from([2500.0, 5000.0, 12500.0, 50000.0, 1000.0, 3000.0]),
}

ODD = st.one_of(
    st.none(), st.booleans(), st.text(max_size=12), st.lists(st.integers(), max_size=3),
    st.dictionaries(st.text(max_size=3), st.integers(), max_size=2), st.binary(max_size=4),
    st.sampled_from([math.nan, math.inf, -math.inf, 1e308, -1e308, 5e-324, -5e-324, 0.0, -0.0,
                     10**30, -(10**30), 2**63, 2**64 + 1, 10**400, -1]),
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(),
)


def _number_strategy(f, section):
    md = f.metadata
    lo, hi = md["lo"], md["hi"]
    is_int = isinstance(f.default, int) and not isinstance(f.default, bool)
    parts = []
    if section == "numerics" and f.name in CHEAP:
        parts.append(CHEAP[f.name])
    if lo is not None and hi is not None:
        if is_int:
            parts.append(st.integers(int(math.ceil(lo)), int(min(hi, lo + 10**6))))
            parts.append(st.integers(int(lo), int(hi)).map(float))  # whole floats are taken as ints
        else:
            parts.append(st.floats(lo, hi, allow_nan=False))
            if lo >= 0 and hi > 0:  # log-uniform: small values matter as much as large ones
                lo_e = math.log10(max(lo, 1e-12 * hi, 5e-324))
                parts.append(st.floats(lo_e, math.log10(hi)).map(lambda e: 10.0 ** e))
        edges = [lo, hi, math.nextafter(lo, -math.inf), math.nextafter(hi, math.inf),
                 lo - abs(lo) - 1, hi + abs(hi) + 1]
        parts.append(st.sampled_from(edges))
    if md["optional"]:
        parts.append(st.none())
    return st.one_of(*parts)


def value_strategy(section: str, f) -> st.SearchStrategy:
    """Values for one field: mostly valid, often invalid (out of range, wrong type, NaN, huge)."""
    md = f.metadata
    if md["choices"] is not None:
        good = st.sampled_from(md["choices"])
        bad = st.one_of(st.text(max_size=10), st.sampled_from([c.upper() for c in md["choices"]] + [" inner", ""]))
    elif md["kind"] == "bool":
        good, bad = st.booleans(), st.sampled_from([0, 1, "true", "yes", None])
    elif md["kind"] == "str":
        good, bad = st.text(min_size=1, max_size=20).filter(str.strip), st.sampled_from(["", "   ", 3, None])
    else:
        good, bad = _number_strategy(f, section), st.nothing()
    return st.one_of(good, good, good, bad, ODD)


@st.composite
def overrides(draw, max_fields=3):
    """1..max_fields random fields (dotted or flat key) with random values, over the TINY base."""
    n = draw(st.integers(1, max_fields))
    chosen = draw(st.lists(st.sampled_from(FIELDS), min_size=n, max_size=n, unique_by=lambda x: (x[0], x[1])))
    out = {}
    for sec, name, f in chosen:
        key = f"{sec}.{name}"
        if FIELD_INDEX.get(name) == (sec, name) and draw(st.booleans()):
            key = name  # the flat alias
        out[key] = draw(value_strategy(sec, f))
    if draw(st.integers(0, 9)) == 0:  # an unknown key now and then
        out[draw(st.sampled_from(["temperature", "numerics.dt", "bearing.foo", "Temperature_K", ""]))] = 1.0
    return out


# --------------------------------------------------------------------------------------- checks
def one_line(msg: str) -> bool:
    return bool(msg.strip()) and "\n" not in msg and "\r" not in msg


def names_a_key(msg: str, keys) -> bool:
    """The message names one of ``keys`` (dotted or flat) or some parameter key of the package."""
    names = set()
    for k in keys:
        names.add(k)
        if k in FIELD_INDEX:
            sec, name = FIELD_INDEX[k]
            names.update({name, f"{sec}.{name}", sec})
    return any(n and n in msg for n in names) or any(repr(k) in msg for k in keys) or any(k in msg for k in DOTTED)


def cheap(p) -> bool:
    n = p.numerics
    return n.duration_s / n.time_step_s <= MAX_STEPS and n.duration_s * n.record_rate_Hz <= 2e5


def finite_dataset(ds) -> list[str]:
    """Names of data variables, coordinates and numeric attributes that hold NaN or inf."""
    bad = [k for k in list(ds.data_vars) + list(ds.coords) if not np.all(np.isfinite(ds[k].values))]
    # Impact times are NaN exactly when there was no impact on that race (documented: no -1 sentinel).
    races = [k[len("n_impacts_"):] for k in ds.attrs if k.startswith("n_impacts_")]  # inner, ball_on_outer, ...
    no_impact = {f"{w}_impact_{d}_s" for d in races if ds.attrs.get(f"n_impacts_{d}") == 0
                 and f"first_impact_{d}_s" in ds.attrs for w in ("first", "last")}
    for k in no_impact:
        if not math.isnan(ds.attrs[k]):
            bad.append(f"{k} (no impact, not NaN)")
    bad += [k for k, v in ds.attrs.items() if k not in no_impact
            and isinstance(v, (float, np.floating)) and not math.isfinite(float(v))]
    return bad


def simulate_checked(p, c, keys):
    """Simulate ``p``: finite everywhere, or a one-line DivergenceError/ThermobearingError."""
    try:
        ds = simulate(p, progress=False)
    except ThermobearingError as exc:
        msg = str(exc)
        assert one_line(msg), f"multi-line error from simulate: {msg!r}"
        if isinstance(exc, DivergenceError):
            assert re.search(r"t = [0-9.]+ s", msg) and "time_step_s" in msg, msg
        else:
            assert names_a_key(msg, keys), f"error names no key: {msg!r}"
        c.reject()
        return None
    bad = finite_dataset(ds)
    assert not bad, f"NaN/inf in {bad} for {keys}"
    assert ds.sizes["time"] >= 1
    return ds


def _case_overrides(ov, target):
    base = with_overrides(preset(), TINY)
    with fuzzstats.case(target) as c:
        try:
            p = with_overrides(base, ov)
        except ParameterError as exc:
            msg = str(exc)
            assert one_line(msg), f"multi-line error: {msg!r}"
            assert names_a_key(msg, ov), f"error names no key of {list(ov)}: {msg!r}"
            c.reject()
            return
        if cheap(p):
            simulate_checked(p, c, list(ov))


# ------------------------------------------------------------------------------ with_overrides
@settings(FUZZ, max_examples=fuzzstats.examples(120))
@given(ov=overrides())
def test_fuzz_with_overrides(ov):
    _case_overrides(ov, "params.with_overrides")


@settings(FUZZ, max_examples=fuzzstats.examples(1))
@given(data=st.data())
def test_fuzz_every_field_once(data):
    """Each field of each section, alone, with a drawn value (valid and invalid)."""
    for sec, name, f in FIELDS:
        v = data.draw(value_strategy(sec, f), label=f"{sec}.{name}")
        _case_overrides({f"{sec}.{name}": v}, "params.each_field")


def test_every_field_invalid_values_rejected_in_one_line():
    """Deterministic sweep: NaN, inf, a string, a list and None for every non-optional number field."""
    base = with_overrides(preset(), TINY)
    for sec, name, f in FIELDS:
        md = f.metadata
        bad = [math.nan, math.inf, -math.inf, {"a": 1}]
        bad += [[math.nan], [md["lo"] - 1.0], 1.0] if md["kind"] == "list" else [[1.0]]
        bad += ["", "  ", 3] if md["kind"] == "str" else ["x"]
        if md["choices"] is None and md["kind"] == "":  # (list fields: not None, they default to [])
            bad += [10**400, -(10**400)] + ([] if md["optional"] else [None])
        for v in bad:
            with fuzzstats.case("params.invalid_sweep") as c:
                try:
                    with_overrides(base, {f"{sec}.{name}": v})
                except ParameterError as exc:
                    assert one_line(str(exc)) and f"{sec}.{name}" in str(exc), str(exc)
                    c.reject()
                else:
                    raise AssertionError(f"{sec}.{name} = {v!r} accepted")


# ------------------------------------------------------------------------------------ TOML text
def _toml_literal(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return "nan" if math.isnan(v) else ("inf" if v > 0 else "-inf") if math.isinf(v) else repr(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'
    if v is None:
        return '""'
    return '"?"'


TOML_ODD = st.sampled_from([
    "[1, 2]", "{a = 1}", "1979-05-27T07:32:00Z", "1979-05-27", "07:32:00", "'single'", '"""multi\nline"""',
    "0x1F", "0o17", "1_000", "+inf", "-nan", "1e400", "-1e400", "9" * 40, "[]", '"\\u0000"', "[[1], ['a']]",
])


@st.composite
def toml_documents(draw):
    """TOML text: known sections and keys with random values, unknown keys and sections, junk."""
    tables: dict[str, dict[str, str]] = {"numerics": {k.split(".")[1]: _toml_literal(v) for k, v in TINY.items()}}
    for sec, name, f in draw(st.lists(st.sampled_from(FIELDS), max_size=4)):
        lit = draw(st.one_of(value_strategy(sec, f).map(_toml_literal), TOML_ODD))
        tables.setdefault(sec, {})[name] = lit
    if draw(st.integers(0, 5)) == 0:
        tables.setdefault(draw(st.sampled_from(list(SECTIONS))), {})[
            draw(st.text("abcdefgh_.\n\"' ", min_size=1, max_size=8))] = "1"
    if draw(st.integers(0, 5)) == 0:
        tables[draw(st.text("abcxyz_\n\t\"' []", min_size=1, max_size=8))] = {"k": "1"}
    head = []
    if draw(st.integers(0, 3)) == 0:
        head.append("preset = " + draw(st.one_of(st.just('"paper2021"'), TOML_ODD, st.text(max_size=6).map(_toml_literal))))
    if draw(st.integers(0, 6)) == 0:
        head.append(draw(st.sampled_from(["temperature_K = 300", "bearing = 3", "numerics = [1]", "x.y = 2"])))
    lines = head[:]
    for sec, kv in tables.items():
        lines.append("[" + _toml_literal(sec) + "]" if not re.fullmatch(r"[A-Za-z0-9_]+", sec) else f"[{sec}]")
        lines += [(k if re.fullmatch(r"[A-Za-z0-9_]+", k) else _toml_literal(k)) + " = " + v for k, v in kv.items()]
    text = "\n".join(lines) + "\n"
    mutation = draw(st.integers(0, 7))
    if mutation == 0:  # truncate
        text = text[: draw(st.integers(0, len(text)))]
    elif mutation == 1:  # insert junk
        i = draw(st.integers(0, len(text)))
        text = text[:i] + draw(st.text(max_size=5)) + text[i:]
    elif mutation == 2:  # duplicate a line (duplicate key or table)
        ls = text.splitlines()
        if ls:
            j = draw(st.integers(0, len(ls) - 1))
            ls.insert(j, ls[j])
        text = "\n".join(ls)
    return text


def _case_toml(text, target):
    with fuzzstats.case(target) as c:
        try:
            p = loads_toml(text, source="fuzz.toml")
        except InputError as exc:  # ParameterError is an InputError
            msg = str(exc)
            assert one_line(msg), f"multi-line error: {msg!r}"
            assert msg.startswith("fuzz.toml:") or names_a_key(msg, []) or "preset" in msg or \
                any(f"[{s}]" in msg for s in SECTIONS) or "unknown section" in msg or \
                "unknown parameter" in msg, msg
            c.reject()
            return None
        # a valid config round-trips through to_toml
        assert loads_toml(to_toml(p)) == p
        if cheap(p):
            simulate_checked(p, c, [])
        return p


@settings(FUZZ, max_examples=fuzzstats.examples(120))
@given(text=toml_documents())
def test_fuzz_toml_documents(text):
    _case_toml(text, "config.loads_toml")


@settings(FUZZ, max_examples=fuzzstats.examples(60))
@given(text=st.text(max_size=200))
def test_fuzz_toml_random_text(text):
    _case_toml(text, "config.loads_toml_random_text")


# --------------------------------------------------------------------------------- command line
def _run_cli(argv):
    err, out = io.StringIO(), io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
        rc = main(argv)
    return rc, err.getvalue()


@settings(FUZZ, max_examples=fuzzstats.examples(30))
@given(text=toml_documents())
def test_fuzz_cli_simulate_config(text):
    with tempfile.TemporaryDirectory() as d, fuzzstats.case("cli.simulate --config") as c:
        cfg, out = Path(d) / "run.toml", Path(d) / "run.nc"
        cfg.write_text(text, encoding="utf-8")
        try:
            p = loads_toml(text)
        except InputError:
            p = None
        if p is not None and not cheap(p):
            return  # valid but too long for a test; counted as accepted
        rc, err = _run_cli(["simulate", "--config", str(cfg), "--out", str(out), "--quiet"])
        assert rc in (0, 2), rc
        if rc == 2:
            assert one_line(err.strip()) and err.startswith("error: "), repr(err)
            assert not out.exists()
            assert not list(Path(d).glob(".*part*")), "temporary file left behind"
            c.reject()
        else:
            assert err == "", err
            import xarray as xr
            with xr.open_dataset(out, engine="h5netcdf") as ds:
                assert not finite_dataset(ds)


# ----------------------------------------------------------------------------- numerical guard
def test_step_above_stability_limit_rejected_before_the_run():
    with fuzzstats.case("guard.stability") as c:
        try:
            with_overrides(preset(), {**TINY, "time_step_s": 2e-5})
        except ParameterError as exc:
            msg = str(exc)
            assert one_line(msg) and "numerics.time_step_s" in msg and "stability" in msg, msg
            c.reject()
        else:
            raise AssertionError("an unstable step was accepted")


def test_step_above_stability_limit_cli_exit_2(tmp_path):
    rc, err = _run_cli(["simulate", "--set", "time_step_s=2e-5", "--set", "record_rate_Hz=50000",
                        "--duration-s", "0.02", "--set", "settle_time_s=0", "--out", str(tmp_path / "a.nc"),
                        "--quiet"])
    assert rc == 2 and err.startswith("error: ") and one_line(err.strip()) and "time_step_s" in err
    assert not (tmp_path / "a.nc").exists()


def test_divergence_raises_with_time_and_advice(monkeypatch):
    import thermobearing.model.params as params_mod
    monkeypatch.setattr(params_mod, "ring_step_limit_s", lambda p, q=None: math.inf)
    p = with_overrides(preset(), time_step_s=4e-5, record_rate_Hz=25000.0, duration_s=0.05, settle_time_s=0.0)
    with fuzzstats.case("guard.divergence") as c:
        try:
            simulate(p, progress=False)
        except DivergenceError as exc:
            msg = str(exc)
            assert one_line(msg), msg
            t = float(re.search(r"diverged at t = ([0-9.]+) s", msg).group(1))
            assert 0 < t <= 0.05
            assert "time_step_s" in msg
            c.reject()
        else:
            raise AssertionError("no divergence")


def test_divergence_cli_exit_2(monkeypatch, tmp_path):
    import thermobearing.model.params as params_mod
    monkeypatch.setattr(params_mod, "ring_step_limit_s", lambda p, q=None: math.inf)
    out = tmp_path / "d.nc"
    rc, err = _run_cli(["simulate", "--set", "time_step_s=4e-5", "--set", "record_rate_Hz=25000",
                        "--duration-s", "0.05", "--set", "settle_time_s=0", "--out", str(out), "--quiet"])
    assert rc == 2 and err.startswith("error: integration diverged at t = ") and one_line(err.strip()), err
    assert not out.exists()


SETTING_KEYS = [f.name for f in dataclasses.fields(DiagnosisSettings)]


@settings(FUZZ, max_examples=fuzzstats.examples(200))
@given(items=st.lists(st.one_of(
    st.tuples(st.sampled_from(SETTING_KEYS + ["nokey", ""]),
              st.one_of(st.text(max_size=8), st.floats(allow_nan=True).map(repr),
                        st.integers(-10, 1000).map(str), st.sampled_from(["true", "false", "yes", "2"])))
    .map(lambda kv: f"{kv[0]}={kv[1]}"),
    st.text(max_size=12)), max_size=4))
def test_fuzz_diagnosis_settings(items):
    """``diagnose --set`` strings: a valid Settings (every numeric field finite) or one-line InputError."""
    with fuzzstats.case("diagnosis.settings") as c:
        try:
            s = DiagnosisSettings.from_strings(items)
        except InputError as exc:
            assert one_line(str(exc)), str(exc)
            c.reject()
        else:
            assert all(math.isfinite(getattr(s, k)) for k in SETTING_KEYS if not isinstance(getattr(s, k), bool))


def test_an_edited_paper_bearing_is_not_called_paper2021():
    """A run configuration (e.g. from `thermobearing config`) keeps name = "paper2021" when its geometry
    is edited: every report would then name the paper's bearing for another geometry's frequencies.
    The name says what was changed; the unedited bearing keeps its name."""
    from thermobearing.model.params import from_dict, preset, with_overrides

    assert with_overrides(preset(), temperature_K=400.0).bearing.name == "paper2021"
    edited = from_dict({"bearing": {"name": "paper2021", "n_balls": 9, "ball_diameter_m": 0.008}})
    assert edited.bearing.name == "paper2021 (modified: n_balls, ball_diameter_m)"
    # and it stays so through further overrides and a configuration round trip
    assert with_overrides(edited, temperature_K=500.0).bearing == edited.bearing
