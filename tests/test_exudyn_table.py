"""The contact tables' lookup recorded for Exudyn (SymbolicOps.table, a balanced
IfThenElse tree over the grid cells) is numpy.interp on the grid, constant beyond its
ends, for any number of grid points (railmbs.model.tables).

Away from the grid points the arithmetic is the numpy lookup's own (equal to the last
bit); at a grid point the tree may pick the neighbouring cell, whose line meets the
same value up to rounding: tolerance 1e-12 of the column's largest value.
"""

import numpy as np
import pytest

from railmbs.engines.exudyn.symbolic import SymbolicOps, esym
from railmbs.model.tables import Column, uniform_table


@pytest.mark.parametrize("n", [2, 3, 7, 64, 512])
def test_valid_symbolic_table_is_interp_on_the_grid(n):
    rng = np.random.default_rng(n)
    grid = np.linspace(-0.015, 0.015, n)
    values = rng.normal(size=n) * 1e-3
    column = Column.of(grid, values)
    var = esym.Real(f"x_table_test_{n}", 0.0)
    expr = SymbolicOps.raw(SymbolicOps.table(SymbolicOps.wrap(var), column))
    points = np.concatenate([np.linspace(-0.02, 0.02, 1601), grid,
                             np.nextafter(grid, 1.0), np.nextafter(grid, -1.0)])
    got = []
    for x in points:
        var.SetValue(float(x))
        got.append(expr.Evaluate())
    scale = np.max(np.abs(values))
    np.testing.assert_allclose(got, np.interp(points, grid, values), rtol=0.0,
                               atol=1e-12 * scale)
    off_grid = np.abs(points[:, None] - grid[None, :]).min(axis=1) > 1e-9
    assert np.array_equal(np.array(got)[off_grid], uniform_table(points[off_grid], column))
