"""The deterministic part of a crossing: the smooth deck under gravity, by the direct solver.

Dense ETDM's explicit map ``F = A r + B`` (Eqs. 45–46) assumes the paper's zero start, so
its ``B = −A A_b,w G`` is the response to the axle loads applied from t_1 on. From the
static equilibrium (``start="static"``) the response to the irregularity is the same
linear map — the fluctuating part starts from a zero state — and only the deterministic
part changes: it is the crossing of the smooth deck from the static state, which this run
gives (contact forces and outputs at t_0 … t_n, t_0 the static state itself). It is the
same run as marching ETDM's mean.
"""

from __future__ import annotations

import numpy as np

from ..solvers.linear import march
from ..solvers.outputs import OutputSpec
from ..solvers.problem import Problem
from ..solvers.taps import OutputTaps

__all__ = ["SmoothRun"]


class SmoothRun:
    """Contact forces and outputs of ``problem`` on a smooth deck, gravity on.

    Parameters
    ----------
    problem : Problem
        A linear problem (any start; with or without a track).
    specs : tuple of OutputSpec
        Outputs recorded (contact forces and wheel unloading are :attr:`forces` itself).

    Attributes
    ----------
    forces : (n + 1, n_axles) ndarray
        Contact forces at t_0 … t_n, N (positive in compression).
    """

    def __init__(self, problem: Problem, specs: tuple[OutputSpec, ...]):
        self.problem = problem
        n1, na = problem.n_steps + 1, problem.vehicle.n_axles
        self.forces = np.zeros((n1, na))
        self._values = self._run([s for s in specs if s.kind not in ("contact", "unloading")], True)

    def _run(self, specs: list[OutputSpec], keep_forces: bool) -> dict[str, np.ndarray]:
        problem = self.problem
        taps = OutputTaps(problem, tuple(specs))
        values = {s.name: np.zeros(problem.n_steps + 1) for s in specs}

        def observe(j, veh, bri, F):
            if keep_forces:
                self.forces[j] = F[0]
            for name, value in taps(veh, bri, F).items():
                values[name][j] = value[0]

        zero = np.zeros((1, problem.vehicle.n_axles))
        march(problem, lambda j: zero, 1, observe, gravity=True)
        return values

    def value(self, spec: OutputSpec) -> np.ndarray:
        """The history of one (vehicle or structure) output at t_0 … t_n.

        Parameters
        ----------
        spec : OutputSpec
            The output; one not recorded at construction costs one more run.

        Returns
        -------
        (n + 1,) ndarray
            In the output's SI unit.

        Raises
        ------
        ValueError
            For contact forces and wheel unloading (use :attr:`forces`).
        """
        if spec.kind in ("contact", "unloading"):
            raise ValueError("contact forces and wheel unloading are SmoothRun.forces")
        if spec.name not in self._values:
            self._values |= self._run([spec], False)
        return self._values[spec.name]
