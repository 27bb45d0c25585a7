"""Time stepping in numba with a fixed step: a linearly implicit Rosenbrock-W method or
classical RK4, and the Jacobian blocks and their factorisation that the error-controlled
methods of :mod:`tramdyn.sim.adaptive` (the default) share.

Why a Rosenbrock-W method. The Jacobian spectrum of the coupled model (``bench/stiffness.py``)
has its fast part on the axles and their drives only: the creep damping of each axle's lateral,
yaw and longitudinal motion and of the wheel spins (real eigenvalues down to about −4500 1/s at
36 km/h, growing as 1/V), the Hertz contact stiffness under the axle (about 2 kHz rad/s,
lightly damped) and the motors' current loops (−1000 to −3000 1/s). Everything else (bogie
frames, carbodies, articulations) is slower than 200 rad/s. Explicit RK4 is stable only to
about 0.6 ms there, so it must take 1/3 ms steps for a frictional energy within 0.1 %.

ROS2 (Verwer, Spee, Blom and Hundsdorfer, SIAM J. Sci. Comput. 20, 1999) treats the stiff part
linearly implicitly with a matrix W that only needs to *approximate* the Jacobian: the method is
of second order for any W (a W-method). We take W block-diagonal, one dense block per axle over
that axle's coordinates, velocities, wheel spins and drive states (about 24 × 24), computed by
forward differences, perturbing the same local coordinate of every axle in one right-hand-side
evaluation (axles are coupled to each other only through slower bodies). The blocks are
inverted once per update (LU with partial pivoting, written out here because numba's LAPACK
wrappers allocate on every call) and reused until ``jacobian_interval`` has passed, an axle's
electric-shaft authority has moved by more than ``AUTHORITY_CHANGE``, or a wheel's torque
reference has come off or gone onto its limit. A W-method stays of its order with a stale W;
only its stability depends on W being close to the Jacobian:

- a reference on its limit has no gain, so blocks taken there miss the stiff electric-shaft
  loop that acts as soon as it comes off; kept until the next update, they let that loop
  grow (tram35, `edcs`, full load: B4 derailed at 7.7 s). Renewing on the change fixes it.
  Blocks taken with the limits lifted (a valid W too) also fixed it but cost accuracy where a
  reference stays on its limit for seconds (B4 at tare: −6 % frictional energy at 0.5 ms);
- renewing when a wheel's number of contact patches changes (tried: about 500 more updates in
  `edcs`) changed the frictional energy by 0.01 %, so it is not done.

W also holds, in the block rows, the column of the vehicle speed (the creepages depend on it
stiffly; without it ROS2 lost an order where the speed changes). The rest of the state
(frames, carbodies, vehicle position and speed, frictional energies) is integrated explicitly
by the same formulas (Heun's method for those components).

One ROS2 step costs two right-hand sides and two block solves. RK4 is kept as ``method="rk4"``:
it is the tight reference of the accuracy checks and the convergence tests. The fixed-step
methods here are selectable (``solver.method`` ros2, ros34pw2, rk4); the default steps with an
error estimate (:mod:`tramdyn.sim.adaptive`).

The loop runs in chunks so that Python can show progress between them; inside a chunk nothing
allocates.
"""

from __future__ import annotations

import math

import numpy as np

from tramdyn.drive.edcs import S_AUTHORITY, edcs_update
from tramdyn.drive.speed_profile import speed_profile_step, standing
from tramdyn.drive.torque_program import A_BASE
from tramdyn.kernel import kernel
from tramdyn.sim.rhs import D_TORQUE_REFERENCE, N_DIAG, rhs

METHOD_RK4 = 0
METHOD_ROSENBROCK = 1
#: solver.method names of the Rosenbrock-W methods (tableaus in :func:`rosenbrock_tableau`)
ROSENBROCK_METHODS = ("ros2", "ros34pw2")
METHODS = ("ros2", "ros34pw2", "rk4")
#: relative forward-difference step of the Jacobian, with a floor for states near zero
JACOBIAN_RELATIVE_STEP = 1e-7
JACOBIAN_STEP_FLOOR = 1e-2
#: a change of an axle's shaft authority beyond this since the last update renews the blocks
#: (the ESCS gain scales with it; the smooth EDCS mode ramps it over many steps)
AUTHORITY_CHANGE = 0.25


def ros34pw2_gamma() -> np.ndarray:
    """The matrix Γ (γ_ij, lower triangular, γ on the diagonal) of ROS34PW2 (Rang and
    Angermann 2005), which the stages and the embedded solution both transform with."""
    gamma = 0.435866521508459
    big_gamma = np.diag(np.full(4, gamma))
    big_gamma[1, 0] = -0.871733043016918
    big_gamma[2, 0] = -0.903380570130441
    big_gamma[2, 1] = 0.0541806723880953
    big_gamma[3, 0] = 0.242123807060953
    big_gamma[3, 1] = -1.22325058390451
    big_gamma[3, 2] = 0.545260255335102
    return big_gamma


