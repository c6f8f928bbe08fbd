"""Invariance campaign of the diagnosis: verdicts under transforms that carry no bearing information.

Usage: ``python benchmarks/bench_invariance.py [--data DIR] [--only NAME ...] [--transforms T ...]
[--set KEY=VALUE ...]``. Every record of ../shared/data (read and labelled as in
``benchmarks/bench_diagnose.py``: bearing, channel and speed per data set) is diagnosed as read and
after each transform below; one row per (record, transform): the verdict/level(suspect) before and
after and what changed. ``--only`` keeps the records whose ``dataset/file`` contains one of the words
(e.g. ``--only 130 fan_end/27``).

Transforms (the samples, the sampling rate and the speed given):

* ``x9.81``, ``x1e-3``, ``x1e3``, ``neg``: amplitude scaling (g -> m/s^2, a unit prefix) and sign flip;
* ``dc``: + 0.5 x RMS; ``drift``: + a linear trend from -RMS to +RMS over the record;
* ``first5s``, ``last5s``, ``first2s``: the first or last 5 s (records of 7.5 s or more), the first
  2 s (records of 4 s or more). Shorter records may lose evidence: a fault may become ``not
  diagnosable`` (weaker), never another family, and ``healthy`` for a faulted record is the worst;
* ``rpm+0.5%``, ``rpm-0.5%``, ``rpm+1%``, ``rpm-1%``: the speed given off the file's value (within
  ``speed_uncertainty``, 1 %, which the search windows include); ``rpm+2%``, ``rpm-2%``,
  ``rpm+3%``, ``rpm-3%``: a nameplate speed, beyond it, which the record's own shaft series
  corrects where it has one (``measure_speed``; docs/diagnosis.rst §3, "Shaft speed");
* ``wav``, ``csv``, ``nc``: the samples written as 32-bit PCM WAV (``--sensitivity`` = full scale / 2^31),
  one-column CSV (``%.9g``) and NetCDF (one variable ``acceleration`` on a ``time`` coordinate in s),
  read by the command line (``thermobearing diagnose FILE --bearing --speed-rpm --fs-Hz --json``,
  in-process) as a blind user would: same verdict as the .mat expected, exit code 0;
* ``q16``: quantized to 16 bits over the record's peak; ``clip``: the 8 largest magnitudes clipped
  at the 9th; ``nan``: 5 samples set to NaN: the API and the command line (CSV, NetCDF, float WAV)
  must refuse with one line, exit code 2, no traceback.

Change classes: ``same``; ``level`` (same verdict, another level or suspect); ``weaker`` (fault ->
not diagnosable with no suspect or the same one, or a suspect lost); ``stronger`` (the reverse, to
the record's label); the findings: ``FAMILY`` (one named fault family to another), ``WRONG`` (a
fault other than the label newly named), ``SUSPECT`` (a named fault -> not diagnosable with another
family as suspect), ``HEALTHY`` (a faulted record called healthy), ``ERROR`` (exception, wrong exit
code, traceback).
"""
from __future__ import annotations

import argparse
import contextlib
import io
import json
import sys
import tempfile
import time
import traceback
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_diagnose import DATA, SETUP, records  # noqa: E402

from thermobearing.cli import main as cli_main  # noqa: E402
from thermobearing.diagnosis.settings import Settings  # noqa: E402
from thermobearing.diagnosis.verdict import diagnose  # noqa: E402
from thermobearing.errors import InputError  # noqa: E402
from thermobearing.io.readers import read_signal  # noqa: E402
from thermobearing.model.catalogue import get_bearing  # noqa: E402

FAULTS = ("inner", "outer", "ball")


def _rms(x):
    return float(np.sqrt(np.mean((x - x.mean()) ** 2)))


def _cut(x, fs, t0, t1):
    return x[int(round(t0 * fs)):int(round(t1 * fs))]


def _quantize16(x):
    peak = float(np.max(np.abs(x)))
    step = peak / 32767.0
    return np.round(x / step) * step


def _clip(x, n=8):
    level = np.sort(np.abs(x))[-(n + 1)]
    return np.clip(x, -level, level)


