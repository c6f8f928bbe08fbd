"""Confusion table and wall time of ``diagnosis.diagnose`` over every record in ../shared/data.

Usage: ``python benchmarks/bench_diagnose.py [--data DIR] [--repeat N] [--campaign] [--simulated]
[--resampled K [--seeds N]] [--set KEY=VALUE ...]`` (``--set`` as ``thermobearing diagnose --set``: every diagnosis of
the run uses those settings, e.g. ``--set carriers=true``).
Labels come from the manifests (``normal`` is counted as ``healthy``); bearings: CWRU 6205-2RS
(drive end, DE channel, rpm from the file), CWRU fan end 6203-2RS (FE channel), MFPT, IMS ZA-2115
(2000 rpm, channel 1 = ch1). Per data set the records are counted as right / wrong fault /
not diagnosable (with a suspect family or without) / healthy. Times exclude reading the file; the
target is < 1 s for a 10 s, 12 kHz record, kurtogram included.

``--simulated`` adds a simulated campaign: ``thermobearing.simulate`` pedestal acceleration
(prescribed spin, 1 % cage slip, 12.5 kHz output, 1 s and 8 s after 0.2 s settling (``--duration-s``)) for the inner, outer
and ball defects x temperature,
with the simulator's sensor noise model (white noise at ``sensor.snr_dB`` of the acceleration RMS,
applied here to the one noise-free run at each SNR and seed), diagnosed with the temperature
given; it prints how many faults were called ``healthy`` and the lowest SNR at which every run
of a defect type is still found. It then runs the healthy campaign of docs/diagnosis.rst §5 (defect
``none``, 100/300/500 K, noise-free and 40/30/20/10 dB, seeds 0 and 1, 50 kHz), diagnosed with the
simulation's own spin law and with ``rolling``, and prints how many healthy records are called a
fault.

``--resampled K`` adds a sampling-rate campaign: every record is also diagnosed resampled by the
integer factor K (``scipy.signal.resample_poly(x, K, 1)``: the recorded band, then an empty band up
to the new Nyquist frequency) with a sensor noise floor 40 dB under the record's RMS (white, of
standard deviation 0.01 x the record's, over the new band; seeds 0..N-1, ``--seeds``), the model of
tests/test_diagnosis_real.py; it prints, record by record, the verdict and level as recorded and
resampled, and how many resampled diagnoses change verdict or level. The control, the record at its
own rate with the same noise floor, tells a change the sampling rate makes from one the noise floor
alone makes.

``--campaign`` adds a specificity campaign: every CWRU record's DE, FE and BA channels, whole and
cut into 2 and 4 independent segments, searched for the drive-end bearing (label: the seeded
fault) and for the fan-end 6203-2RS (label: healthy, the undamaged bearing of these records, whose
signal carries another bearing's fault comb), and the other records whole and in halves; counted
as right, healthy, not diagnosable or wrong fault (a fault class other than the label, the
costly error).
"""
from __future__ import annotations

import argparse
import json
import os
import time
from pathlib import Path

from thermobearing.model.catalogue import get_bearing
from thermobearing.diagnosis.settings import DEFAULTS, Settings
from thermobearing.diagnosis.verdict import diagnose
from thermobearing.io.readers import read_signal

# The developers' copy beside the checkout, or THERMOBEARING_DATA (thermobearing data fetch --from ...).
DATA = Path(os.environ.get("THERMOBEARING_DATA") or Path(__file__).resolve().parents[1].parent / "shared" / "data")
LABELS = ("healthy", "inner", "outer", "ball")
VERDICTS = LABELS + ("not diagnosable",)
SETUP = {"cwru": ("6205-2RS", "DE", None), "cwru_fan_end": ("6203-2RS", "FE", None), "mfpt": ("MFPT", None, None),
         "ims": ("ZA-2115", "ch1", 2000.0)}
KINDS = ("right", "wrong fault", "suspect", "not diagnosable", "healthy")


def kind_of(verdict, suspect, label):
    """Count class of one verdict: right, wrong fault, suspect (not diagnosable with a significant
    family), not diagnosable, or healthy (a missed fault when the label is one)."""
    if verdict == label:
        return "right"
    if verdict in LABELS[1:]:
        return "wrong fault"
    if verdict == "not diagnosable":
        return "suspect" if suspect else "not diagnosable"
    return "healthy"