def rosenbrock_tableau(name: str) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, float]:
    """(a, C, m, stage time fractions, γ) of a Rosenbrock-W method in transformed variables.

    With u_i the transformed stages (Hairer & Wanner, Solving ODEs II, section IV.7) and
    W ≈ ∂f/∂y, one step is

        (I − γ h W) u_i = γ h f(t + α_i h, y + Σ_j a_ij u_j) + Σ_j C_ij u_j,   y ← y + Σ_j m_j u_j

    so each stage costs one right-hand side and one solve with the same factorised matrix.

    - ``ros2``: Verwer, Spee, Blom and Hundsdorfer (SIAM J. Sci. Comput. 20, 1999), 2 stages,
      order 2 for any W. Its γ solves γ² − 2γ + 1/2 = 0 (L-stable); we take the root
      1 − 1/√2, whose error constant is about 25 times smaller than that of 1 + 1/√2 (chosen in
      the paper for positivity, which we do not need) and which barely damps oscillations at
      ω h < 0.5.
    - ``ros34pw2``: Rang and Angermann (BIT 45, 2005), 4 stages, order 3 for any W,
      stiffly accurate, L-stable; the published α, Γ and b converted here to (a, C, m).

    The term γ_i h² ∂f/∂t of non-autonomous problems is left out: t enters the right-hand
    side only through piecewise-constant driver-torque programs.
    """
    if name == "ros2":
        gamma = 1.0 - 1.0 / math.sqrt(2.0)
        a = np.array([[0.0, 0.0], [1.0 / gamma, 0.0]])
        c = np.array([[0.0, 0.0], [-2.0, 0.0]])
        m = np.array([1.5 / gamma, 0.5 / gamma])
        return a, c, m, np.array([0.0, 1.0]), gamma
    if name == "ros34pw2":
        gamma = 0.435866521508459
        alpha = np.zeros((4, 4))
        alpha[1, 0] = 0.871733043016918
        alpha[2, 0] = 0.844570600153694
        alpha[2, 1] = -0.112990642364842
        alpha[3, 2] = 1.0
        big_gamma = ros34pw2_gamma()
        b = np.array([0.242123807060953, -1.22325058390451, 1.54526025533510, 0.435866521508459])
        inverse = np.linalg.inv(big_gamma)
        a = alpha @ inverse
        c = np.tril(np.eye(4) - gamma * inverse, -1)
        m = b @ inverse
        return a, c, m, alpha.sum(axis=1), gamma
    raise ValueError(f"unknown Rosenbrock method {name!r}")


# counters of the run (int64 array)
C_RHS = 0  #: right-hand-side evaluations
C_JACOBIANS = 1  #: Jacobian block updates
C_FACTOR_FAILURES = 2  #: singular blocks (the step falls back to explicit for that block)
C_FACTORIZATIONS = 3  #: factorisations of I − γ h W (a new Jacobian or a new step size)
C_ACCEPTED = 4  #: accepted steps (adaptive)
C_REJECTED = 5  #: rejected steps (adaptive: error estimate above the tolerance)
C_LANDINGS = 6  #: steps shortened to end on a record instant, a discontinuity or a chunk end
C_EDCS_REDOS = 7  #: steps redone to end on an EDCS sample where the authority moved
N_COUNTERS = 8


@kernel(inline=True)
def _pivot_row(matrix, n, k, pivots):
    """Partial pivoting at column k of ``matrix[:n, :n]``: the row of the largest entry on or
    below the diagonal swapped into row k, its index into ``pivots[k]``.

    Returns False for a zero pivot (a singular matrix).
    """
    best = k
    largest = abs(matrix[k, k])
    for i in range(k + 1, n):
        if abs(matrix[i, k]) > largest:
            largest = abs(matrix[i, k])
            best = i
    pivots[k] = best
    if largest == 0.0:
        return False
    if best != k:
        for j in range(n):
            swap = matrix[k, j]
            matrix[k, j] = matrix[best, j]
            matrix[best, j] = swap
    return True


@kernel
def lu_factor(matrix, n, pivots):
    """LU factorisation with partial pivoting of ``matrix[:n, :n]`` in place.

    Returns False for a singular matrix (a zero pivot).
    """
    for k in range(n):
        if not _pivot_row(matrix, n, k, pivots):
            return False
        inverse = 1.0 / matrix[k, k]
        for i in range(k + 1, n):
            factor = matrix[i, k] * inverse
            matrix[i, k] = factor
            if factor != 0.0:
                for j in range(k + 1, n):
                    matrix[i, j] -= factor * matrix[k, j]
    return True


@kernel
def invert_in_place(matrix, n, pivots):
    """``matrix[:n, :n]`` ← its inverse, by Gauss-Jordan elimination with partial pivoting.

    Returns False for a singular matrix (a zero pivot; the matrix is then left part-reduced).
    """
    for k in range(n):
        if not _pivot_row(matrix, n, k, pivots):
            return False
        inverse = 1.0 / matrix[k, k]
        matrix[k, k] = 1.0
        for j in range(n):
            matrix[k, j] *= inverse
        for i in range(n):
            if i != k:
                factor = matrix[i, k]
                if factor != 0.0:
                    matrix[i, k] = 0.0
                    for j in range(n):
                        matrix[i, j] -= factor * matrix[k, j]
    # the row swaps of the elimination are column swaps of the inverse, in reverse order
    for k in range(n - 1, -1, -1):
        p = pivots[k]
        if p != k:
            for i in range(n):
                swap = matrix[i, k]
                matrix[i, k] = matrix[i, p]
                matrix[i, p] = swap
    return True


