"""The time-stepping core: LU kernels, the Rosenbrock-W tableaus and the Jacobian blocks."""

from __future__ import annotations

import numpy as np
import pytest

from tramdyn.sim.integrate import (
    C_RHS,
    N_COUNTERS,
    allocate_blocks,
    factor_blocks,
    invert_in_place,
    lu_factor,
    lu_solve,
    rosenbrock_tableau,
    solve_blocks,
    update_blocks,
)


@pytest.mark.parametrize("n", [1, 3, 8, 24])
def test_lu_solve_matches_numpy_with_pivoting(n):
    rng = np.random.default_rng(n)
    matrix = rng.normal(size=(n, n))
    if n > 1:
        matrix[0, 0] = 0.0  # forces a row swap
    rhs = rng.normal(size=n)
    lu = matrix.copy()
    pivots = np.zeros(n, dtype=np.int64)
    assert lu_factor(lu, n, pivots)
    x = rhs.copy()
    lu_solve(lu, n, pivots, x)
    np.testing.assert_allclose(x, np.linalg.solve(matrix, rhs), rtol=1e-10, atol=1e-12)


@pytest.mark.parametrize("n", [1, 3, 8, 24])
def test_gauss_jordan_inverse_matches_numpy_with_pivoting(n):
    rng = np.random.default_rng(n + 100)
    matrix = rng.normal(size=(n, n))
    if n > 1:
        matrix[0, 0] = 0.0  # forces a row swap
    work = np.zeros((n + 2, n + 2))  # a block padded like the per-axle storage
    work[:n, :n] = matrix
    assert invert_in_place(work, n, np.zeros(n + 2, dtype=np.int64))
    np.testing.assert_allclose(work[:n, :n], np.linalg.inv(matrix), rtol=1e-9, atol=1e-11)
    singular = np.array([[1.0, 2.0], [2.0, 4.0]])
    assert not invert_in_place(singular, 2, np.zeros(2, dtype=np.int64))


def test_lu_factor_reports_a_singular_matrix():
    matrix = np.array([[1.0, 2.0], [2.0, 4.0]])
    assert not lu_factor(matrix, 2, np.zeros(2, dtype=np.int64))


def _rosenbrock_step(f, y, h, w, tableau):
    """One step of the transformed Rosenbrock-W scheme, in plain numpy (dense W)."""
    a, c, m, _, gamma = tableau
    matrix = np.eye(y.size) - gamma * h * w
    stages = []
    for i in range(m.size):
        point = y + sum(a[i, j] * stages[j] for j in range(i))
        rhs = gamma * h * f(point) + sum(c[i, j] * stages[j] for j in range(i))
        stages.append(np.linalg.solve(matrix, rhs))
    return y + sum(m[j] * stages[j] for j in range(m.size))


def _oscillator(y):
    """A nonlinear, mildly stiff test problem (damped Duffing-like oscillator + a decay)."""
    return np.array([y[1], -4.0 * y[0] - 0.5 * y[1] - y[0] ** 3, -20.0 * (y[2] - np.sin(y[0]))])


def _jacobian(y):
    return np.array(
        [[0.0, 1.0, 0.0], [-4.0 - 3.0 * y[0] ** 2, -0.5, 0.0], [20.0 * np.cos(y[0]), 0.0, -20.0]]
    )


@pytest.mark.parametrize(("name", "order"), [("ros2", 2), ("ros34pw2", 3)])
@pytest.mark.parametrize("w_kind", ["exact", "zero", "wrong"])
def test_rosenbrock_w_order_holds_for_any_w(name, order, w_kind):
    """A W-method keeps its order with any W: exact Jacobian, none, or a wrong matrix."""
    tableau = rosenbrock_tableau(name)
    rng = np.random.default_rng(7)
    wrong = rng.normal(scale=3.0, size=(3, 3))
    y0 = np.array([1.0, 0.0, 0.2])
    end = 1.0

    def solve(steps):
        y = y0.copy()
        h = end / steps
        for _ in range(steps):
            w = {"exact": _jacobian(y), "zero": np.zeros((3, 3)), "wrong": wrong}[w_kind]
            y = _rosenbrock_step(_oscillator, y, h, w, tableau)
        return y

    reference = solve(4096)
    errors = [np.linalg.norm(solve(n) - reference) for n in (32, 64, 128)]
    observed = np.log2(errors[0] / errors[1]), np.log2(errors[1] / errors[2])
    assert min(observed) > order - 0.3, observed
    assert max(observed) < order + 0.7, observed


@pytest.mark.parametrize("name", ["ros2", "ros34pw2"])
def test_rosenbrock_methods_are_l_stable(name):
    """Stability function: |R(z)| <= 1 on the left half plane and R(-inf) = 0."""
    tableau = rosenbrock_tableau(name)

    def amplification(z):
        return _rosenbrock_step(lambda y: z * y, np.array([1.0 + 0j]), 1.0,
                                np.array([[z]]), tableau)[0]

    for z in [-0.1, -1.0, -10.0, -1e3, 0.5j, 2j, 20j, -1 + 5j, -50 + 1j]:
        assert abs(amplification(complex(z))) <= 1.0 + 1e-12, z
    assert abs(amplification(complex(-1e9))) < 1e-6


