"""`meha.distributed.explore_dask` on a two-process LocalCluster equals `meha.explore`."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import pytest

import meha
import meha.distributed

from conftest import EXAMPLES

import distributed  # noqa: E402  (installed by .ci/python.sh; a missing Dask fails)

SMALL = EXAMPLES / "small.toml"


@pytest.fixture(scope="module")
def client() -> Iterator[distributed.Client]:
    with distributed.LocalCluster(
        processes=True, n_workers=2, threads_per_worker=1, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as c:
        yield c


def assert_same(a: meha.Exploration, b: meha.Exploration) -> None:
    for part in ("designs", "pareto"):
        x, y = getattr(a, part), getattr(b, part)
        assert list(x) == list(y)
        for k in x:
            assert x[k].dtype == y[k].dtype, (part, k)
            assert np.array_equal(x[k], y[k], equal_nan=x[k].dtype.kind == "f"), (part, k)
    sa = {k: v for k, v in a.summary.items() if k != "run"}
    sb = {k: v for k, v in b.summary.items() if k != "run"}
    assert sa == sb


@pytest.mark.parametrize("chunk_size", [100, 1024, 5000])
def test_dask_equals_single_process(client: distributed.Client, chunk_size: int) -> None:
    single = meha.explore(SMALL)
    dist = meha.distributed.explore_dask(SMALL, client, chunk_size=chunk_size)
    assert_same(dist, single)
    assert dist.summary["pareto_size"] > 1
    assert dist.summary["run"]["threads"] == 2


def test_dask_with_a_grid_dict_and_bad_chunk_size(client: distributed.Client) -> None:
    grid = {"design": {"lever_mm": [20.0, 23.33, 26.0], "lead_mm": [1.0, 1.5]}}
    assert_same(meha.distributed.explore_dask(grid, client, chunk_size=2), meha.explore(grid))
    with pytest.raises(ValueError, match="chunk_size"):
        meha.distributed.explore_dask(grid, client, chunk_size=0)
    with pytest.raises(meha.ConfigError):
        meha.distributed.explore_dask({"design": {"lever_m": [1.0]}}, client)