@kernel
def lu_solve(lu, n, pivots, x):
    """Solve (LU) x = b in place (``x`` holds b on entry), with the pivots of :func:`lu_factor`."""
    for k in range(n):
        p = pivots[k]
        if p != k:
            swap = x[k]
            x[k] = x[p]
            x[p] = swap
    for i in range(n):
        total = x[i]
        for j in range(i):
            total -= lu[i, j] * x[j]
        x[i] = total
    for i in range(n - 1, -1, -1):
        total = x[i]
        for j in range(i + 1, n):
            total -= lu[i, j] * x[j]
        x[i] = total / lu[i, i]


@kernel(inline=True)
def compute_jacobian(t, state, f0, args, blocks, counters, diagnostics0):
    """Forward-difference Jacobian blocks at (t, state), with f0 = f(t, state), kept raw in
    ``blocks`` for :func:`factor_blocks` (which scales them by γ h for a step h and inverts).

    With the speed row on (variable speed, :func:`allocate_blocks`), also the row of the
    vehicle speed: its derivative with respect to each block's states, from the change of
    that block's wheels' longitudinal contact forces (``diagnostics0``: the per-wheel
    diagnostics at (t, state); block b holds the wheels 2b and 2b + 1), and with respect to
    the speed itself. Every body's longitudinal velocity row holds −dV/dt (its frame's
    acceleration, see :mod:`tramdyn.sim.rhs`); that part is taken out of the blocks (its
    derivative is the speed row's, handled exactly by :func:`solve_blocks`), so the blocks
    keep only the rest of those rows.
    """
    block_index, block_size, perturbed, f_perturbed, steps, scratch = (
        blocks[0], blocks[1], blocks[5], blocks[6], blocks[7], blocks[8],
    )
    speed_row_setup, x_row = blocks[16], blocks[17]
    jacobian, speed_difference, speed_change = blocks[19], blocks[20], blocks[21]
    row_change, row_inverse_step = blocks[22], blocks[23]
    n_blocks, width = block_index.shape
    diagnostics = scratch
    speed_row_on = speed_row_setup[0] > 0.0
    speed_index = blocks[12][0]
    for k in range(width):
        for i in range(state.size):
            perturbed[i] = state[i]
        any_column = False
        for b in range(n_blocks):
            if k < block_size[b]:
                index = block_index[b, k]
                step = JACOBIAN_RELATIVE_STEP * max(abs(state[index]), JACOBIAN_STEP_FLOOR)
                # the step actually taken in floating point
                perturbed[index] = state[index] + step
                steps[b] = perturbed[index] - state[index]
                any_column = True
        if not any_column:
            continue
        rhs(t, perturbed, f_perturbed, *args, diagnostics)
        counters[C_RHS] += 1
        frame = f_perturbed[speed_index] - f0[speed_index] if speed_row_on else 0.0
        for b in range(n_blocks):
            if k < block_size[b]:
                inverse_step = 1.0 / steps[b]
                for i in range(block_size[b]):
                    row = block_index[b, i]
                    change = f_perturbed[row] - f0[row]
                    if i == x_row[b]:
                        change += frame  # without the frame's acceleration (see above)
                    jacobian[b, i, k] = change * inverse_step
                if speed_row_on:
                    # the speed's acceleration is the sum of the contact forces over the mass
                    change = 0.0
                    for w in (2 * b, 2 * b + 1):
                        change += diagnostics[w, 0] - diagnostics0[w, 0]
                    row_change[b, k] = change
                    row_inverse_step[b, k] = inverse_step
    # the column of the vehicle speed: the creepages of every wheel depend on it stiffly, and a
    # W without it loses an order where the speed changes (traction, braking: the wheel spins
    # lag the speed by O(dt), -1.8 % in the acceleration at 0.5 ms without it)
    for i in range(state.size):
        perturbed[i] = state[i]
    step = JACOBIAN_RELATIVE_STEP * max(abs(state[speed_index]), JACOBIAN_STEP_FLOOR)
    perturbed[speed_index] = state[speed_index] + step
    speed_change[0] = perturbed[speed_index] - state[speed_index]
    rhs(t, perturbed, f_perturbed, *args, diagnostics)
    counters[C_RHS] += 1
    speed_change[1] = f_perturbed[speed_index] - f0[speed_index] if speed_row_on else 0.0
    for b in range(n_blocks):
        for i in range(block_size[b]):
            row = block_index[b, i]
            speed_difference[b, i] = f_perturbed[row] - f0[row]
    if blocks[25][0] >= 0:
        position_column(t, state, f0, args, blocks, counters)
    counters[C_JACOBIANS] += 1


@kernel
def position_column(t, state, f0, args, blocks, counters):
    """The raw column of the vehicle position s in the block rows (forward difference, one
    RHS), and, after a factorisation, its scaled coupling (γ dt of that factorisation)."""
    block_index, block_size, perturbed, f_perturbed = blocks[0], blocks[1], blocks[5], blocks[6]
    diagnostics = blocks[8]
    position = blocks[25][0]
    for i in range(state.size):
        perturbed[i] = state[i]
    step = JACOBIAN_RELATIVE_STEP * max(abs(state[position]), JACOBIAN_STEP_FLOOR)
    perturbed[position] = state[position] + step
    blocks[27][0] = perturbed[position] - state[position]
    rhs(t, perturbed, f_perturbed, *args, diagnostics)
    counters[C_RHS] += 1
    gamma_dt = blocks[29][0]
    for b in range(block_index.shape[0]):
        for i in range(block_size[b]):
            row = block_index[b, i]
            blocks[26][b, i] = f_perturbed[row] - f0[row]
            blocks[28][b, i] = gamma_dt * blocks[26][b, i] / blocks[27][0]