def test_solve_blocks_inverts_only_the_block_rows():
    rng = np.random.default_rng(3)
    n_state = 10
    index = np.array([[1, 4, 7, -1], [2, 3, 8, 9]])
    blocks = allocate_blocks(index, n_state, 2)
    matrices = [rng.normal(size=(3, 3)) + 4 * np.eye(3), rng.normal(size=(4, 4)) + 4 * np.eye(4)]
    inverses = blocks[10]
    for b, matrix in enumerate(matrices):
        size = matrix.shape[0]
        inverses[b, :size, :size] = np.linalg.inv(matrix).T  # stored transposed
        blocks[4][b] = True
    vector = rng.normal(size=n_state)
    expected = vector.copy()
    expected[[1, 4, 7]] = np.linalg.solve(matrices[0], vector[[1, 4, 7]])
    expected[[2, 3, 8, 9]] = np.linalg.solve(matrices[1], vector[[2, 3, 8, 9]])
    solve_blocks(blocks, vector)
    np.testing.assert_allclose(vector, expected, rtol=1e-12)


def test_solve_blocks_with_a_position_column_matches_a_dense_solve():
    """(I − γ h W) u = r with W = the blocks plus a column of the vehicle position (its own
    row zero, prototype of issue 19): the dense solve of that matrix."""
    rng = np.random.default_rng(5)
    n_state, position = 10, 0
    index = np.array([[1, 4, 7, -1], [2, 3, 8, 9]])
    blocks = allocate_blocks(index, n_state, 2, speed_index=5, gauss_jordan=True,
                             position_index=position)
    gamma_h = 0.01
    jacobian = [rng.normal(size=(3, 3)) * 50, rng.normal(size=(4, 4)) * 50]
    column = [rng.normal(size=3) * 1e3, rng.normal(size=4) * 1e3]
    for b in range(2):
        size = jacobian[b].shape[0]
        blocks[19][b, :size, :size] = jacobian[b]
        blocks[26][b, :size] = column[b] * 1e-5  # the raw change for a step of 1e-5
    blocks[27][0] = 1e-5
    blocks[21][0] = 1.0  # speed step; the speed column stays zero
    factor_blocks(gamma_h, blocks, np.zeros(N_COUNTERS, dtype=np.int64))
    dense = np.eye(n_state)
    for b, rows in enumerate(([1, 4, 7], [2, 3, 8, 9])):
        dense[np.ix_(rows, rows)] -= gamma_h * jacobian[b]
        dense[rows, position] -= gamma_h * column[b]
    vector = rng.normal(size=n_state)
    expected = np.linalg.solve(dense, vector)
    solve_blocks(blocks, vector)
    np.testing.assert_allclose(vector, expected, rtol=1e-10, atol=1e-12)


def test_allocate_blocks_checks_the_padding():
    with pytest.raises(ValueError, match="padded"):
        allocate_blocks(np.array([[1, -1, 2]]), 4, 2)


def test_jacobian_blocks_match_a_dense_finite_difference_jacobian(module_a_edcs):
    """The per-axle blocks (all axles perturbed at once) equal the matching entries of the
    full Jacobian: axles are not coupled to each other directly."""
    sim, state = module_a_edcs
    index = sim.jacobian_blocks()
    n = sim.n_state
    blocks = allocate_blocks(index, n, 2 * sim.vehicle.n_axles, sim.index_speed)
    f0, _, _ = sim.evaluate(state)
    counters = np.zeros(N_COUNTERS, dtype=np.int64)
    gamma_dt = 1e-4
    update_blocks(0.0, state, f0, gamma_dt, sim._args, blocks, counters, sim.evaluate(state)[1])
    assert counters[C_RHS] == index.shape[1] + 1  # one per local coordinate, one for the speed
    for b, rows in enumerate(index):
        rows = rows[rows >= 0]
        dense = np.zeros((rows.size, rows.size))
        for k, column in enumerate(rows):
            step = 1e-7 * max(abs(state[column]), 1e-2)
            shifted = state.copy()
            shifted[column] += step
            dense[:, k] = (sim.evaluate(shifted)[0][rows] - f0[rows]) / step
        inverse = blocks[10][b, : rows.size, : rows.size].T
        jacobian = (np.eye(rows.size) - np.linalg.inv(inverse)) / gamma_dt
        # equal up to the cross-axle terms (the vehicle's acceleration, shared by all bodies)
        # and finite-difference noise, measured against the largest entry of each row
        scale = np.abs(dense).max(axis=1, keepdims=True) + 1e-30
        assert np.abs(jacobian - dense).max() > 0.0  # not trivially the same computation
        np.testing.assert_array_less(np.abs(jacobian - dense) / scale, 1e-2)
        assert np.median(np.abs(jacobian - dense) / scale) < 1e-6


@pytest.fixture(scope="module")
def module_a_edcs():
    from tramdyn.scenarios.build import build_simulation
    from tramdyn.scenarios.schema import load_scenario

    sim = build_simulation(load_scenario("edcs", ["vehicle.name=module-a", "duration=0.1"]))
    state = sim.equilibrium()
    state[6 * sim.vehicle.n_bodies + 6 * int(sim.vehicle.axle_body[0]) + 1] = 0.01  # moving
    return sim, state
