"""The covariance of the definition, for tests: each output's map from the irregularity at the
contact points, built by the engine itself from unit irregularities, pushed through the
irregularity's covariance factor (cov(r̃) from R_W by its pivoted Cholesky factor)."""

import numpy as np

from vbi.solvers.linear import march
from vbi.solvers.outputs import parse_outputs
from vbi.solvers.taps import OutputTaps
from vbi.stochastic.covariance import irregularity_covariance_factor


def map_by_definition(problem, names):
    """Each output's map from r̃ (t_1 … t_n, every axle) by the problem's own engine: one unit
    irregularity per (t_p, axle b), all marched as one batch. name → (n + 1, N) or
    (n + 1, n_axles, N)."""
    n, na = problem.n_steps, problem.vehicle.n_axles
    specs = parse_outputs(problem, names)
    taps = OutputTaps(problem, specs)
    history = {s.name: [] for s in specs}

    def observe(j, vehicle, structure, F):
        for name, value in taps(vehicle, structure, F).items():
            history[name].append(np.array(value))

    unit = np.zeros((n * na, na))

    def excitation(j):
        unit[:] = 0.0
        unit[(j - 1) * na + np.arange(na), np.arange(na)] = 1.0
        return unit

    march(problem, excitation, n * na, observe, gravity=False)
    out = {}
    for name in names:
        A = np.stack(history[name])
        out[name] = A.transpose(0, 2, 1) if A.ndim == 3 else A
    return out


def std_by_definition(problem, spectrum, names, rtol=1e-14):
    """name → the std of each output by the definition: sqrt(diag(M cov(r̃) Mᵀ)), M from
    :func:`map_by_definition`, cov(r̃) = U Uᵀ to ``rtol``."""
    U = irregularity_covariance_factor(problem, spectrum, rtol=rtol)
    maps = map_by_definition(problem, names)
    return {name: np.sqrt(((M @ U) ** 2).sum(axis=-1)) for name, M in maps.items()}