#: name -> (x, fs, rpm) -> (x, rpm) or None (not applicable to this record)
ARRAY_TRANSFORMS = {
    "x9.81": lambda x, fs, r: (9.81 * x, r),
    "x1e-3": lambda x, fs, r: (1e-3 * x, r),
    "x1e3": lambda x, fs, r: (1e3 * x, r),
    "neg": lambda x, fs, r: (-x, r),
    "dc": lambda x, fs, r: (x + 0.5 * _rms(x), r),
    "drift": lambda x, fs, r: (x + _rms(x) * np.linspace(-1.0, 1.0, x.size), r),
    "first5s": lambda x, fs, r: (_cut(x, fs, 0, 5), r) if x.size / fs >= 7.5 else None,
    "last5s": lambda x, fs, r: (x[-int(round(5 * fs)):], r) if x.size / fs >= 7.5 else None,
    "first2s": lambda x, fs, r: (_cut(x, fs, 0, 2), r) if x.size / fs >= 4.0 else None,
    "rpm+0.5%": lambda x, fs, r: (x, r * 1.005),
    "rpm-0.5%": lambda x, fs, r: (x, r * 0.995),
    "rpm+1%": lambda x, fs, r: (x, r * 1.01),
    "rpm-1%": lambda x, fs, r: (x, r * 0.99),
    "rpm+2%": lambda x, fs, r: (x, r * 1.02),
    "rpm-2%": lambda x, fs, r: (x, r * 0.98),
    "rpm+3%": lambda x, fs, r: (x, r * 1.03),
    "rpm-3%": lambda x, fs, r: (x, r * 0.97),
    "q16": lambda x, fs, r: (_quantize16(x), r),
    "clip": lambda x, fs, r: (_clip(x), r),
}
FILE_TRANSFORMS = ("wav", "csv", "nc")
ALL = tuple(ARRAY_TRANSFORMS) + FILE_TRANSFORMS + ("nan",)
FINDINGS = ("FAMILY", "WRONG", "SUSPECT", "HEALTHY", "ERROR")


def cell(verdict, level, suspect):
    return f"{verdict}/{level}" + (f"({suspect})" if suspect else "")


def change(before, after, label):
    """Change class of ``after`` against ``before`` (tuples verdict, level, suspect); see the module docstring."""
    if after[0] == "ERROR":
        return "ERROR"
    if before == after:
        return "same"
    (v0, _l0, s0), (v1, _l1, s1) = before, after
    if v1 == "healthy" and label in FAULTS:
        return "HEALTHY"
    if v0 in FAULTS and v1 in FAULTS:
        return "FAMILY"  # v0 != v1
    if v1 in FAULTS and label in FAULTS and v1 != label:
        return "WRONG"
    if v0 in FAULTS and s1 and s1 != v0:
        return "SUSPECT"
    if v0 == v1:
        return "level"
    rank = {"healthy": 0, "not diagnosable": 1}
    r0 = 3 if v0 in FAULTS else rank[v0] + (1 if s0 else 0)
    r1 = 3 if v1 in FAULTS else rank[v1] + (1 if s1 else 0)
    return "weaker" if r1 < r0 else "stronger"


