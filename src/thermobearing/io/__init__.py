"""Reading recordings (WAV, CSV, NetCDF, MATLAB files of the public benchmarks) into a ``Signal``,
and writing outputs safely (never overwriting without being asked)."""
