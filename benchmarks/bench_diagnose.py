"""Confusion table and wall time of ``diagnosis.diagnose`` over every record in ../shared/data.

Usage: ``python benchmarks/bench_diagnose.py [--data DIR] [--repeat N] [--campaign]``. Labels come from the
manifests (``normal`` is counted as ``healthy``); bearings: CWRU 6205-2RS (drive end, rpm from the
file), MFPT, IMS ZA-2115 (2000 rpm, channel 1 = ch1). Times exclude reading the file; the target
is < 1 s for a 10 s, 12 kHz record, kurtogram included.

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
from thermobearing.diagnosis.verdict import diagnose
from thermobearing.io.readers import read_signal

# The developers' copy beside the checkout, or THERMOBEARING_DATA (thermobearing data fetch --from ...).
DATA = Path(os.environ.get("THERMOBEARING_DATA") or Path(__file__).resolve().parents[1].parent / "shared" / "data")
LABELS = ("healthy", "inner", "outer", "ball")
VERDICTS = LABELS + ("not diagnosable",)
SETUP = {"cwru": ("6205-2RS", None, None), "mfpt": ("MFPT", None, None), "ims": ("ZA-2115", "ch1", 2000.0)}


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
    args = ap.parse_args(argv)
    table = {lab: {v: 0 for v in VERDICTS} for lab in LABELS}
    print(f"{'record':40s} {'label':8s} {'grade':5s} {'verdict':16s} {'method':9s} {'N':>7s} "
          f"{'fs':>6s} {'time_s':>7s}")
    for name, path, label, grade in records(args.data):
        bearing, channel, rpm = SETUP[name]
        sig = read_signal(path, channel=channel, rpm=rpm)
        b = get_bearing(bearing)
        best = float("inf")
        for _ in range(max(1, args.repeat)):
            t0 = time.perf_counter()
            d = diagnose(sig.samples, sig.fs_Hz, bearing=b, rpm=sig.rpm)
            best = min(best, time.perf_counter() - t0)
        table[label][d.verdict] += 1
        print(f"{name + '/' + path.name:40s} {label:8s} {grade or '-':5s} {d.verdict:16s} "
              f"{d.method or '-':9s} {sig.n_samples:7d} {sig.fs_Hz:6.0f} {best:7.3f}")
    print("\nconfusion table (rows: label, columns: verdict)")
    print(f"{'':10s}" + "".join(f"{v:>17s}" for v in VERDICTS))
    for lab in LABELS:
        if any(table[lab].values()):
            print(f"{lab:10s}" + "".join(f"{table[lab][v]:17d}" for v in VERDICTS))
    right = sum(table[lab][lab] for lab in LABELS)
    total = sum(sum(r.values()) for r in table.values())
    print(f"\n{right} of {total} records right")
    if args.campaign:
        campaign(args.data)


def campaign(data: Path):
    """Verdicts on other channels and on independent segments (see the module docstring)."""
    counts: dict[tuple[str, str], int] = {}
    t0, n = time.perf_counter(), 0
    for name, path, label, _grade in records(data):
        bearing, channel, rpm = SETUP[name]
        channels = ["DE", "FE", "BA"] if name == "cwru" else [channel]
        searches = [(bearing, label, "")] + ([("6203-2RS", "healthy", " 6203")] if name == "cwru" else [])
        for ch in channels:
            sig = read_signal(path, channel=ch, rpm=rpm)
            for bname, truth, tag in searches:
                b = get_bearing(bname)
                for n_seg in (1, 2, 4) if name == "cwru" else (1, 2):
                    size = sig.n_samples // n_seg
                    for k in range(n_seg):
                        d = diagnose(sig.samples[k * size:(k + 1) * size], sig.fs_Hz, bearing=b, rpm=sig.rpm)
                        n += 1
                        kind = ("right" if d.verdict == truth else
                                "wrong fault" if d.verdict in LABELS[1:] else d.verdict)
                        key = (f"{name} {ch}{tag}" if name == "cwru" else name, kind)
                        counts[key] = counts.get(key, 0) + 1
    kinds = ("right", "healthy", "not diagnosable", "wrong fault")
    print(f"\nspecificity campaign: {n} diagnoses in {time.perf_counter() - t0:.1f} s")
    print(f"{'':15s}" + "".join(f"{k:>17s}" for k in kinds))
    for group in sorted({g for g, _ in counts}):
        print(f"{group:15s}" + "".join(f"{counts.get((group, k), 0):17d}" for k in kinds))
    print(f"wrong-fault verdicts: {sum(v for (g, k), v in counts.items() if k == 'wrong fault')} of {n}")


if __name__ == "__main__":
    main()