def records(data: Path):
    top = json.loads((data / "manifest.json").read_text())
    for name in top["datasets"]:
        man = json.loads((data / name / "manifest.json").read_text())
        for f in man["files"]:
            label = "healthy" if f["fault_location"] == "normal" else f["fault_location"]
            yield name, data / name / f["file"], label, f.get("smith_randall_2015_grade", "")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", type=Path, default=DATA)
    ap.add_argument("--repeat", type=int, default=3, help="timing repeats (best is reported)")
    ap.add_argument("--campaign", action="store_true", help="also run the channel/segment specificity campaign")
    ap.add_argument("--simulated", action="store_true", help="also run the simulated defect x temperature x SNR campaign")
    ap.add_argument("--resampled", type=int, default=0, metavar="K",
                    help="also diagnose every record resampled by the integer factor K (with a noise floor)")
    ap.add_argument("--duration-s", dest="duration_s", type=float, nargs="+", default=[1.0, 8.0], metavar="S",
                    help="record lengths of the simulated campaign, s (default 1 and 8)")
    ap.add_argument("--seeds", type=int, default=3, help="noise seeds per record with --resampled")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="diagnosis setting for every diagnosis of the run (repeatable)")
    args = ap.parse_args(argv)
    settings = Settings.from_strings(args.set)
    if args.set:
        print("settings: " + ", ".join(args.set))
    table = {lab: {v: 0 for v in VERDICTS} for lab in LABELS}
    per_set: dict[str, dict[str, int]] = {}
    print(f"{'record':40s} {'label':8s} {'grade':5s} {'verdict':16s} {'suspect':8s} {'method':9s} {'N':>7s} "
          f"{'fs':>6s} {'time_s':>7s}")
    for name, path, label, grade in records(args.data):
        bearing, channel, rpm = SETUP[name]
        sig = read_signal(path, channel=channel, speed_rpm=rpm)
        b = get_bearing(bearing)
        best = float("inf")
        for _ in range(max(1, args.repeat)):
            t0 = time.perf_counter()
            d = diagnose(sig.samples, sig.fs_Hz, bearing=b, speed_rpm=sig.speed_rpm, settings=settings)
            best = min(best, time.perf_counter() - t0)
        table[label][d.verdict] += 1
        group = per_set.setdefault(name if label != "ball" else f"{name} (ball)", {k: 0 for k in KINDS})
        group[kind_of(d.verdict, d.suspect, label)] += 1
        print(f"{name + '/' + path.name:40s} {label:8s} {grade or '-':5s} {d.verdict:16s} {d.suspect or '-':8s} "
              f"{d.method or '-':9s} {sig.n_samples:7d} {sig.fs_Hz:6.0f} {best:7.3f}")
    print("\nconfusion table (rows: label, columns: verdict)")
    print(f"{'':10s}" + "".join(f"{v:>17s}" for v in VERDICTS))
    for lab in LABELS:
        if any(table[lab].values()):
            print(f"{lab:10s}" + "".join(f"{table[lab][v]:17d}" for v in VERDICTS))
    right = sum(table[lab][lab] for lab in LABELS)
    total = sum(sum(r.values()) for r in table.values())
    print(f"\n{right} of {total} records right")
    print("\nper data set (ball records apart)")
    print(f"{'':22s}" + "".join(f"{k:>17s}" for k in KINDS))
    for group, row in per_set.items():
        print(f"{group:22s}" + "".join(f"{row[k]:17d}" for k in KINDS))
    if args.resampled:
        resampled_campaign(args.data, args.resampled, range(args.seeds), settings)
    if args.campaign:
        campaign(args.data, settings)
    if args.simulated:
        for duration_s in args.duration_s:
            simulated_campaign(settings=settings, duration_s=duration_s)
        healthy_campaign(settings=settings)


