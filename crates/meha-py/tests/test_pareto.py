"""`pareto_front` against a brute-force filter."""

from __future__ import annotations

import numpy as np
import pytest

import meha


def brute_force(points: np.ndarray, maximize: list[bool]) -> list[int]:
    sign = np.where(maximize, -1.0, 1.0)  # minimise sign * value
    p = points * sign
    keep = []
    for i in range(len(p)):
        if np.isnan(p[i]).any():
            continue
        dominated = False
        for j in range(len(p)):
            if j == i or np.isnan(p[j]).any():
                continue
            if np.all(p[j] <= p[i]) and np.any(p[j] < p[i]):
                dominated = True
                break
        if not dominated:
            keep.append(i)
    return keep


@pytest.mark.parametrize("m", [1, 2, 3, 4])
@pytest.mark.parametrize("seed", range(8))
def test_random_sets_with_ties_match_brute_force(m: int, seed: int) -> None:
    rng = np.random.default_rng(1000 * m + seed)
    n = int(rng.integers(0, 120))
    # Few distinct values: many ties and duplicates.
    pts = rng.integers(0, 6, size=(n, m)).astype(np.float64)
    if n and seed % 2:
        pts[rng.integers(0, n, size=max(1, n // 10)), rng.integers(0, m)] = np.nan
    maximize = [bool(b) for b in rng.integers(0, 2, size=m)]
    got = meha.pareto_front(pts, maximize)
    assert got.dtype == np.int64
    assert got.tolist() == brute_force(pts, maximize)


def test_continuous_values_and_layouts() -> None:
    rng = np.random.default_rng(7)
    pts = rng.normal(size=(500, 2))
    expected = brute_force(pts, [True, False])
    assert meha.pareto_front(pts, [True, False]).tolist() == expected
    # Fortran order, a transposed view, a strided view, ints and lists all work.
    assert meha.pareto_front(np.asfortranarray(pts), [True, False]).tolist() == expected
    assert meha.pareto_front(pts.T.copy().T, [True, False]).tolist() == expected
    wide = np.zeros((500, 4))
    wide[:, ::2] = pts
    assert meha.pareto_front(wide[:, ::2], [True, False]).tolist() == expected
    assert meha.pareto_front([[1, 2], [2, 1], [2, 2]], [False, False]).tolist() == [0, 1]
    assert meha.pareto_front(np.zeros((0, 3)), [True, True, False]).tolist() == []
    assert meha.pareto_front(np.array([[1.0, 1.0], [1.0, 1.0]]), [True, True]).tolist() == [0, 1]


def test_bad_inputs_raise_value_error() -> None:
    with pytest.raises(ValueError, match="3 columns but maximize has 2"):
        meha.pareto_front(np.zeros((4, 3)), [True, False])
    with pytest.raises(ValueError, match="at least one objective"):
        meha.pareto_front(np.zeros((4, 0)), [])
    with pytest.raises((ValueError, TypeError)):
        meha.pareto_front(np.zeros(4), [True])
    with pytest.raises((ValueError, TypeError)):
        meha.pareto_front(np.array([["a", "b"]]), [True, True])