@kernel
def factor_blocks(gamma_dt, blocks, counters):
    """The inverse of I − γ dt J of every block from the raw blocks of
    :func:`compute_jacobian` (``gamma_dt`` = γ dt), the speed column (and row, with the speed
    row on) scaled by γ dt, and the speed's Schur complement."""
    block_index, block_size, matrices, pivots, ok = (
        blocks[0], blocks[1], blocks[2], blocks[3], blocks[4],
    )
    coupling, speed_row, u_speed, schur, speed_row_setup, x_row = (
        blocks[11], blocks[13], blocks[14], blocks[15], blocks[16], blocks[17],
    )
    jacobian, speed_difference, speed_change = blocks[19], blocks[20], blocks[21]
    row_change, row_inverse_step, gauss_jordan = blocks[22], blocks[23], blocks[24][0] > 0.0
    speed_row_on = speed_row_setup[0] > 0.0
    inverse_mass = speed_row_setup[1]
    n_blocks = block_index.shape[0]
    step = speed_change[0]
    frame = speed_change[1]
    for b in range(n_blocks):
        n = block_size[b]
        for i in range(n):
            for k in range(n):
                matrices[b, i, k] = (1.0 if i == k else 0.0) - gamma_dt * jacobian[b, i, k]
            coupling[b, i] = gamma_dt * speed_difference[b, i] / step
            if i == x_row[b]:
                # the frame's acceleration taken out, and the −1 of eliminating it through the
                # speed's row: (B x)_u = r_u + r_V + (γ dt ∂f̃_u/∂V − 1) x_V
                coupling[b, i] += gamma_dt * frame / step - 1.0
        if speed_row_on:
            for k in range(n):
                speed_row[b, k] = (
                    -gamma_dt * row_change[b, k] * inverse_mass * row_inverse_step[b, k]
                )
    if blocks[25][0] >= 0:
        blocks[29][0] = gamma_dt
        for b in range(n_blocks):
            for i in range(block_size[b]):
                blocks[28][b, i] = gamma_dt * blocks[26][b, i] / blocks[27][0]
    speed_diagonal = 1.0 - gamma_dt * frame / step
    # the explicit inverse of every block: a solve is then one dense matrix-vector product,
    # summed column by column so that the inner loop has no dependency chain and vectorises
    # (row-wise dot products and forward/back substitution are bound by the latency of their
    # running sums: about 3 µs per step on module-a, as much as a right-hand side). It is
    # stored transposed (column j contiguous). The error-controlled methods re-factorise at
    # every change of the step and invert in place by Gauss-Jordan elimination (n³
    # multiply-adds, the inverse of the transposed block); the fixed-step methods keep the LU
    # factorisation followed by n solves (7n³/3; their results stay as they were)
    inverses = blocks[10]
    local = blocks[9]
    for b in range(n_blocks):
        n = block_size[b]
        if gauss_jordan:
            for i in range(n):
                for k in range(n):
                    inverses[b, k, i] = matrices[b, i, k]
            ok[b] = invert_in_place(inverses[b], n, pivots[b])
            if not ok[b]:
                counters[C_FACTOR_FAILURES] += 1
            continue
        ok[b] = lu_factor(matrices[b], n, pivots[b])
        if not ok[b]:
            counters[C_FACTOR_FAILURES] += 1
            continue
        for j in range(n):
            for i in range(n):
                local[i] = 1.0 if i == j else 0.0
            lu_solve(matrices[b], n, pivots[b], local)
            for i in range(n):
                inverses[b, j, i] = local[i]  # stored transposed: column j is contiguous
    if speed_row_on:
        # Schur complement of the speed: u_b = B_b⁻¹ c_b (c_b the coupling column), and
        # δ + Σ_b ρ_b · u_b (ρ_b the speed row over block b, δ its diagonal)
        total = speed_diagonal
        for b in range(n_blocks):
            n = block_size[b]
            for i in range(n):
                u_speed[b, i] = 0.0
            if not ok[b]:
                continue
            for j in range(n):
                for i in range(n):
                    u_speed[b, i] += inverses[b, j, i] * coupling[b, j]
            for i in range(n):
                total += speed_row[b, i] * u_speed[b, i]
        schur[0] = total
    counters[C_FACTORIZATIONS] += 1


@kernel
def update_blocks(t, state, f0, gamma_dt, args, blocks, counters, diagnostics0):
    """Forward-difference Jacobian blocks at (t, state), with f0 = f(t, state), and the
    inverse of I − γ dt J of every block (``gamma_dt`` = γ dt): :func:`compute_jacobian`, then
    :func:`factor_blocks`."""
    compute_jacobian(t, state, f0, args, blocks, counters, diagnostics0)
    factor_blocks(gamma_dt, blocks, counters)


