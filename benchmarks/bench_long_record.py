"""Peak memory and time of ``thermobearing diagnose`` on a long WAV recording (issue 17).

Usage: ``python benchmarks/bench_long_record.py [--minutes 10] [--fs 48000]``. Writes, in a
temporary folder (never in the repository), a 16-bit WAV of an outer-race fault of a 6205-2RS at
1797 rpm (BPFO 107.4 Hz impacts with 1 % random slip, exciting a 3 kHz resonance, in noise, with
a shaft-rate tone), diagnoses it in a child process and prints the verdict, the wall time and the
child's peak resident memory, with the bytes per sample. The target: under 1.5 GB for 10 minutes
at 48 kHz (28.8 million samples).
"""
from __future__ import annotations

import argparse
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np


def write_wav(path: Path, minutes: float, fs: int) -> int:
    import scipy.io.wavfile
    from scipy.signal import lfilter
    n = int(fs * 60 * minutes)
    rng = np.random.default_rng(0)
    period = 1 / 107.36
    k = (np.cumsum(period * (1 + 0.01 * rng.standard_normal(int(n / fs / period) + 10))) * fs).astype(np.int64)
    x = np.zeros(n)
    x[k[k < n]] = 1.0
    r, w = 0.995, 2 * np.pi * 3000 / fs
    x = lfilter([1], [1, -2 * r * np.cos(w), r * r], x)
    x /= np.abs(x).max()
    x += 0.3 * rng.standard_normal(n) + 0.1 * np.sin(2 * np.pi * 29.95 * np.arange(n) / fs)
    scipy.io.wavfile.write(path, fs, (x / np.abs(x).max() * 20000).astype(np.int16))
    return n


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--minutes", type=float, default=10.0)
    ap.add_argument("--fs", type=int, default=48000)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "long.wav"
        n = write_wav(path, args.minutes, args.fs)
        t0 = time.perf_counter()
        proc = subprocess.run([sys.executable, "-m", "thermobearing", "diagnose", str(path), "--speed-rpm", "1797",
                               "--bearing", "6205-2RS"], capture_output=True, text=True)
        wall = time.perf_counter() - t0
    peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss * 1024
    print(proc.stdout.strip().splitlines()[0] if proc.stdout.strip() else proc.stderr.strip())
    print(f"{args.minutes:g} min at {args.fs} Hz ({n} samples): {wall:.1f} s wall, peak memory {peak / 1e9:.2f} GB "
          f"({peak / n:.0f} bytes per sample, Python and libraries included)")
    return proc.returncode


if __name__ == "__main__":
    sys.exit(main())
