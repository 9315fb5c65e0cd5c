"""Parameter studies: a sweep is a spec of cases, each case is evaluated by a
pure function, an executor (serial, process pool, Dask) runs them, and a
results store keeps every finished case at once."""