@kernel
def solve_blocks(blocks, vector):
    """vector ← (I − γ dt W)⁻¹ vector.

    W has the axle blocks and, in their rows, the column of the vehicle speed; every other
    row of W is zero, so those components (the speed's among them) stay as they are and the
    speed's enters the block rows through the coupling column.
    """
    block_index, block_size, ok, result, inverses, coupling = (
        blocks[0], blocks[1], blocks[4], blocks[9], blocks[10], blocks[11],
    )
    speed_index = blocks[12][0]
    if blocks[16][0] > 0.0:
        _solve_with_speed_row(blocks, vector, speed_index)
        return
    speed = vector[speed_index]
    position = blocks[25][0]
    r_position = vector[position] if position >= 0 else 0.0
    for b in range(block_index.shape[0]):
        if not ok[b]:
            continue
        n = block_size[b]
        for i in range(n):
            result[i] = 0.0
        for j in range(n):
            x = vector[block_index[b, j]] + coupling[b, j] * speed
            if position >= 0:
                x += blocks[28][b, j] * r_position
            for i in range(n):
                result[i] += inverses[b, j, i] * x
        for i in range(n):
            vector[block_index[b, i]] = result[i]


@kernel
def _solve_with_speed_row(blocks, vector, speed_index):
    """:func:`solve_blocks` with the speed's row: the blocks and the speed form an arrow
    matrix, solved through the speed's Schur complement (:func:`update_blocks`):
    y_b = B_b⁻¹ r_b, x_V = (r_V − Σ ρ_b · y_b) / (δ + Σ ρ_b · u_b), x_b = y_b + u_b x_V."""
    block_index, block_size, ok, result, inverses = (
        blocks[0], blocks[1], blocks[4], blocks[9], blocks[10],
    )
    speed_row, u_speed, schur, x_row, explicit_x = (
        blocks[13], blocks[14], blocks[15], blocks[17], blocks[18],
    )
    r_speed = vector[speed_index]
    right = r_speed
    for b in range(block_index.shape[0]):
        n = block_size[b]
        if ok[b]:
            for i in range(n):
                result[i] = 0.0
            for j in range(n):
                x = vector[block_index[b, j]]
                if j == x_row[b]:
                    x += r_speed
                if blocks[25][0] >= 0:
                    x += blocks[28][b, j] * vector[blocks[25][0]]
                for i in range(n):
                    result[i] += inverses[b, j, i] * x
            for i in range(n):
                vector[block_index[b, i]] = result[i]
        for i in range(n):
            right -= speed_row[b, i] * vector[block_index[b, i]]
    speed = right / schur[0]
    vector[speed_index] = speed
    for b in range(block_index.shape[0]):
        if not ok[b]:
            if x_row[b] >= 0:
                vector[block_index[b, x_row[b]]] += r_speed - speed
            continue
        for i in range(block_size[b]):
            vector[block_index[b, i]] += u_speed[b, i] * speed
    # the longitudinal velocity rows outside the blocks: their −dV/dt part takes the speed's
    # implicit increment instead of its explicit one
    for k in range(explicit_x.size):
        vector[explicit_x[k]] += r_speed - speed


@kernel
def _on_limit(torque_reference, torque_limit):
    """1.0 when a wheel's torque reference [N m] is on its limit, else 0.0."""
    return 1.0 if abs(torque_reference) >= torque_limit else 0.0


@kernel
def drive_loops_changed(axle_authority, authority_at_update, diagnostics, saturated_at_update,
                        torque_limit, check_authority):
    """True when the Jacobian blocks no longer fit the drives' loops: an axle's shaft authority
    moved by more than ``AUTHORITY_CHANGE`` since the last update (looked at with
    ``check_authority``), or a wheel's torque reference came off (or went onto) its limit.

    Coming off the limit switches the electric shaft's loop gain on: renewing then is a matter
    of stability. Renewing on going onto it too keeps W's gain from outliving the shaft's (B4
    at tare, fixed 0.5 ms: −3.9 % frictional energy without it).
    """
    changed = False
    if check_authority:
        for a in range(axle_authority.size):
            if abs(axle_authority[a] - authority_at_update[a]) > AUTHORITY_CHANGE:
                changed = True
    for w in range(diagnostics.shape[0]):
        if _on_limit(diagnostics[w, D_TORQUE_REFERENCE], torque_limit) != (
            saturated_at_update[w]
        ):
            changed = True
    return changed


@kernel
def note_drive_loops(axle_authority, authority_at_update, diagnostics, saturated_at_update,
                     torque_limit):
    """Keep the shaft authorities and the references' limit flags of a Jacobian update (for
    :func:`drive_loops_changed`)."""
    for a in range(axle_authority.size):
        authority_at_update[a] = axle_authority[a]
    for w in range(diagnostics.shape[0]):
        saturated_at_update[w] = _on_limit(diagnostics[w, D_TORQUE_REFERENCE], torque_limit)


@kernel(inline=True)
def rosenbrock_stages(t, h, state, k1, stage, k_stage, diagnostics, args, stage_a, stage_c,
                      stage_time, gamma_h, stages, blocks, counters):
    """The transformed stages u_i of a Rosenbrock-W step of size h into ``stages`` (see
    :func:`rosenbrock_tableau`): (I − γ h W) u_i = γ h f(t + α_i h, y + Σ_j a_ij u_j) +
    Σ_j C_ij u_j, with ``k1`` = f(t, state), ``gamma_h`` = γ h and the factorised blocks.
    ``stage``, ``k_stage`` and ``diagnostics`` receive the stage points' state, derivative and
    diagnostics."""
    n = state.size
    for i in range(stage_a.shape[0]):
        f = k1
        if i > 0:
            for k in range(n):
                point = state[k]
                for j in range(i):
                    point += stage_a[i, j] * stages[j, k]
                stage[k] = point
            rhs(t + stage_time[i] * h, stage, k_stage, *args, diagnostics)
            counters[C_RHS] += 1
            f = k_stage
        u = stages[i]
        for k in range(n):
            value = gamma_h * f[k]
            for j in range(i):
                value += stage_c[i, j] * stages[j, k]
            u[k] = value
        solve_blocks(blocks, u)


