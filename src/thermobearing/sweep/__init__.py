"""Parameter sweeps at scale: specs (grid, Latin hypercube), a resumable on-disk store, local
process pools or a Dask cluster."""
