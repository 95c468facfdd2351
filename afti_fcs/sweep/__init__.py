"""Sweeps: thousands of batch scenarios on Dask (a local cluster or an existing one), results in Parquet."""