def simulated_campaign(temperatures=(100.0, 300.0, 500.0), snrs_dB=(None, 20.0, 10.0, 0.0, -5.0, -10.0),
                       seeds=(0, 1), defects=("inner", "outer", "ball"), settings=DEFAULTS, duration_s=1.0):
    """Defect type x temperature x SNR with the simulator (see the module docstring).

    Conditions of tests/test_roundtrip.py: prescribed spin, 1 % random cage slip (without it a
    simulated fault is strictly periodic and pre-whitening removes it as a discrete component),
    ``duration_s`` analysed after 0.2 s settling at 12.5 kHz; diagnosed with the temperature and the
    simulation's spin law given (as `thermobearing diagnose` does for a simulation file). At 300 K
    on this bearing BPFI lies 0.4 Hz from 5 x f_r and BSF 0.6 Hz from 2 x f_r, and the outer ring
    turns once in 2 s: a 1 s record cannot resolve them from the shaft lines (nor carry an
    outer-race defect through the load zone), an 8 s one can.
    """
    import numpy as np

    from thermobearing.model.params import preset, with_overrides
    from thermobearing.model.simulate import simulate

    counts: dict[tuple, str] = {}
    t0 = time.perf_counter()
    for defect in defects:
        for T in temperatures:
            p = with_overrides(preset(), defect=defect, temperature_K=T, spin_mode="prescribed",
                               cage_slip_rms=0.01, duration_s=duration_s + 0.2, settle_time_s=0.2,
                               output_rate_Hz=12500.0)
            ds = simulate(p)
            x = ds["pedestal_acceleration"].values[ds["time"].values > 0.2]
            fs = 1.0 / float(ds["time"].values[1] - ds["time"].values[0])
            rms = float(np.sqrt(np.mean((x - x.mean()) ** 2)))
            for snr in snrs_dB:
                for seed in seeds if snr is not None else (0,):
                    y = x if snr is None else x + rms / 10 ** (snr / 20) * np.random.default_rng(seed).standard_normal(x.size)
                    d = diagnose(y, fs, bearing=p.bearing, speed_rpm=float(p.operating.speed_rpm), temperature_K=T,
                                 spin_law=p.model.spin_law, settings=settings)
                    counts[(defect, T, snr, seed)] = kind_of(d.verdict, d.suspect, defect)
    print(f"\nsimulated campaign, {duration_s:g} s records: {len(counts)} diagnoses in {time.perf_counter() - t0:.0f} s "
          f"(paper2021 bearing, 2400 rpm, prescribed spin, 1 % cage slip; SNR of the acceleration RMS, "
          "'clean' = no noise)")
    print(f"{'defect':8s} {'T_K':>6s} " + "".join(f"{'clean' if s is None else f'{s:g} dB':>10s}" for s in snrs_dB))
    short = {"right": "R", "wrong fault": "W", "suspect": "S", "not diagnosable": "N", "healthy": "H"}
    for defect in defects:
        for T in temperatures:
            cells = []
            for snr in snrs_dB:
                cells.append("".join(short[counts[(defect, T, snr, sd)]] for sd in (seeds if snr is not None else (0,))))
            print(f"{defect:8s} {T:6.0f} " + "".join(f"{c:>10s}" for c in cells))
    print("R right, W wrong fault, S not diagnosable with a suspect family, N not diagnosable, H healthy")
    missed = sum(1 for k in counts.values() if k == "healthy")
    print(f"faults called healthy: {missed} of {len(counts)}")
    for defect in defects:
        stop = None
        for snr in sorted((v for v in snrs_dB if v is not None), reverse=True):
            if not all(counts[(defect, T, snr, sd)] == "right" for T in temperatures for sd in seeds):
                break
            stop = snr
        print(f"{defect}: every run right down to SNR {stop:g} dB" if stop is not None else
              f"{defect}: not every run right at any SNR tried")
        noisy = [snr for snr in snrs_dB if snr is not None]
        missed_at = [snr for snr in noisy if any(counts[(defect, T, snr, sd)] == "healthy"
                                                 for T in temperatures for sd in seeds)]
        print(f"{defect}: detection stops (a run called healthy) at SNR {max(missed_at):g} dB; none called "
              f"healthy above it" if missed_at else f"{defect}: no run called healthy at any SNR tried")


