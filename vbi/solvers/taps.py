"""Output taps: the requested responses formed from the states of a batch at one step."""

from __future__ import annotations

import numpy as np

from .outputs import OutputSpec
from .problem import Problem
from .track_structure import STRUCTURE_KINDS

__all__ = ["OutputTaps", "Recorder"]


class OutputTaps:
    """Evaluates the requested outputs from the states of a batch at one step.

    ``taps(veh, bri, F)`` with ``veh = (y, ẏ, ÿ)`` of the vehicle ``(S, n_dof)`` each,
    ``bri = (q, q̇, q̈)`` modal ``(S, n_modes)`` each and the contact forces ``F``
    ``(S, n_axles)`` returns name → ``(S,)`` (``(S, n_axles)`` for contact forces and
    wheel unloading), in SI units.
    """

    def __init__(self, problem: Problem, specs: tuple[OutputSpec, ...]):
        self.specs = specs
        self.axle_loads = problem.vehicle.axle_loads
        self._veh = {o: [s for s in specs if s.kind == "vehicle" and s.order == o] for o in range(3)}
        self._veh_idx = {o: [s.index for s in ss] for o, ss in self._veh.items() if ss}
        if problem.track is not None:  # (q, q̇, q̈) are the track structure's states
            structure = problem.track_structure
            self._bri = {o: [s for s in specs if s.kind in STRUCTURE_KINDS and s.order == o]
                         for o in range(3)}
            self._bri_phi = {o: structure.output_matrix(ss).toarray() for o, ss in self._bri.items() if ss}
            return
        self._bri = {o: [s for s in specs if s.kind == "bridge" and s.order == o] for o in range(3)}
        # one row per bridge output: φ_m(x) for deflections (and their rates), EI·φ″ or EI·φ‴
        # for moments and shears
        self._bri_phi = {o: np.stack([problem.bridge_modal_values(np.array(s.x), s.quantity) for s in ss],
                                     axis=1)
                         for o, ss in self._bri.items() if ss}

    def __call__(self, veh, bri, F) -> dict[str, np.ndarray]:
        return self.vehicle(veh) | self.bridge(bri) | self.contact(F)

    def vehicle(self, veh) -> dict[str, np.ndarray]:
        """The vehicle outputs from ``(y, ẏ, ÿ)``."""
        out = {}
        for o, idx in self._veh_idx.items():
            values = veh[o][:, idx]
            for c, spec in enumerate(self._veh[o]):
                out[spec.name] = values[:, c]
        return out

    def bridge(self, bri) -> dict[str, np.ndarray]:
        """The bridge outputs from the modal ``(q, q̇, q̈)``."""
        out = {}
        for o, phi in self._bri_phi.items():
            values = bri[o] @ phi
            for c, spec in enumerate(self._bri[o]):
                out[spec.name] = values[:, c]
        return out

    def contact(self, F) -> dict[str, np.ndarray]:
        """Contact forces and wheel unloading from ``F``."""
        out = {}
        for spec in self.specs:
            if spec.kind == "contact":
                out[spec.name] = F
            elif spec.kind == "unloading":
                out[spec.name] = -F / self.axle_loads
        return out


class Recorder:
    """Stores the requested responses at every step, for a batch of S samples.

    With ``keep_modal`` it also keeps the first sample's bridge states ``q`` at every step:
    the modal coordinates, or with a track the track structure's states.
    """

    def __init__(self, problem: Problem, specs: tuple[OutputSpec, ...], n_samples: int,
                 keep_modal: bool = False):
        n1, na = problem.n_steps + 1, problem.vehicle.n_axles
        self.taps = OutputTaps(problem, specs)
        shape = {s.name: (n_samples, n1, na) if s.kind in ("contact", "unloading") else (n_samples, n1)
                 for s in specs}
        self.store = {name: np.zeros(sh) for name, sh in shape.items()}
        n_states = problem.n_modes if problem.track is None else problem.track_structure.n_dof
        self.modal = np.zeros((n1, n_states)) if keep_modal else None

    def record(self, j, veh, bri, F):
        self.record_vehicle(j, veh)
        self.record_bridge(j, bri)
        self.record_contact(j, F)

    def _put(self, j, values):
        for name, value in values.items():
            self.store[name][:, j] = value

    def record_vehicle(self, j, veh):
        self._put(j, self.taps.vehicle(veh))

    def record_bridge(self, j, bri):
        self._put(j, self.taps.bridge(bri))
        if self.modal is not None:
            self.modal[j] = bri[0][0]

    def record_contact(self, j, F):
        self._put(j, self.taps.contact(F))

    def histories(self, squeeze: bool) -> dict[str, np.ndarray]:
        return {name: h[0] if squeeze else h for name, h in self.store.items()}