def _cli(argv):
    """Exit code, stdout, stderr of ``thermobearing ARGV`` run in this process."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = cli_main(argv)
        except BaseException:  # noqa: BLE001 - a traceback is a finding, recorded as such
            traceback.print_exc(file=err)
            code = "traceback"
    return code, out.getvalue(), err.getvalue()


def write_file(kind, x, fs, folder: Path, nan=False):
    """The samples as a file a blind user might hold: (path, extra CLI options)."""
    x = np.array(x, dtype=float)
    if nan:
        x[np.linspace(x.size // 10, x.size - x.size // 10, 5).astype(int)] = np.nan
    if kind == "wav":
        from scipy.io import wavfile
        if nan:  # integer PCM cannot hold NaN: a float WAV
            path = folder / "rec_f32.wav"
            wavfile.write(path, int(round(fs)), x.astype(np.float32))
            return path, []
        full = float(np.max(np.abs(x)))
        counts = np.round(x / full * (2 ** 31 - 1)).astype(np.int32)
        path = folder / "rec.wav"
        wavfile.write(path, int(round(fs)), counts)
        return path, ["--sensitivity", repr(full / (2 ** 31 - 1))]
    if kind == "csv":
        path = folder / "rec.csv"
        np.savetxt(path, x, fmt="%.9g")
        return path, []
    if kind == "nc":
        import xarray as xr
        path = folder / "rec.nc"
        t = np.arange(x.size) / fs
        ds = xr.Dataset({"acceleration": ("time", x, {"units": "g"})}, coords={"time": ("time", t, {"units": "s"})})
        ds.to_netcdf(path, engine="h5netcdf")
        return path, []
    raise ValueError(kind)


def via_cli(kind, x, fs, rpm, bearing, folder, settings_args, nan=False):
    path, extra = write_file(kind, x, fs, folder, nan=nan)
    fs_text = repr(float(fs)) if kind != "wav" else repr(float(int(round(fs))))
    argv = ["diagnose", str(path), "--bearing", bearing, "--speed-rpm", repr(float(rpm)), "--fs-Hz", fs_text,
            "--json", *extra, *sum((["--set", a] for a in settings_args), [])]
    code, out, err = _cli(argv)
    path.unlink()
    return code, out, err


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", type=Path, default=DATA)
    ap.add_argument("--only", nargs="+", default=None, metavar="WORD")
    ap.add_argument("--transforms", nargs="+", default=list(ALL), choices=ALL, metavar="T")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    args = ap.parse_args(argv)
    settings = Settings.from_strings(args.set)
    if args.set:
        print("settings: " + ", ".join(args.set))
    t_start = time.perf_counter()
    counts: dict[str, int] = {}
    findings = []
    print(f"{'record':38s} {'label':7s} {'transform':9s} {'before':32s} {'after':32s} changed")
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        for name, path, label, _grade in records(args.data):
            key = f"{name}/{path.name}"
            if args.only and not any(w in key for w in args.only):
                continue
            bname, channel, rpm0 = SETUP[name]
            sig = read_signal(path, channel=channel, speed_rpm=rpm0)
            b = get_bearing(bname)
            x, fs, rpm = np.array(sig.samples), sig.fs_Hz, sig.speed_rpm
            d0 = diagnose(x, fs, bearing=b, speed_rpm=rpm, settings=settings)
            before = (d0.verdict, d0.level, d0.suspect)
            for tname in args.transforms:
                note = ""
                if tname in ARRAY_TRANSFORMS:
                    got = ARRAY_TRANSFORMS[tname](x, fs, rpm)
                    if got is None:
                        continue
                    y, r = got
                    try:
                        d = diagnose(y, fs, bearing=b, speed_rpm=r, settings=settings)
                        after = (d.verdict, d.level, d.suspect)
                    except Exception as exc:  # noqa: BLE001 - recorded as a finding
                        after, note = ("ERROR", "", None), f"{type(exc).__name__}: {exc}"[:120]
                elif tname in FILE_TRANSFORMS:
                    code, out, err = via_cli(tname, x, fs, rpm, bname, folder, args.set)
                    if code == 0:
                        j = json.loads(out)
                        after = (j["verdict"], j["level"], j.get("suspect"))
                    else:
                        after, note = ("ERROR", "", None), f"exit {code}: {err.strip().splitlines()[-1][:110]}"
                else:  # nan: a refusal is the right answer, from the API and from each file format
                    y = x.copy()
                    y[np.linspace(y.size // 10, y.size - y.size // 10, 5).astype(int)] = np.nan
                    problems = []
                    try:
                        diagnose(y, fs, bearing=b, speed_rpm=rpm, settings=settings)
                        problems.append("API accepted NaN")
                    except InputError:
                        pass
                    except Exception as exc:  # noqa: BLE001
                        problems.append(f"API {type(exc).__name__}")
                    for kind in FILE_TRANSFORMS:
                        code, out, err = via_cli(kind, x, fs, rpm, bname, folder, args.set, nan=True)
                        lines = err.strip().splitlines()
                        if code != 2 or len(lines) != 1 or "Traceback" in err:
                            problems.append(f"{kind}: exit {code}, {len(lines)} stderr lines "
                                            f"({(lines or [''])[-1][:60]})")
                    after = ("ERROR", "", None) if problems else ("refused", "exit 2", None)
                    note = "; ".join(problems) if problems else "API InputError; csv/nc/f32 wav exit 2, one line"
                    kind_ = "ERROR" if problems else "same"
                    counts[kind_] = counts.get(kind_, 0) + 1
                    print(f"{key:38s} {label:7s} {tname:9s} {cell(*before):32s} {'refused (one line)':32s} "
                          f"{'no' if not problems else 'ERROR'}  {note}")
                    if problems:
                        findings.append((key, label, tname, before, after, "ERROR", note))
                    continue
                kind_ = change(before, after, label)
                counts[kind_] = counts.get(kind_, 0) + 1
                after_text = "ERROR" if after[0] == "ERROR" else cell(*after)
                flag = "no" if kind_ == "same" else f"yes: {kind_}"
                print(f"{key:38s} {label:7s} {tname:9s} {cell(*before):32s} {after_text:32s} {flag}"
                      + (f"  {note}" if note else ""), flush=True)
                if kind_ in FINDINGS:
                    findings.append((key, label, tname, before, after, kind_, note))
    print(f"\n{sum(counts.values())} transformed diagnoses in {time.perf_counter() - t_start:.0f} s: "
          + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())))
    print(f"findings ({', '.join(FINDINGS)}): {len(findings)}")
    for key, label, tname, before, after, kind_, note in findings:
        print(f"  {kind_:8s} {key} ({label}) {tname}: {cell(*before)} -> "
              f"{'ERROR' if after[0] == 'ERROR' else cell(*after)}" + (f"  {note}" if note else ""))


if __name__ == "__main__":
    main()
