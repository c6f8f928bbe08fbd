"""Build a small labelled dataset and read it back (docs/howto/dataset.rst).

``python examples/dataset_small.py DIR`` simulates 4 classes x 2 temperatures in this process
(``duration_s = 0.2`` s simulated each, settling included, so 0.15 s records after the 0.05 s
``settle_time_s``: 1875 samples at 12.5 kHz), then prints the label table and one record read back.
"""
from __future__ import annotations

import sys

SPEC = """
[base]
preset = "paper2021"
spin_mode = "prescribed"
cage_slip_rms = 0.01
duration_s = 0.2
settle_time_s = 0.05
output_rate_Hz = 12500.0
snr_dB = 20.0
[grid]
defect = ["none", "inner", "outer", "ball"]
temperature_K = [100.0, 500.0]
"""


def main(argv=None):
    import pandas as pd

    from thermobearing.io.readers import read_signal
    from thermobearing.sweep.dataset import build_dataset
    from thermobearing.sweep.spec import loads_spec

    out = (argv or sys.argv[1:])[0]
    result = build_dataset(loads_spec(SPEC), out, workers=0, progress=False)
    print(result.summary().replace("points", "records"))
    labels = pd.read_csv(f"{out}/labels.csv")
    print(labels[["fault_type", "fault_size_mm", "temperature_K", "snr_dB", "n_samples", "status"]].to_string())
    sig = read_signal(f"{out}/{labels.loc[6, 'file']}")  # the package's own reader
    print(f"record 6: {sig.n_samples} samples at {sig.fs_Hz:g} Hz, {sig.unit}, {sig.speed_rpm:g} rpm, "
          f"label {sig.metadata['attrs']['label.fault_type']}")
    return labels


if __name__ == "__main__":
    main()