@kernel
def derailed(diagnostics, safety, travelled):
    """The derailment criterion after a distance ``travelled`` [m]: True when a wheel's Y/Q
    has stayed above the limit over the distance of ``safety`` (see :func:`run_chunk`)."""
    yq_limit, yq_distance, above, _ = safety
    for w in range(diagnostics.shape[0]):
        vertical = diagnostics[w, 2]
        side = -1.0 if w % 2 == 0 else 1.0  # + when the rail pushes towards the centre
        quotient = side * diagnostics[w, 1] / vertical if vertical > 1.0 else 0.0
        if quotient > yq_limit:
            above[w] += travelled
            if above[w] >= yq_distance:
                return True
        else:
            above[w] = 0.0
    return False


@kernel
def record(row, t, state, diagnostics, bogie_authority, records, driver_state,
           recorded_driver):
    """One record into row ``row`` of ``records`` = (time, state, diagnostics, authority,
    driver) (:class:`tramdyn.sim.records.RecordBuffer`); the driver's state entries
    ``recorded_driver``."""
    record_time, record_state, record_diag, record_authority, record_driver = records
    record_time[row] = t
    for k in range(state.size):
        record_state[row, k] = state[k]
    for w in range(diagnostics.shape[0]):
        for c in range(N_DIAG):
            record_diag[row, w, c] = diagnostics[w, c]
    for b in range(bogie_authority.size):
        record_authority[row, b] = bogie_authority[b]
    for c in range(recorded_driver.size):
        record_driver[row, c] = driver_state[recorded_driver[c]]


@kernel
def _driver_step(t, dt, state, driver):
    """The speed-profile driver at a fixed step's start: it sets the torque program's torque,
    held over the step; standing at a stop, every velocity (bodies, spins, the speed) is set
    to zero once and held so (:func:`run_chunk` does not step the state while at_rest is
    set)."""
    (_, index_s, index_speed, driver_params, limit_s, limit_v, stop_s, stop_dwell,
     driver_state, stop_times, program, at_rest, velocity_start) = driver
    program[A_BASE] = speed_profile_step(
        t, dt, state[index_s], state[index_speed], driver_params, limit_s, limit_v, stop_s,
        stop_dwell, driver_state, stop_times,
    )
    rest = standing(driver_state, stop_dwell)
    if rest > 0.0 and at_rest[0] == 0.0:
        for k in range(velocity_start, index_s):
            state[k] = 0.0
        state[index_speed] = 0.0
    at_rest[0] = rest


@kernel(inline=True)
def _edcs_step(t, dt, state, k1, args, diagnostics, counters, edcs, wheel_speed,
               torque_request, bogie_authority):
    """The EDCS logic at a fixed step's start, on the ESCS's torque requests and the wheel
    speeds of that state; k1 re-evaluated when a bogie's authority moved.

    Returns whether it moved.
    """
    (edcs_params, edcs_state, edcs_ring, event_time, event_bogie, event_kind, event_count,
     trailing_wheels, axle_bogie_index, axle_authority) = edcs
    edcs_update(
        t, dt, torque_request, wheel_speed, trailing_wheels, edcs_params, edcs_state, edcs_ring,
        event_time, event_bogie, event_kind, event_count, axle_bogie_index, axle_authority,
    )
    # bogie by bogie (bogie_authority holds the authorities k1 was evaluated with): a sum over
    # the axles missed two bogies ramping in opposite directions at once (one shaft switching
    # on while another switches off, both at 10 1/s), which left k1 from the old authorities;
    # W renewed on such a step then differenced f(new) against f(old), whose O(1/step)
    # columns blew the drive currents up within a step (line, tram35, edcs: "derailment" at
    # t = 146.5 s with B1 on and B4 off, seeds 5 and 10)
    moved = False
    for b in range(bogie_authority.size):
        if edcs_state[b, S_AUTHORITY] != bogie_authority[b]:
            moved = True
        bogie_authority[b] = edcs_state[b, S_AUTHORITY]
    if moved:  # the authority moved: the step starts from the new one
        rhs(t, state, k1, *args, diagnostics)
        counters[C_RHS] += 1
    return moved


@kernel(inline=True)
def _start_of_step(
    t, state, dt, k1, args, diagnostics, counters, edcs_on, edcs, wheel_speed, torque_request,
    bogie_authority, safety, driver,
):
    """The driver's speed profile, f(t, state) into k1, the derailment check and the EDCS logic
    of one step.

    Returns (status, authority_changed).
    """
    if driver[0]:
        _driver_step(t, dt, state, driver)
    status = rhs(t, state, k1, *args, diagnostics)
    counters[C_RHS] += 1
    if status != 0:
        return status, False
    if derailed(diagnostics, safety, abs(state[safety[3]]) * dt):
        return 3, False
    changed = False
    if edcs_on:
        changed = _edcs_step(t, dt, state, k1, args, diagnostics, counters, edcs, wheel_speed,
                             torque_request, bogie_authority)
    return 0, changed


