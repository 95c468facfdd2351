"""Fixtures of the sweep tests: an in-process Dask client."""

from __future__ import annotations

from collections.abc import Iterator

import pytest
from distributed import Client, LocalCluster


@pytest.fixture(scope="module")
def inprocess_client() -> Iterator[Client]:
    """One worker thread in this process: Dask's scheduling without starting processes (not the point here)."""
    with (
        LocalCluster(
            n_workers=1,
            threads_per_worker=1,
            processes=False,
            dashboard_address=None,
            # the scheduler's and the worker's HTTP servers (health, metrics; no dashboard: bokeh is not
            # installed) would otherwise listen on every interface
            scheduler_kwargs={"dashboard_address": "127.0.0.1:0"},
            worker_dashboard_address="127.0.0.1:0",
        ) as cluster,
        Client(cluster) as client,
    ):
        yield client
