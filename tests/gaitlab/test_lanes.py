"""The lane code of `gaitlab.model.lanes` through `CompiledBatch`: bit for bit CasADi's own evaluation."""

from __future__ import annotations

import shutil
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from gaitlab.model.compiled import CompiledBatch
from gaitlab.model.lanes import LANES, lane_source

pytestmark = pytest.mark.skipif(shutil.which("gcc") is None, reason="needs a C compiler")


@pytest.fixture(autouse=True)
def _private_cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("GAITLAB_CACHE", str(tmp_path / "cache"))


def _every_operation() -> ca.Function:
    """A function of (x (3), p (2)) with every operation the lane code writes, and a matrix output."""
    x, p = ca.SX.sym("x", 3), ca.SX.sym("p", 2)
    a = ca.sin(x[0]) * ca.cos(x[1]) - x[2] / (1.5 + x[0] ** 2)
    b = ca.sqrt(ca.fabs(x[1]) + 0.25) + 2 * x[2] - 1 / (3 + p[0])
    matrix = ca.vertcat(ca.horzcat(a, -b, p[1]), ca.horzcat(a * b, x[0] - p[0], 0.1))
    return ca.Function("every_operation", [x, p], [ca.vertcat(a, b), matrix])


def _casadi_per_sample(function: ca.Function, x: np.ndarray, p: np.ndarray) -> list[np.ndarray]:
    """Each output of CasADi's virtual machine, sample by sample, shaped as `CompiledBatch` gives them."""
    values = [function(x[k], p if p.ndim == 1 else p[k]) for k in range(len(x))]
    first = np.stack([np.asarray(v[0]).ravel() for v in values])
    second = np.stack([np.asarray(v[1]) for v in values])
    return [first, second]


def test_the_lane_code_covers_the_function() -> None:
    assert lane_source(_every_operation(), "every_operation") is not None


@pytest.mark.parametrize("samples", [1, LANES, 2 * LANES + 3])
def test_lanes_equal_casadi_bit_for_bit(samples: int) -> None:
    function = _every_operation()
    rng = np.random.default_rng(samples)
    x, p = rng.uniform(-2, 2, (samples, 3)), rng.uniform(-1, 1, (samples, 2))
    results = CompiledBatch(function)(x, p)
    for got, expected in zip(results, _casadi_per_sample(function, x, p), strict=True):
        assert got.shape == expected.shape
        assert np.array_equal(got, expected)


def test_rows_shared_inputs_and_targets_that_need_a_copy() -> None:
    function = _every_operation()
    rng = np.random.default_rng(7)
    x, shared = rng.uniform(-2, 2, (6, 3)), np.array([0.3, -0.4])
    rows = np.array([9, 1, 4, 0, 7, 2])
    vectors = np.full((10, 2), np.nan)
    matrices = np.full((10, 3, 2), np.nan).transpose(0, 2, 1)  # (10, 2, 3), not C-contiguous
    CompiledBatch(function).into((vectors, matrices), rows, x, shared)
    expected = _casadi_per_sample(function, x, shared)
    assert np.array_equal(vectors[rows], expected[0]) and np.array_equal(matrices[rows], expected[1])
    untouched = np.setdiff1d(np.arange(10), rows)
    assert np.isnan(vectors[untouched]).all() and np.isnan(matrices[untouched]).all()


def test_a_function_the_lane_code_cannot_express_runs_as_casadi_map() -> None:
    x = ca.SX.sym("x", 2)
    function = ca.Function("with_atan2", [x], [ca.atan2(x[0], x[1]) + ca.if_else(x[0] > 0, x[1], -x[1])])
    assert lane_source(function, "with_atan2") is None
    values = np.random.default_rng(3).uniform(-1, 1, (5, 2))
    (got,) = CompiledBatch(function)(values)
    assert np.array_equal(got[:, 0], np.array([float(function(v)) for v in values]))


def test_inputs_of_the_wrong_shape_are_refused() -> None:
    with pytest.raises(ValueError, match="input 1 has shape"):
        CompiledBatch(_every_operation())(np.zeros((4, 3)), np.zeros((3, 2)))