def healthy_campaign(temperatures=(100.0, 300.0, 500.0), snrs_dB=(None, 40.0, 30.0, 20.0, 10.0), seeds=(0, 1),
                     laws=(None, "rolling"), settings=DEFAULTS):
    """Healthy simulated records, diagnosed with the simulation's own spin law and with ``rolling``.

    The paper's bearing, defect ``none``, prescribed spin (the ``tables`` law: the outer ring creeps
    backwards, about -0.5 Hz at 300 K and -1.03 Hz at 500 K), 1 % cage slip, 1.2 s at 50 kHz, the
    first 0.2 s dropped, white noise at each SNR of the RMS (docs/diagnosis.rst §5). A healthy
    record must not be called a fault: ``healthy`` or ``not diagnosable`` are both allowed.
    """
    import numpy as np

    from thermobearing.model.params import preset, with_overrides
    from thermobearing.model.simulate import simulate

    t0 = time.perf_counter()
    records = {}
    for T in temperatures:
        p = with_overrides(preset(), defect="none", temperature_K=T, spin_mode="prescribed", cage_slip_rms=0.01,
                           output_rate_Hz=50000.0, duration_s=1.2)
        ds = simulate(p)
        records[T] = (p, ds["pedestal_acceleration"].values[ds["time"].values > 0.2],
                      1.0 / float(ds["time"].values[1] - ds["time"].values[0]))
    short = {"healthy": "H", "not diagnosable": "N", "inner": "I", "outer": "O", "ball": "B"}
    n_runs = 0
    for law in laws:
        cells, faults = {}, []
        for T, (p, x, fs) in records.items():
            rms = float(x.std())
            for snr in snrs_dB:
                for seed in seeds if snr is not None else (0,):
                    y = x if snr is None else x + rms / 10 ** (snr / 20) * np.random.default_rng(seed).standard_normal(x.size)
                    d = diagnose(y, fs, bearing=p.bearing, speed_rpm=float(p.operating.speed_rpm), temperature_K=T,
                                 spin_law=p.model.spin_law if law is None else law, settings=settings)
                    n_runs += 1
                    letter = "S" if d.verdict == "not diagnosable" and d.suspect else short[d.verdict]
                    cells[(T, snr)] = cells.get((T, snr), "") + letter
                    if d.verdict in ("inner", "outer", "ball"):
                        faults.append((T, snr, seed, d.verdict))
        name = f"the simulation's own ({p.model.spin_law})" if law is None else law
        print(f"\nhealthy simulated campaign, spin law {name}: paper2021 bearing, 2400 rpm, prescribed spin, "
              "1 % cage slip, 1 s after 0.2 s at 50 kHz")
        print(f"{'T_K':>6s} " + "".join(f"{'clean' if s is None else f'{s:g} dB':>10s}" for s in snrs_dB))
        for T in records:
            print(f"{T:6.0f} " + "".join(f"{cells[(T, s)]:>10s}" for s in snrs_dB))
        print("H healthy, N not diagnosable, S not diagnosable with a suspect family, I/O/B called inner/outer/ball")
        n = sum(len(v) for v in cells.values())
        print(f"healthy records called a fault: {len(faults)} of {n}"
              + (": " + ", ".join(f"{T:g} K {'clean' if s is None else f'{s:g} dB'} seed {sd} {v}"
                                  for T, s, sd, v in faults) if faults else ""))
    print(f"({n_runs} diagnoses and {len(records)} simulations in {time.perf_counter() - t0:.0f} s)")


