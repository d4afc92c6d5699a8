"""Dense ETDM on the paper example, warm (issue 22): what is kept for equal inputs gives the
same result as a cold call, and the result equals a plain re-derivation of the map."""

import numpy as np
import pytest
import scipy.linalg as sla

import vbi
from vbi._memo import ArrayMemo
from vbi.solvers.outputs import parse_outputs
from vbi.stochastic.covariance import irregularity_covariance_factor
from vbi.stochastic.dense import impulse_responses

OUTPUTS = ["bridge_midspan", "bridge_midspan_acc", "body_bounce", "body_bounce_acc", "contact_force"]


def paper_etdm():
    return vbi.etdm(vbi.paper_problem(), None, outputs=OUTPUTS, variant="dense")


@pytest.fixture(scope="module")
def cold_and_warm():
    ArrayMemo.clear_all()
    cold = paper_etdm()
    misses = {id(m): m.misses for m in ArrayMemo._every}
    warm = paper_etdm()  # a new Problem and a new spectrum, as a user calls it again
    return cold, warm, misses


@pytest.mark.filterwarnings("ignore::vbi.ResolutionWarning")
def test_a_warm_call_reuses_the_kept_steps_and_gives_the_cold_result_bit_for_bit(cold_and_warm):
    cold, warm, misses = cold_and_warm
    assert all(m.misses == misses[id(m)] for m in ArrayMemo._every)  # nothing recomputed
    assert sum(m.hits for m in ArrayMemo._every) >= 3  # eigen-solve, R_W table, cov(r) factor
    for name in OUTPUTS:
        assert np.array_equal(cold.mean[name], warm.mean[name])
        assert np.array_equal(cold.std[name], warm.std[name])


def previous_block_toeplitz(blocks):
    """The causal block-Toeplitz matrix as the previous release gathered it (fancy indexing)."""
    n, na, nb = blocks.shape
    padded = np.concatenate([blocks, np.zeros((1, na, nb))])
    lag = np.arange(n)[:, None] - np.arange(n)[None, :]
    lag = np.where(lag >= 0, lag, n)[:, None, :, None]
    out = padded[lag, np.arange(na)[None, :, None, None], np.arange(nb)[None, None, None, :]]
    return out.reshape(n * na, n * nb)


def previous_dense_etdm(problem, U):
    """The previous release's dense ETDM (no tyre damping), step by step as it was written: the
    slow path (a Python loop of fancy-indexed block adds) that the strided views replace."""
    vehicle, n = problem.vehicle, problem.n_steps
    na, N = vehicle.n_axles, problem.n_steps * vehicle.n_axles
    hv = impulse_responses(problem.vehicle_integrator, vehicle.L.T, n)
    gb = [g[:, 0, :] for g in impulse_responses(problem.bridge_integrator, np.ones((1, problem.n_modes)), n)]
    D = previous_block_toeplitz(hv[0][:, :, list(vehicle.wheel_dofs)].transpose(0, 2, 1))
    phi, G = problem.contact_modes[1:], vehicle.axle_loads
    D4, A_bw_G = D.reshape(n, na, n, na), np.zeros((n, na))
    for k in range(n):
        blocks = (phi[k:] * gb[0][k]) @ phi[: n - k].transpose(0, 2, 1)
        D4[np.arange(k, n), :, np.arange(n - k), :] += blocks
        A_bw_G[k:] += blocks @ G
    D[np.diag_indices(N)] += np.tile(1.0 / problem.axle_stiffness, n)
    diag_inv = np.linalg.inv(D4[np.arange(n), :, np.arange(n), :])
    for j in range(n):
        D4[j] = np.tensordot(diag_inv[j], D4[j], axes=(1, 0))

    def solve(cols):
        scaled = np.einsum("jab,jbq->jaq", diag_inv, cols.reshape(n, na, -1))
        return sla.solve_triangular(D, scaled.reshape(N, -1), lower=True, unit_diagonal=True,
                                    check_finite=False)

    B, Z = solve(-A_bw_G.reshape(-1))[:, 0], solve(U)
    mean, std = {}, {}
    for spec in parse_outputs(problem, OUTPUTS):
        if spec.kind == "contact":
            mean[spec.name], std[spec.name] = B.reshape(n, na), np.sqrt((Z.reshape(n, na, -1) ** 2).sum(-1))
            continue
        if spec.kind == "vehicle":
            rows, gravity = previous_block_toeplitz(hv[spec.order][:, :, spec.index][:, None, :]), 0.0
        else:
            weights = gb[spec.order] * problem.bridge_modal_values(np.array(spec.x), spec.quantity)
            P = (phi.reshape(N, -1) @ weights.T).reshape(n, na, n)
            lag = np.arange(n)[:, None] - np.arange(n)[None, :]
            rows = P[np.arange(n)[None, :], :, np.clip(lag, 0, None)]
            rows[lag < 0] = 0.0
            rows = -rows.reshape(n, N)
            gravity = rows @ np.tile(G, n)
        Y = rows @ Z
        mean[spec.name], std[spec.name] = rows @ B + gravity, np.sqrt(np.einsum("jq,jq->j", Y, Y))
    return mean, std