@kernel(inline=True)
def _rosenbrock_step(t, dt, state, k1, k2, stage, diagnostics, args, blocks, jacobian,
                     tableau, axle_authority, authority_changed, counters):
    """One fixed Rosenbrock-W step from (t, state), k1 = f(t, state), in place; the blocks
    renewed first when due (every ``jacobian[0]`` steps, or the drives' loops changed).

    Returns whether the new state is finite.
    """
    refresh_every, since_update, authority_at_update, saturated_at_update, torque_limit = jacobian
    stage_a, stage_c, stage_m, stage_time, gamma, stages = tableau
    n = state.size
    refresh = since_update[0] >= refresh_every
    if drive_loops_changed(axle_authority, authority_at_update, diagnostics,
                           saturated_at_update, torque_limit, authority_changed):
        refresh = True
    if refresh:
        note_drive_loops(axle_authority, authority_at_update, diagnostics, saturated_at_update,
                         torque_limit)
        update_blocks(t, state, k1, gamma * dt, args, blocks, counters, diagnostics)
        since_update[0] = 0
    since_update[0] += 1
    rosenbrock_stages(t, dt, state, k1, stage, k2, diagnostics, args, stage_a, stage_c,
                      stage_time, gamma * dt, stages, blocks, counters)
    finite = True
    for k in range(n):
        for j in range(stage_m.size):
            state[k] += stage_m[j] * stages[j, k]
        if not math.isfinite(state[k]):
            finite = False
    return finite


@kernel(inline=True)
def _rk4_step(t, dt, state, k1, k2, k3, k4, stage, args, diagnostics, counters):
    """One classical RK4 step from (t, state), k1 = f(t, state), in place.

    Returns whether the new state is finite.
    """
    n = state.size
    for k in range(n):
        stage[k] = state[k] + 0.5 * dt * k1[k]
    rhs(t + 0.5 * dt, stage, k2, *args, diagnostics)
    for k in range(n):
        stage[k] = state[k] + 0.5 * dt * k2[k]
    rhs(t + 0.5 * dt, stage, k3, *args, diagnostics)
    for k in range(n):
        stage[k] = state[k] + dt * k3[k]
    rhs(t + dt, stage, k4, *args, diagnostics)
    counters[C_RHS] += 3
    finite = True
    for k in range(n):
        state[k] += dt / 6.0 * (k1[k] + 2.0 * k2[k] + 2.0 * k3[k] + k4[k])
        if not math.isfinite(state[k]):
            finite = False
    return finite


@kernel(entry=True)
def run_chunk(
    method, t, state, dt, n_steps, record_every, step_counter,
    record_index, record_time, record_state, record_diag, record_authority,
    args, k1, k2, k3, k4, stage, diagnostics, edcs_on, edcs, wheel_speed, torque_request,
    bogie_authority, safety, blocks, jacobian, tableau, counters, driver, record_driver,
    recorded_driver,
):
    """Advance ``n_steps`` steps of ``method`` from (t, state) in place; record every
    ``record_every``.

    Returns (t, step_counter, record_index, status). Recording happens before a step whose
    global index is a multiple of ``record_every``, so record 0 is the initial state.

    With ``edcs_on`` the switching logic runs once per step, at the step's start, on the torque
    requests of the ESCS (``torque_request``, before the drive's limit) and wheel speeds of
    that state (``edcs`` holds the arguments of
    :func:`tramdyn.drive.edcs.edcs_update` after the two signals); it writes the axles' shaft
    authority, which the right-hand side reads, and is then held over the step.

    ``safety`` = (Y/Q limit, distance [m], per-wheel distance run above it, index of the speed
    in the state): a wheel whose derailment quotient stays above the limit over that distance
    stops the run (status 3).

    ``driver`` = (on, index of s and of the speed in the state, then the arrays of
    :func:`tramdyn.drive.speed_profile.speed_profile_step` from its parameters to the stop
    times, then the torque-program array the right-hand side reads, the at-rest flag (array of
    one) and the index of the first velocity state): with ``on`` the speed-profile driver runs
    once per step, at its start, and sets the program's torque; while it stands at a stop
    (:func:`tramdyn.drive.speed_profile.standing`) the state is held with its velocities zero;
    ``record_driver`` (records × columns) receives its state entries ``recorded_driver``.

    Rosenbrock methods only: ``blocks`` are the Jacobian blocks (:func:`allocate_blocks`),
    ``jacobian`` = (steps between updates, steps since the last update (array of one), shaft
    authority per axle and reference-saturated flag per wheel at the last update, torque
    limit of the references), ``tableau`` = (a, C, m, stage time fractions, γ,
    stage storage (stages × states)) of :func:`rosenbrock_tableau`.
    """
    status = 0
    records = (record_time, record_state, record_diag, record_authority, record_driver)
    for _ in range(n_steps):
        status, authority_changed = _start_of_step(
            t, state, dt, k1, args, diagnostics, counters, edcs_on, edcs, wheel_speed,
            torque_request, bogie_authority, safety, driver,
        )
        if status != 0:
            return t, step_counter, record_index, status
        if step_counter % record_every == 0 and record_index < record_time.size:
            record(record_index, t, state, diagnostics, bogie_authority, records, driver[8],
                   recorded_driver)
            record_index += 1
        if driver[11][0] > 0.0:  # standing at a stop: the state is held
            t += dt
            step_counter += 1
            jacobian[1][0] = jacobian[0]  # the first step after it renews W
            continue
        if method == METHOD_ROSENBROCK:
            finite = _rosenbrock_step(t, dt, state, k1, k2, stage, diagnostics, args, blocks,
                                      jacobian, tableau, edcs[9], authority_changed, counters)
        else:
            finite = _rk4_step(t, dt, state, k1, k2, k3, k4, stage, args, diagnostics, counters)
        t += dt
        step_counter += 1
        if not finite:
            return t, step_counter, record_index, 1
    return t, step_counter, record_index, status