def resampled_campaign(data: Path, factor: int, seeds, settings=DEFAULTS):
    """Each record as recorded and resampled by ``factor`` with a noise floor (see the module docstring).

    The control is the record at its own rate with the same noise floor (standard deviation 0.01 x
    the record's, same seed): a verdict that the noise alone changes is not a sampling-rate effect.
    """
    import numpy as np
    from scipy.signal import resample_poly

    if factor < 2:
        raise SystemExit(f"--resampled {factor} is not allowed: an integer factor >= 2")
    seeds = list(seeds)
    t0 = time.perf_counter()
    n_v = {"resampled": 0, "control": 0, "rate": 0}
    n_l = dict(n_v)
    changed: dict[str, list] = {k: [] for k in n_v}
    total = 0

    def cell(d):
        return f"{d.verdict}/{d.level}" + (f"({d.suspect})" if d.suspect else "")

    print(f"\nsampling-rate campaign: x{factor} (resample_poly), noise floor 0.01 x RMS, seeds 0-{seeds[-1]}; "
          "control: the record at its own rate with the same noise floor")
    print(f"{'record':40s} {'label':8s} {'as recorded':30s} resampled x{factor} / control (verdict/level per seed)")
    for name, path, label, _grade in records(data):
        bearing, channel, rpm = SETUP[name]
        sig = read_signal(path, channel=channel, speed_rpm=rpm)
        b = get_bearing(bearing)
        d0 = diagnose(sig.samples, sig.fs_Hz, bearing=b, speed_rpm=sig.speed_rpm, settings=settings)
        y0 = resample_poly(sig.samples, factor, 1)
        sd = float(np.std(sig.samples))
        cells, counts = [], {k: [0, 0] for k in n_v}
        for seed in seeds:
            y = y0 + 0.01 * sd * np.random.default_rng(seed).standard_normal(y0.size)
            d = diagnose(y, factor * sig.fs_Hz, bearing=b, speed_rpm=sig.speed_rpm, settings=settings)
            xc = sig.samples + 0.01 * sd * np.random.default_rng(seed).standard_normal(sig.n_samples)
            dc = diagnose(xc, sig.fs_Hz, bearing=b, speed_rpm=sig.speed_rpm, settings=settings)
            for key, (p, q) in {"resampled": (d, d0), "control": (dc, d0), "rate": (d, dc)}.items():
                counts[key][0] += p.verdict != q.verdict
                counts[key][1] += (p.verdict, p.level) != (q.verdict, q.level)
            cells.append(cell(d) + ("" if cell(dc) == cell(d) else f" / {cell(dc)}"))
        total += len(seeds)
        for key, (a, c) in counts.items():
            n_v[key] += a
            n_l[key] += c
            if c:
                changed[key].append(f"{path.name}")
        mark = (f"  <- {counts['resampled'][1]} of {len(seeds)} changed (control {counts['control'][1]})"
                if counts["resampled"][1] or counts["control"][1] else "")
        print(f"{name + '/' + path.name:40s} {label:8s} {cell(d0):30s} {', '.join(cells)}{mark}")
    what = {"resampled": f"resampled x{factor} vs as recorded", "control": "control (noise only) vs as recorded",
            "rate": f"resampled x{factor} vs control (the sampling rate alone)"}
    for key, text in what.items():
        print(f"{text}: verdict changed in {n_v[key]} of {total} diagnoses, verdict or level in {n_l[key]} of "
              f"{total}; records: {', '.join(changed[key]) or 'none'}")
    print(f"({time.perf_counter() - t0:.0f} s)")


def campaign(data: Path, settings=DEFAULTS):
    """Verdicts on other channels and on independent segments (see the module docstring)."""
    counts: dict[tuple[str, str], int] = {}
    wrong: list[str] = []
    t0, n = time.perf_counter(), 0
    for name, path, label, _grade in records(data):
        bearing, channel, rpm = SETUP[name]
        channels = ["DE", "FE", "BA"] if name == "cwru" else [channel]
        searches = [(bearing, label, "")] + ([("6203-2RS", "healthy", " 6203")] if name == "cwru" else [])
        for ch in channels:
            sig = read_signal(path, channel=ch, speed_rpm=rpm)
            for bname, truth, tag in searches:
                b = get_bearing(bname)
                for n_seg in (1, 2, 4) if name == "cwru" else (1, 2):
                    size = sig.n_samples // n_seg
                    for k in range(n_seg):
                        d = diagnose(sig.samples[k * size:(k + 1) * size], sig.fs_Hz, bearing=b, speed_rpm=sig.speed_rpm,
                                     settings=settings)
                        n += 1
                        kind = ("right" if d.verdict == truth else
                                "wrong fault" if d.verdict in LABELS[1:] else d.verdict)
                        key = (f"{name} {ch}{tag}" if name == "cwru" else name, kind)
                        counts[key] = counts.get(key, 0) + 1
                        if kind == "wrong fault":
                            wrong.append(f"{path.name} {ch} searched for {bname}, segment {k + 1} of {n_seg}: "
                                         f"{d.verdict} ({d.reason[:120]})")
    kinds = ("right", "healthy", "not diagnosable", "wrong fault")
    print(f"\nspecificity campaign: {n} diagnoses in {time.perf_counter() - t0:.1f} s")
    print(f"{'':15s}" + "".join(f"{k:>17s}" for k in kinds))
    for group in sorted({g for g, _ in counts}):
        print(f"{group:15s}" + "".join(f"{counts.get((group, k), 0):17d}" for k in kinds))
    print(f"wrong-fault verdicts: {sum(v for (g, k), v in counts.items() if k == 'wrong fault')} of {n}")
    for line in wrong:
        print(f"  {line}")


if __name__ == "__main__":
    main()