def worst(got, ref):
    return np.max(np.abs(got - ref)) / np.max(np.abs(ref))


@pytest.mark.filterwarnings("ignore::vbi.ResolutionWarning")
def test_the_paper_example_equals_the_previous_release_to_1e_12(cold_and_warm):
    """The previous code, as a slow path in the test, on a fresh factor of cov(r) (the kept
    one is the cold one, above): mean and std within 1e-12 of each peak (measured: equal,
    the faster assembly does the same arithmetic)."""
    _, warm, _ = cold_and_warm
    problem = vbi.paper_problem()
    ArrayMemo.clear_all()
    U = irregularity_covariance_factor(problem, vbi.Irregularity(), 1e-12)
    mean, std = previous_dense_etdm(problem, U)
    for name in OUTPUTS:
        assert worst(warm.mean[name][1:], mean[name]) <= 1e-12, name
        assert worst(warm.std[name][1:], std[name]) <= 1e-12, name


def causal_lag_blocks(kernel, left, right):
    """(n, a, n, b) with block (j, p) = Σ_m left[j, a, m] kernel[j − p, m] right[p, b, m] for
    j ≥ p, 0 above: one column of blocks at a time, plainly."""
    n = kernel.shape[0]
    out = np.zeros((n, left.shape[1], n, right.shape[1]))
    for p in range(n):
        out[p:, :, p, :] = (left[p:] * kernel[: n - p, None, :]) @ right[p].T
    return out


@pytest.mark.filterwarnings("ignore::vbi.ResolutionWarning")
def test_the_paper_example_equals_a_plain_rederivation_of_the_map(cold_and_warm):
    """An independent arithmetic: D = A_v,w + A_b,w + I/k assembled block column by block
    column and solved by plain block forward substitution, the rows formed the same way.
    Measured (relative to each peak): body outputs ≤ 1.2e-13, deck deflection 1.4e-12 (std),
    deck acceleration 1.9e-11 (mean), contact forces 3.2e-11 (mean) and 1.2e-11 (std) —
    rounding in another order, amplified where Δt = 0.02 s does not resolve the output (the
    ResolutionWarning's deck accelerations and contact forces); bound 1e-10.
    """
    _, warm, _ = cold_and_warm
    problem = vbi.paper_problem()
    vehicle, n = problem.vehicle, problem.n_steps
    na, N = vehicle.n_axles, problem.n_steps * vehicle.n_axles
    hv = impulse_responses(problem.vehicle_integrator, vehicle.L.T, n)  # (lag, source b, dof)
    gb = [g[:, 0, :] for g in impulse_responses(problem.bridge_integrator, np.ones((1, problem.n_modes)), n)]
    phi = problem.contact_modes[1:]  # (n, na, m)
    wheel = list(vehicle.wheel_dofs)
    one, eye = np.ones((n, 1, 1)), np.eye(na)[None].repeat(n, 0)
    D = np.zeros((n, na, n, na))
    for a in range(na):  # A_v,w: wheel a's response to a unit force on wheel b, lag j − p
        D[:, a] = causal_lag_blocks(hv[0][:, :, wheel[a]], one, eye)[:, 0]
    A_bw = causal_lag_blocks(gb[0], phi, phi)
    D = (D + A_bw).reshape(N, N) + np.diag(np.tile(1.0 / problem.axle_stiffness, n))
    G = np.tile(vehicle.axle_loads, n)
    U = irregularity_covariance_factor(problem, vbi.Irregularity(), 1e-12)
    rhs = np.column_stack([-A_bw.reshape(N, N) @ G, U]).reshape(n, na, -1)
    D4, solved = D.reshape(n, na, n, na), np.zeros_like(rhs)
    for j in range(n):  # block forward substitution: D is block lower triangular (causality)
        known = np.tensordot(D4[j, :, :j], solved[:j], axes=([1, 2], [0, 1]))
        solved[j] = np.linalg.solve(D4[j, :, j], rhs[j] - known)
    solved = solved.reshape(N, -1)
    B, Z = solved[:, 0], solved[:, 1:]
    errors = {}
    for spec in parse_outputs(problem, OUTPUTS):
        if spec.kind == "contact":
            mean, rows = B.reshape(n, na), None
            std = np.sqrt((Z.reshape(n, na, -1) ** 2).sum(-1))
        elif spec.kind == "vehicle":
            rows = causal_lag_blocks(hv[spec.order][:, :, spec.index], one, eye).reshape(n, N)
        else:
            phi_x = problem.bridge_modal_values(np.array(spec.x), spec.quantity)
            rows = -causal_lag_blocks(gb[spec.order], np.broadcast_to(phi_x, (n, 1, phi_x.size)), phi)
            rows = rows.reshape(n, N)
        if rows is not None:
            mean = rows @ (B + G) if spec.kind == "bridge" else rows @ B  # rows = −R; deck: −(G + F)
            std = np.sqrt(((rows @ Z) ** 2).sum(-1))
        errors[spec.name] = worst(warm.mean[spec.name][1:], mean), worst(warm.std[spec.name][1:], std)
    assert all(e_mean <= 1e-10 and e_std <= 1e-10 for e_mean, e_std in errors.values()), errors