def allocate(n_state: int, n_wheels: int) -> tuple[np.ndarray, ...]:
    """k1..k4, stage and diagnostics work arrays."""
    return (
        np.zeros(n_state),
        np.zeros(n_state),
        np.zeros(n_state),
        np.zeros(n_state),
        np.zeros(n_state),
        np.zeros((n_wheels, N_DIAG)),
    )


def allocate_blocks(
    block_index: np.ndarray, n_state: int, n_wheels: int, speed_index: int = 0,
    speed_row_mass: float = 0.0, x_velocity_rows: np.ndarray | None = None,
    gauss_jordan: bool = False, position_index: int = -1,
) -> tuple:
    """Work arrays of the Jacobian blocks.

    ``block_index`` (n_blocks, width): the state indices of each block, padded with −1;
    ``speed_index``: the vehicle speed's index in the state (its column is kept, see
    :func:`update_blocks`). ``speed_row_mass`` > 0 [kg] (the vehicle's mass; variable-speed
    runs, block b the axle of wheels 2b, 2b + 1) keeps the speed's row too: the speed is then
    implicit. Without it the speed is integrated explicitly, which is unstable where the
    creep forces' dependence on the speed, Σ f11 / (V M), exceeds about 2 / dt (module-a:
    below about 0.5 m/s at 0.5 ms): braking to a standstill needs it. ``x_velocity_rows``:
    the state indices of every body's longitudinal velocity, whose rows hold −dV/dt (needed
    with the speed row). ``gauss_jordan``: invert the blocks by Gauss-Jordan elimination
    (the error-controlled methods, which re-factorise often) rather than LU and n solves.
    """
    block_index = np.ascontiguousarray(block_index, dtype=np.int64)
    n_blocks, width = block_index.shape
    block_size = (block_index >= 0).sum(axis=1).astype(np.int64)
    if np.any(block_index[:, :1] < 0) and n_blocks:
        raise ValueError("every Jacobian block needs at least one state")
    for b in range(n_blocks):  # the padding comes last
        if np.any(block_index[b, block_size[b]:] >= 0):
            raise ValueError("Jacobian block indices must be padded with -1 at the end")
    # position of each block's longitudinal velocity row (-1: none), and those rows outside
    # every block (only with the speed row)
    x_row = np.full(n_blocks, -1, dtype=np.int64)
    explicit_x = np.zeros(0, dtype=np.int64)
    if speed_row_mass > 0.0:
        if x_velocity_rows is None:
            raise ValueError("the speed row needs the longitudinal velocity rows")
        rows = set(int(r) for r in x_velocity_rows)
        inside = set()
        for b in range(n_blocks):
            for i in range(block_size[b]):
                if int(block_index[b, i]) in rows:
                    x_row[b] = i
                    inside.add(int(block_index[b, i]))
        explicit_x = np.array(sorted(rows - inside), dtype=np.int64)
    return (
        block_index,
        block_size,
        np.zeros((n_blocks, width, width)),
        np.zeros((n_blocks, width), dtype=np.int64),
        np.zeros(n_blocks, dtype=np.bool_),
        np.zeros(n_state),
        np.zeros(n_state),
        np.zeros(max(n_blocks, 1)),
        np.zeros((n_wheels, N_DIAG)),
        np.zeros(max(width, 1)),
        np.zeros((n_blocks, width, width)),
        np.zeros((n_blocks, width)),
        np.array([speed_index], dtype=np.int64),
        np.zeros((n_blocks, width)),  # 13: the speed's row over each block, scaled by γ dt
        np.zeros((n_blocks, width)),  # 14: u_b = B_b⁻¹ c_b
        np.ones(1),  # 15: the speed's Schur complement
        np.array([1.0 if speed_row_mass > 0.0 else 0.0,
                  1.0 / speed_row_mass if speed_row_mass > 0.0 else 0.0]),  # 16
        x_row,  # 17
        explicit_x,  # 18
        np.zeros((n_blocks, width, width)),  # 19: raw Jacobian blocks
        np.zeros((n_blocks, width)),  # 20: f(speed + step) − f in the block rows
        np.array([1.0, 0.0]),  # 21: that speed step, and the speed's own change
        np.zeros((n_blocks, width)),  # 22: the speed row's raw change of the forces
        np.ones((n_blocks, width)),  # 23: 1 / the step of each column
        np.array([1.0 if gauss_jordan else 0.0]),  # 24: invert by Gauss-Jordan
        # the column of the vehicle position s (the rails move under the wheels with s;
        # solver.position_column, tramdyn.sim.adaptive); s's own row of W is zero, so it is a
        # coupling column like the speed's, renewed alone (one RHS) where the rails' slopes step
        np.array([position_index], dtype=np.int64),  # 25: s's index (-1: no column)
        np.zeros((n_blocks, width)),  # 26: f(s + step) − f in the block rows
        np.ones(1),  # 27: that step
        np.zeros((n_blocks, width)),  # 28: the column scaled by γ dt
        np.zeros(1),  # 29: γ dt of the last factorisation
    )
