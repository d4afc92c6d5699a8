"""One vehicle crossing one bridge: the data every solver shares.

:class:`Problem` fixes the scenario of the model specification. The paper's scenario is
the default: at ``t = 0`` the front axle is at the bridge entrance ``x = 0``; axle i is at
``x_i(t) = v t − d_i``; the run lasts until the last axle leaves, ``T = (L + d_max)/v``,
with ``n = round(T/Δt)`` steps; the initial state is zero and the contact forces are
enforced at ``t_1 … t_n`` (``F_0 = 0``, Eqs. 37 and 42 sum from p = 1; every load at
``t_0`` is zero, consistent with the zero start).

Beyond the paper (model specification, "Start"):

* ``approach`` (m): rigid track before the bridge. At ``t = 0`` the front axle is at
  ``x = −approach``, so ``x_i(t) = v t − approach − d_i``, and the run lasts
  ``(approach + L + d_max)/v``. The irregularity field continues over the approach.
* ``taper`` (m): over the first ``taper`` metres of travel ``s = v t`` the irregularity
  seen by every axle is multiplied by the raised-cosine window
  ``w(s) = (1 − cos(π s/taper))/2`` (``w = 1`` beyond). The window is applied to every
  sample in :func:`vbi.simulate` and Monte Carlo and to the covariance in ETDM, so all
  methods see the same input: ``r̃_i(t) = w(v t) r(x_i(t))``.

The integrator is generalised-α with spectral radius ``rho_inf`` at infinite frequency
(1: the paper's average-acceleration Newmark), for vehicle and bridge alike.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from functools import cached_property

import numpy as np

from .._frozen import Immutable
from .._validation import PlausibilityWarning, choice, finite_array, integer_at_least, nonnegative, positive
from ..bridges.base import Bridge
from ..bridges.beam import Beam
from ..elements.contact import CONTACT_CHOICES
from ..parameters import PAPER
from ..units import speed_in_m_per_s
from ..vehicles.model import VehicleModel, vehicle_model
from ..vehicles.moving_loads import MovingLoads
from ..vehicles.symbolic import MODELS
from .integrators import Newmark, check_scheme, generalized_alpha
from .outputs import output_names
from .track_structure import Track, TrackStructure, check_track
from .traffic import Moving, check_traffic, combine_vehicles, leave_time, stop_time

__all__ = ["Problem", "paper_problem", "ResolutionWarning"]


class ResolutionWarning(UserWarning):
    """Some outputs of a problem are not meaningful at its time step, cut-off and start.

    :meth:`Problem.unresolved_outputs` decides which, and the warning's text names them:

    * a wheel sees the spatial band ``abs(Ω) ≤ Ω_max`` as temporal frequencies up to v·Ω_max,
      and Newmark maps the Nyquist frequency π/Δt to infinity, so unless
      v·Ω_max·Δt ≤ π/2 the **contact forces, wheel accelerations and wheel unloading**
      are not meaningful, nor are the **deck accelerations**: the wheel forces near the
      Nyquist frequency land on the deck and excite every kept mode (the paper's example
      at 20 m/s and Δt = 0.02 s, approach and taper: 2.96 m/s² with the modes up to
      30 Hz against 0.30 m/s² at a resolving Δt); body responses and deck deflections
      are barely affected (model specification, "Time step and band");
    * the paper's start (approach = taper = 0) sets every contact spring ringing at the
      wheel-on-contact mode, whatever Δt: contact forces, wheel accelerations, wheel
      unloading and deck accelerations are then dominated by the start (124 m/s² with
      every FE mode, 33 m/s² with the modes up to 30 Hz, at Δt = 0.0075 s; 0.30 m/s²
      with approach and taper), and the deck deflection carries the start's spikes
      (the paper's Fig. 14);
    * kept bridge modes above ``1/(4 Δt)`` Hz (ω_m Δt > π/2) are not resolved by Δt;
      their accelerations are meaningful only when the loads carry nothing there —
      a resolved band and a clean start. The warning names how many there are so that
      ``max_frequency=`` (:class:`Problem`) or a smaller Δt can remove them.

    :class:`Problem` itself warns for a rigid contact (``contact="rigid"``) integrated
    without high-frequency dissipation (``rho_inf = 1``), and for one without a taper
    (``taper = 0``), whose wheel starts with a jump in velocity.

    Parameters
    ----------
    message : str
        The outputs affected, why, and the fixes (a smaller Δt, a clean start, a cut-off).
    """

    def __init__(self, message: str) -> None:
        """``message``: the speed, Δt and the largest Δt that resolves the band."""
        super().__init__(message)


class Problem(Immutable):
    """Vehicles crossing a bridge: one at constant speed (the paper), or traffic.

    Parameters
    ----------
    vehicle : VehicleModel, MovingLoads or sequence of Moving
        A vehicle (or train) with dynamics, or constant axle loads without (then the
        contact forces are zero and the irregularity has no effect), entering at
        ``x = −approach`` toward +x with ``speed`` and ``acceleration``. Or several vehicles,
        each a :class:`vbi.Moving` with its own start, direction, speed and acceleration
        (:mod:`vbi.solvers.traffic`); their DOFs are named ``"veh1.…"``, ``"veh2.…"``, their
        axles stacked in order, and ``speed``, ``acceleration`` and ``approach`` are not
        given then.
    bridge : Bridge
        Any bridge model (:class:`vbi.Beam`, …): its modes and their values at any x.
    speed : float or str
        Vehicle speed v at t = 0 (one vehicle), m/s, or a string with its unit:
        ``"300 km/h"`` (or ``vbi.kmh(300)``; :mod:`vbi.units`). A number above 150 m/s
        (540 km/h, beyond any train's) is taken as m/s with a :class:`vbi.PlausibilityWarning`.
    contact_stiffness : float or (n_axles,) array_like, optional
        Linear contact spring k between each wheel and the deck, N/m (Eq. 18); one value
        per axle (of all vehicles) for vehicles whose tyres differ (trucks). None (default):
        the vehicle's own (:attr:`vbi.VehicleModel.contact_stiffness`: a road vehicle's
        tyres); a ValueError when the vehicle has none either (moving loads need none). A
        value given here wins over the vehicle's.
    dt : float
        Time step Δt, s (required).
    duration : float, optional
        Length of the run, s; default: until the last axle of the last vehicle has left
        (``(approach + L + d_max)/v`` for one vehicle at constant speed).
    n_modes : int, optional
        Bridge modes kept; default all (or those up to ``max_frequency``), which makes the
        modal integration identical to Newmark on the full FE model.
    track : vbi.Track, optional
        The track between wheel and deck (:mod:`vbi.solvers.track_structure`): one
        continuous rail over the approach, the bridge and an exit length, on pads,
        sleepers and ballast; the contact spring acts between wheel and rail. Default
        None: the wheel on the deck, and rigid ground off it. With a track every contact
        law ("linear", "rigid", "loss", "hertz"), ``contact_damping``, several vehicles
        and an acceleration are supported, by :func:`vbi.simulate` and
        :func:`vbi.monte_carlo` (``solver="direct"``, or ``"newton"`` for "loss" and
        "hertz"), and for the linear ones ("linear", "rigid") marching and dense ETDM and
        PEM; Bouc–Wen vehicle elements by :func:`vbi.simulate` and
        :func:`vbi.monte_carlo` with ``solver="newton"`` (not with ``start="static"``).
    start : {"zero", "static"}
        "zero" (default): the paper's zero initial state with every load at t_0 zero.
        "static": the static equilibrium of the whole coupled system under the axle loads
        at t_0, at rest (:mod:`vbi.solvers.static_start`; under "hertz" the Hertzian
        one). Not yet with ``contact_damping``, nor with Bouc–Wen elements, nor, without
        a track, with a nonlinear contact law (NotImplementedError).
    max_frequency : float or {"en1991"}, optional
        Keep the bridge modes up to this frequency, Hz (:meth:`vbi.Bridge.modes_up_to`),
        instead of giving ``n_modes`` (not both). ``"en1991"`` is EN 1991-2's cut-off
        for deck accelerations, max(30 Hz, 1.5 f₁, f₃) (EN 1991-2:2003, 6.4.6.5). Default
        None: every mode, the paper's model (:func:`paper_problem` keeps it, so the
        paper's figures are unchanged). Deck accelerations of a study of your own need
        a cut-off, a Δt that resolves it and the band, and a clean start (see
        :class:`ResolutionWarning`): the FE beam's highest modes are far above anything
        Δt resolves. The cut-off used, Hz, is :attr:`max_frequency`.
    approach : float
        Rigid track before the bridge, m (default 0: the paper's start).
    taper : float
        Travel over which the irregularity is ramped in, m (default 0: none).
    rho_inf : float
        Generalised-α spectral radius at infinite frequency, in [0, 1]; 1 (default) is
        the paper's average-acceleration Newmark.
    gamma, beta : float, optional
        Plain Newmark parameters instead of ``rho_inf`` (must be unconditionally stable:
        γ ≥ 1/2, β ≥ γ/2). Give either these or ``rho_inf``.
    contact : {"linear", "loss", "hertz", "rigid"}
        Wheel–rail contact law (:mod:`vbi.elements.contact`): the linear spring of
        Eq. 18 (default); the same spring whose total force G + F cannot become tensile
        (contact loss); Hertz's law with contact loss, linearised stiffness k at the
        static load; or ``"rigid"``, no spring: the wheel follows the deck (the rail,
        with a track) plus r(x) exactly, the limit k → ∞ of "linear" (``contact_stiffness``
        is then unused). With a track the spring (or the rigid tie) is between wheel and
        rail. "rigid" is linear: :func:`vbi.simulate` (``solver="direct"``, its default
        then), marching and dense ETDM (the explicit map with compliance 0), PEM and
        :func:`vbi.monte_carlo` (``solver="direct"``) solve it; the whole-process iteration
        (its vehicle sweep rides on the springs), ``solver="newton"`` without a track,
        :func:`vbi.reduced_monte_carlo` and :func:`vbi.stationary_std` refuse it. A rigid
        tie imposes the irregularity on the wheel, so every problem with ``contact="rigid"``
        and ``taper = 0`` warns (:class:`ResolutionWarning`, naming ``taper=``): the wheel
        would start with a jump in velocity. "loss" and "hertz" are solved by Newton's
        method in every step, with or without a track.
    acceleration : float
        Constant acceleration of the one vehicle along its travel, m/s² (negative:
        braking): ``x_i(t) = v t + a t²/2 − approach − d_i``. A vehicle that would stop
        before its last axle has left the deck (or within ``duration``) is refused.
    contact_damping : float or (n_axles,) array_like
        Tyre damping c, N·s/m (default 0: rail wheels). The contact force is then
        ``k·δ + c·dδ/dt`` with ``δ = y_b(x_i(t), t) + r̃(x_i(t)) − y_w,i``, so dδ/dt holds the
        deck's velocity, the deck's slope times the axle speed and the rate at which the
        wheel climbs the profile, ``ẋ_i·r′``, with the taper window's own rate. Solved by
        ``solver="direct"`` (the default then) and by every random method (dense ETDM with
        the rate terms in its explicit map). With a track the deck is the rail: its
        velocity and slope under the wheel (:mod:`vbi.solvers.track_crossing`).

    With several vehicles or an acceleration, every method (simulate, ETDM, PEM, Monte
    Carlo) follows the axles' positions ``x_i(t_j)``; the taper window follows each
    vehicle's own travel, and the resolution check its largest speed.

    Raises
    ------
    ValueError
        A parameter out of its range (named with the range), before anything is computed;
        among them a ``dt`` that leaves an axle fewer than 2 steps on the deck.
    TypeError
        Without ``dt``.

    Warns
    -----
    vbi.PlausibilityWarning
        Allowed but implausible inputs: fewer than 10 steps while an axle crosses the deck,
        a speed above 150 m/s (km/h typed as m/s?), a taper longer than the run's travel, a
        static deflection under the axle loads beyond span/100
        (:meth:`static_deflection`: EI in kN·m², a vehicle of 1e9 kg, …).

    Problems are immutable; derive variants with ``problem.replace(speed=40.0)``.
    """

    def __init__(self, vehicle: VehicleModel | MovingLoads | Sequence[Moving], bridge: Bridge,
                 speed: float | None = None, contact_stiffness=None, dt: float | None = None,
                 duration: float | None = None,
                 n_modes: int | None = None, approach: float = 0.0, taper: float = 0.0,
                 rho_inf: float = 1.0, gamma: float | None = None, beta: float | None = None,
                 contact: str = "linear", acceleration: float = 0.0, contact_damping=0.0,
                 max_frequency: float | str | None = None, track: Track | None = None,
                 start: str = "zero"):
        if not isinstance(bridge, Bridge):
            raise ValueError(f"bridge must be a vbi.Bridge (e.g. vbi.Beam), got {type(bridge).__name__}")
        if isinstance(vehicle, (VehicleModel, MovingLoads)):
            speed = None if speed is None else speed_in_m_per_s(speed)
            entry = -nonnegative("approach", approach, "m")  # the front axle's x at t = 0
            traffic = (Moving(vehicle, positive("speed", speed, "m/s"), entry, 1, acceleration),)
        elif isinstance(vehicle, Sequence) and not isinstance(vehicle, str):
            defaults = (("speed", speed, None), ("acceleration", acceleration, 0.0),
                        ("approach", approach, 0.0))
            given = [name for name, value, default in defaults if value != default]
            if given:
                raise ValueError(f"{given} apply to one vehicle; with several (vbi.Moving) each has its "
                                 f"own speed, acceleration and start")
            traffic = check_traffic(vehicle)
            vehicle = combine_vehicles([m.vehicle for m in traffic])
        else:
            raise ValueError(f"vehicle must be a vbi.VehicleModel, vbi.MovingLoads or a list of vbi.Moving, "
                             f"got {type(vehicle).__name__}")
        self.vehicle = vehicle
        self.bridge = bridge
        self.traffic = traffic  #: tuple of Moving: the kinematics of every vehicle
        self.acceleration = float(traffic[0].acceleration) if len(traffic) == 1 else 0.0
        self.speed = traffic[0].speed if len(traffic) == 1 else max(m.speed for m in traffic)
        if dt is None:
            raise TypeError("Problem() needs the time step dt (s), e.g. dt=0.005")
        if contact_stiffness is None:
            contact_stiffness = getattr(vehicle, "contact_stiffness", None)
            if contact_stiffness is None and isinstance(vehicle, MovingLoads):
                contact_stiffness = 1.0  # moving loads have no contact springs: never used
            if contact_stiffness is None:
                raise ValueError(f"contact_stiffness (N/m) must be given: the vehicle {vehicle.name!r} "
                                 f"has no contact stiffness of its own (e.g. 2e9 N/m per wheelset for a rail "
                                 f"vehicle, linearised Hertz)")
        if np.ndim(contact_stiffness) == 0:
            self.contact_stiffness = positive("contact_stiffness", contact_stiffness, "N/m")
        else:
            k = finite_array("contact_stiffness", contact_stiffness, shape=(vehicle.n_axles,))
            if np.any(k <= 0):
                raise ValueError(f"contact_stiffness must be > 0 N/m for every axle, got {k}")
            self.contact_stiffness = k
        self.dt = positive("dt", dt, "s")
        self.approach = nonnegative("approach", approach, "m")
        self.taper = nonnegative("taper", taper, "m")
        self.duration = _duration(traffic, bridge.length, self.approach, duration)
        self.n_steps = integer_at_least("duration/dt (number of steps)",
                                        int(round(self.duration / self.dt)), 1)
        steps_on_deck = bridge.length / (self.max_speed * self.dt)
        if steps_on_deck < 2:
            raise ValueError(f"dt must be < L/(2 v) = {bridge.length / (2 * self.max_speed):.4g} s so that "
                             f"an axle spends at least 2 steps on the {bridge.length:g} m deck at "
                             f"{self.max_speed:g} m/s (10 or more for a meaningful answer), got "
                             f"dt = {self.dt:g} s ({steps_on_deck:.3g} steps)")
        if n_modes is not None and max_frequency is not None:
            raise ValueError(f"give either n_modes or max_frequency, not both (got n_modes = {n_modes!r}, "
                             f"max_frequency = {max_frequency!r})")
        #: cut-off frequency of the kept bridge modes, Hz (None: every mode, no cut-off)
        self.max_frequency = None
        if max_frequency is not None:
            self.max_frequency = bridge.cutoff_frequency(max_frequency)
            n_modes = bridge.modes_up_to(self.max_frequency)
            if n_modes < 1:
                raise ValueError(f"max_frequency = {max_frequency!r} ({self.max_frequency:g} Hz) keeps no "
                                 f"bridge mode: it must be >= the first frequency "
                                 f"{bridge.frequencies[0]:.4g} Hz")
        if n_modes is not None:
            n_modes = integer_at_least("n_modes", n_modes, 1)
            if n_modes > bridge.n_modes:
                raise ValueError(f"n_modes must be <= {bridge.n_modes} (the bridge's modes), got {n_modes}")
        self.n_modes = bridge.n_modes if n_modes is None else n_modes
        if gamma is None and beta is None:
            scheme = generalized_alpha(rho_inf)
        else:
            if rho_inf != 1.0:
                raise ValueError("give either rho_inf (generalised-α) or Newmark gamma and beta, "
                                 f"not both (got rho_inf = {rho_inf!r})")
            scheme = dict(gamma=0.5 if gamma is None else gamma, beta=0.25 if beta is None else beta,
                          alpha_m=0.0, alpha_f=0.0)
            check_scheme(**scheme)
        self.rho_inf = float(rho_inf)
        self.contact = _check_contact(contact, vehicle)
        if self.contact == "rigid" and getattr(vehicle, "elements", ()):
            raise NotImplementedError("contact='rigid' with hysteretic (Bouc–Wen) vehicle elements is not "
                                      "supported: the Newton crossing solves contact springs; use "
                                      "contact='linear' with a large contact_stiffness (the gap to the rigid "
                                      "tie falls like 1/k)")
        if np.ndim(contact_damping) == 0:
            self.contact_damping = nonnegative("contact_damping", contact_damping, "N·s/m")
        else:
            c = finite_array("contact_damping", contact_damping, shape=(vehicle.n_axles,))
            if np.any(c < 0):
                raise ValueError(f"contact_damping must be >= 0 N·s/m for every axle, got {c}")
            self.contact_damping = c
        if np.any(np.asarray(self.contact_damping) > 0):
            if self.contact != "linear" or getattr(vehicle, "elements", ()):
                raise ValueError(f"contact_damping (tyre damping) is for linear problems with the contact "
                                 f"spring (contact='linear'), got contact={self.contact!r}"
                                 f"{' and Bouc–Wen elements' if getattr(vehicle, 'elements', ()) else ''}: "
                                 f"a rigid contact has no spring to damp, and the Newton engine of "
                                 f"hysteretic elements and nonlinear contact does not take it")
            if isinstance(vehicle, MovingLoads):
                raise ValueError("contact_damping needs a vehicle with wheels; moving loads have no contact")
        self._warn_implausible(steps_on_deck)
        self.scheme = scheme  #: dict(gamma, beta, alpha_m, alpha_f) of the integrator
        self.gamma, self.beta = scheme["gamma"], scheme["beta"]
        if self.contact == "rigid" and self.gamma == 0.5:
            warnings.warn(
                "contact='rigid' with a scheme without high-frequency dissipation (rho_inf = 1, or Newmark "
                "gamma = 1/2): the contact force of a rigid tie is a constraint force, and this scheme "
                "leaves its alternating (period 2 dt) error undamped, so contact forces, wheel unloading, "
                "wheel and rail accelerations and the rail under the wheels are not meaningful (body and "
                "deck responses are); use rho_inf <= 0.9", ResolutionWarning, stacklevel=3)
        if self.contact == "rigid" and self.taper == 0:
            warnings.warn(
                "contact='rigid' without a taper (taper = 0): the rigid tie imposes the irregularity on the "
                "wheel from the first step, so the wheel starts with a jump in velocity and the contact "
                "forces, wheel unloading and wheel and rail accelerations of the first steps are dominated "
                "by it (MN for a rail vehicle, against N with a taper); ramp the irregularity in with "
                "taper= (m, e.g. taper=20.0 with approach=20.0)", ResolutionWarning, stacklevel=3)
        self.track = check_track(track, self)  #: the track between wheel and deck, or None
        self.start = choice("start", start, ("zero", "static"))
        if self.start == "static" and self.is_nonlinear and self.track is None:
            raise NotImplementedError("start='static' with Bouc–Wen elements or a nonlinear contact law "
                                      "is not supported yet without a track (the track engine takes "
                                      "it for contact='loss' and 'hertz')")
        if self.start == "static" and self.track is not None and getattr(vehicle, "elements", ()):
            raise NotImplementedError("start='static' with Bouc–Wen elements and a track is not supported "
                                      "yet (the elements' static state depends on their loading path); "
                                      "use start='zero' with an approach to let the start transient decay")
        if self.start == "static" and self.has_contact_damping:
            raise NotImplementedError("start='static' with contact_damping is not supported yet")

    def _warn_implausible(self, steps_on_deck: float) -> None:
        """:class:`vbi.PlausibilityWarning` for allowed but implausible inputs (see the class)."""
        def warn(text):
            warnings.warn(text, PlausibilityWarning, stacklevel=5)  # the caller of Problem(...)

        if steps_on_deck < 10:
            warn(f"dt = {self.dt:g} s gives only {steps_on_deck:.3g} steps while an axle crosses the "
                 f"{self.bridge.length:g} m deck at {self.speed:g} m/s: the deck response is not resolved "
                 f"(use dt <= {self.bridge.length / (10 * self.speed):.3g} s for 10 steps)")
        if self.max_speed > 150.0:
            warn(f"speed = {self.speed:g} m/s is {self.speed * 3.6:.4g} km/h, beyond any train; speeds are "
                 f"m/s: for km/h pass vbi.kmh({self.speed:g}) or speed='{self.speed:g} km/h'")
        travel = min(float(m.travel(self.duration)) for m in self.traffic)
        if self.taper > travel:
            warn(f"taper = {self.taper:g} m is longer than the run's travel v·T = {travel:.4g} m: the "
                 f"irregularity never reaches its full amplitude")
        span = float(np.max(getattr(self.bridge, "spans", self.bridge.length)))
        sag = self.static_deflection()
        if sag > span / 100:
            warn(f"the static deflection under the vehicle's weight reaches {sag:.3g} m, more than span/100 "
                 f"= {span / 100:.3g} m: check the bridge's EI (N·m², not kN·m²) and mass per length "
                 f"(kg/m), and the vehicle's masses (kg)")

    def provenance(self) -> dict:
        """Every input of this problem as JSON-able values, for the record of a result file.

        Returns
        -------
        dict
            ``vehicle`` (name), ``n_axles``, ``axle_loads`` (N), ``axle_offsets`` (m),
            ``bridge`` (its repr), ``bridge_length`` (m), ``bridge_frequencies`` (Hz, the
            kept modes' first three), ``n_modes``, ``max_frequency`` (Hz or None),
            ``speed`` (m/s), ``dt`` (s), ``duration`` (s), ``approach`` and ``taper`` (m),
            ``contact_stiffness`` (N/m per axle), ``contact`` (the law), ``rho_inf`` and
            the integrator's ``newmark_gamma``, ``newmark_beta``, ``alpha_m``, ``alpha_f``.
        """
        f = self.modal[0] / (2 * math.pi)
        return {
            "vehicle": self.vehicle.name, "n_axles": int(self.vehicle.n_axles),
            "axle_loads": [float(g) for g in self.vehicle.axle_loads],
            "axle_offsets": [float(d) for d in self.vehicle.axle_offsets],
            "bridge": repr(self.bridge), "bridge_length": float(self.bridge.length),
            "bridge_frequencies": [float(v) for v in f[:3]], "n_modes": int(self.n_modes),
            "max_frequency": self.max_frequency, "speed": self.speed, "dt": self.dt,
            "duration": self.duration, "approach": self.approach, "taper": self.taper,
            "contact_stiffness": [float(k) for k in self.axle_stiffness], "contact": self.contact,
            "rho_inf": self.rho_inf, "newmark_gamma": float(self.scheme["gamma"]),
            "newmark_beta": float(self.scheme["beta"]), "alpha_m": float(self.scheme["alpha_m"]),
            "alpha_f": float(self.scheme["alpha_f"]),
        }

    def static_deflection(self, n_instants: int = 201) -> float:
        """Largest static deflection of the named deck points under the axle loads, m (>= 0).

        The quasi-static modal sum ``w(x_p) = −Σ_m φ_m(x_p) Σ_i φ_m(x_i) G_i / ω_m²`` over
        every elastic mode of the bridge, at ``n_instants`` positions of the vehicle spread
        over the run; a plausibility check (:class:`vbi.PlausibilityWarning` beyond span/100),
        not an output.

        Parameters
        ----------
        n_instants : int
            Vehicle positions sampled over the run.

        Returns
        -------
        float
            m.
        """
        modes = self.bridge.modes
        elastic = modes.omega > 0
        if not np.any(elastic):
            return 0.0
        t = np.linspace(0.0, self.duration, min(n_instants, self.n_steps + 1))
        x = np.concatenate([m.front(t)[:, None] - m.direction * m.vehicle.axle_offsets[None, :]
                            for m in self.traffic], axis=1)
        phi = self.bridge.modal_values(x)[..., elastic]                      # (k, axles, m)
        q = -np.einsum("kam,a->km", phi, self.vehicle.axle_loads) / modes.omega[elastic] ** 2
        points = np.array(list(self.bridge.named_points().values()))
        shapes = self.bridge.modal_values(points)[..., elastic]              # (p, m)
        return float(np.abs(q @ shapes.T).max())

    @property
    def is_nonlinear(self) -> bool:
        """True with Bouc–Wen vehicle elements (any α) or a nonlinear contact law: the
        problem is then solved by ``simulate(..., solver="newton")`` (Newton within each step)."""
        return self.contact in ("loss", "hertz") or bool(getattr(self.vehicle, "elements", ()))

    @cached_property
    def track_structure(self):
        """Track and bridge as one linear system (a :class:`vbi.solvers.track_structure.TrackStructure`),
        or None without a track."""
        return None if self.track is None else TrackStructure(self)

    @property
    def uniform_motion(self) -> bool:
        """True for one vehicle at constant speed toward +x (the paper's kinematics): every
        axle then moves by ``v Δt`` per step, which the Toeplitz covariance and the
        chirp-z sampling along axle tracks use."""
        m = self.traffic[0]
        return len(self.traffic) == 1 and m.acceleration == 0.0 and m.direction == 1

    @cached_property
    def max_speed(self) -> float:
        """Largest speed any vehicle reaches during the run, m/s."""
        return max(m.speed + max(m.acceleration, 0.0) * self.duration for m in self.traffic)

    @property
    def moving_loads(self) -> bool:
        """True when the vehicle is constant axle loads without dynamics."""
        return isinstance(self.vehicle, MovingLoads)

    def output_names(self) -> tuple[str, ...]:
        """Every output name this problem accepts (:func:`vbi.solvers.outputs.output_names`).

        Returns
        -------
        tuple of str
            ``"contact_force"``, ``"wheel_unloading"``, the named deck points and the
            vehicle's aliases and DOFs, each also with ``"_vel"`` and ``"_acc"``;
            ``"bridge@X"`` (X in m) is accepted as well but not listed.

        Examples
        --------
        >>> import vbi
        >>> names = vbi.paper_problem().output_names()
        >>> names[:4]
        ('contact_force', 'wheel_unloading', 'bridge_midspan', 'bridge_midspan_vel')
        >>> "body_pitch_acc" in names
        True
        """
        return output_names(self)

    @cached_property
    def axle_stiffness(self) -> np.ndarray:
        """(n_axles,) contact stiffness of each axle, N/m."""
        k = np.broadcast_to(np.asarray(self.contact_stiffness, dtype=float), (self.vehicle.n_axles,)).copy()
        k.setflags(write=False)
        return k

    @cached_property
    def contact_compliance(self) -> np.ndarray:
        """(n_axles,) compliance of each contact, m/N: 1/k, or 0 for ``contact="rigid"`` (the
        wheel follows deck or rail + r exactly); the ``k⁻¹`` term of the linear engines'
        compatibility system."""
        c = np.zeros(self.vehicle.n_axles) if self.contact == "rigid" else 1.0 / self.axle_stiffness
        c.setflags(write=False)
        return c

    @cached_property
    def axle_damping(self) -> np.ndarray:
        """(n_axles,) contact (tyre) damping c of each axle, N·s/m."""
        c = np.broadcast_to(np.asarray(self.contact_damping, dtype=float), (self.vehicle.n_axles,)).copy()
        c.setflags(write=False)
        return c

    @property
    def has_contact_damping(self) -> bool:
        """True when some axle's contact force has a damping part c·dδ/dt."""
        return bool(np.any(self.axle_damping > 0))

    # ---------------------------------------------------------------- time and place
    @cached_property
    def t(self) -> np.ndarray:
        """(n + 1,) time instants t_0 … t_n, s."""
        t = self.dt * np.arange(self.n_steps + 1)
        t.setflags(write=False)
        return t

    @cached_property
    def axle_positions(self) -> np.ndarray:
        """(n + 1, n_axles) positions x_i(t_j), m: ``v t_j − approach − d_i`` for one vehicle at
        constant speed (``v t_j + start − d_i`` given as a :class:`vbi.Moving`),
        ``x_f(t_j) − direction·d_i`` of (TR1) in general."""
        if self.uniform_motion:
            # v t − approach − d for the paper's start (start = −approach), in that order
            x = self.speed * self.t[:, None] + self.traffic[0].start - self.vehicle.axle_offsets[None, :]
        else:
            x = np.concatenate([m.front(self.t)[:, None] - m.direction * m.vehicle.axle_offsets[None, :]
                                for m in self.traffic], axis=1)
        x.setflags(write=False)
        return x

    @cached_property
    def irregularity_window(self) -> np.ndarray:
        """(n + 1,) taper window w(s(t_j)) of the one vehicle's travel s = v t (+ a t²/2),
        applied to the irregularity seen by every axle; with several vehicles each has its
        own (:attr:`axle_window`)."""
        if len(self.traffic) != 1:
            raise ValueError("irregularity_window is one vehicle's; with several vehicles use axle_window")
        return self._window(self.speed * self.t if self.uniform_motion else self.traffic[0].travel(self.t))

    @cached_property
    def axle_window(self) -> np.ndarray:
        """(n + 1, n_axles) taper window of every axle: w(s_k(t_j)) of its vehicle's travel."""
        if len(self.traffic) == 1:
            w = np.broadcast_to(self.irregularity_window[:, None], (self.n_steps + 1, self.vehicle.n_axles))
        else:
            w = np.concatenate([np.repeat(self._window(m.travel(self.t))[:, None], m.vehicle.n_axles, axis=1)
                                for m in self.traffic], axis=1)
            w.setflags(write=False)
        return w

    @cached_property
    def axle_velocities(self) -> np.ndarray:
        """(n + 1, n_axles) velocities dx_i/dt at t_j, m/s (negative toward −x)."""
        v = np.concatenate([np.repeat((m.direction * (m.speed + m.acceleration * self.t))[:, None],
                                      m.vehicle.n_axles, axis=1) for m in self.traffic], axis=1)
        v.setflags(write=False)
        return v

    @cached_property
    def axle_window_rate(self) -> np.ndarray:
        """(n + 1, n_axles) time derivative of every axle's taper window, 1/s: w'(s)·ds/dt."""
        cols = []
        for m in self.traffic:
            s = m.travel(self.t)
            rate = np.zeros_like(s)
            if self.taper > 0:
                ramp = s < self.taper
                rate[ramp] = (0.5 * np.pi / self.taper * np.sin(np.pi * s[ramp] / self.taper)
                              * (m.speed + m.acceleration * self.t[ramp]))
            cols.append(np.repeat(rate[:, None], m.vehicle.n_axles, axis=1))
        out = np.concatenate(cols, axis=1)
        out.setflags(write=False)
        return out

    @cached_property
    def contact_slopes(self) -> np.ndarray:
        """(n + 1, n_axles, n_modes) slopes of the mode shapes at the contact points, 1/(m·√kg)."""
        psi = self.bridge_modal_values(self.axle_positions, "slope")
        psi.setflags(write=False)
        return psi

    def _window(self, s: np.ndarray) -> np.ndarray:
        w = np.ones_like(s)
        if self.taper > 0:
            ramp = s < self.taper
            w[ramp] = 0.5 * (1.0 - np.cos(np.pi * s[ramp] / self.taper))
        w.setflags(write=False)
        return w

    def resolved_dt(self, omega_max: float) -> float:
        """Largest Δt (s) with v·Ω_max·Δt ≤ π/2 for a band reaching ``omega_max`` (rad/m),
        v the largest speed reached (:attr:`max_speed`).

        Parameters
        ----------
        omega_max : float
            Upper end of the irregularity band, rad/m.

        Returns
        -------
        float
            s.
        """
        return math.pi / (2 * self.max_speed * positive("omega_max", omega_max, "rad/m"))

    @property
    def resolved_frequency(self) -> float:
        """Highest frequency Δt resolves, Hz: ``1/(4 Δt)``, i.e. ω Δt ≤ π/2 (the band's criterion)."""
        return 1.0 / (4.0 * self.dt)

    @property
    def n_unresolved_modes(self) -> int:
        """Kept bridge modes above :attr:`resolved_frequency` (ω_m Δt > π/2)."""
        f = self.modal[0] / (2 * math.pi)
        return int(np.count_nonzero(f > self.resolved_frequency * (1 + 1e-12)))

    def unresolved_outputs(self, omega_max: float) -> dict[str, str]:
        """Which outputs are not meaningful at this Δt, cut-off and start, and why.

        Parameters
        ----------
        omega_max : float
            Upper end of the irregularity band, rad/m (``spectrum.band[1]``).

        Returns
        -------
        dict
            ``{kind: reason}`` with kinds among "deck accelerations", "contact forces",
            "wheel accelerations" and "wheel unloading" (empty: every output is
            meaningful). See :class:`ResolutionWarning` for the rules and the numbers
            behind them. Moving loads have no wheels: nothing is affected.
        """
        if self.moving_loads:
            return {}
        wheel_kinds = ("contact forces", "wheel accelerations", "wheel unloading")
        affected: dict[str, str] = {}
        modes = self.n_unresolved_modes
        cut = ("every mode of the bridge" if self.max_frequency is None
               else f"the modes up to {self.max_frequency:.4g} Hz")
        mode_note = (f"; {modes} of the {self.n_modes} kept bridge modes ({cut}) lie above the "
                     f"{self.resolved_frequency:.4g} Hz that dt resolves" if modes else "")
        if self.dt > self.resolved_dt(omega_max) * (1 + 1e-12):
            why = ("dt does not resolve the irregularity band, and the wheel forces near the Nyquist "
                   "frequency land on the deck")
            affected = {"deck accelerations": why + mode_note} | dict.fromkeys(wheel_kinds, why)
        elif self.approach == 0 and self.taper == 0:
            why = ("the paper's start (approach = taper = 0) sets the contact springs ringing at the "
                   "wheel-on-contact mode")
            affected = {"deck accelerations": why + mode_note} | dict.fromkeys(wheel_kinds, why)
        return affected

    def check_resolution(self, omega_max: float, stacklevel: int = 3) -> bool:
        """Warn (:class:`ResolutionWarning`) naming the outputs that are not meaningful.

        Parameters
        ----------
        omega_max : float
            Upper end of the irregularity band, rad/m.
        stacklevel : int
            Passed to :func:`warnings.warn`.

        Returns
        -------
        bool
            True when every output is meaningful (:meth:`unresolved_outputs` is empty).
        """
        affected = self.unresolved_outputs(omega_max)
        if not affected:
            return True
        dt_max = self.resolved_dt(omega_max)
        band = (f"the irregularity band reaches {self.max_speed * omega_max / (2 * math.pi):.3g} Hz "
                f"(v·Ω_max·dt = {self.max_speed * omega_max * self.dt:.3g}")
        band += ", resolved)" if self.dt <= dt_max * (1 + 1e-12) else " > π/2)"
        barely = ("Body responses are barely affected; deck deflections carry the start's spikes "
                  "(the paper's Fig. 14)." if self.approach == 0 and self.taper == 0 else
                  "Body responses and deck deflections are barely affected.")
        fixes = []
        if self.dt > dt_max * (1 + 1e-12):
            fixes.append(f"dt <= {dt_max:.4g} s")
        if self.approach == 0 and self.taper == 0:
            fixes.append("an approach and a taper (e.g. 5-10 s of running and 20 m)")
        f_top = self.modal[0][-1] / (2 * math.pi)
        if self.n_unresolved_modes and self.max_frequency is None:
            fixes.append("max_frequency='en1991' (or another cut-off) with dt <= 1/(4 f_max)")
        elif self.n_unresolved_modes and 1 / (4 * f_top) < dt_max:
            fixes.append(f"dt <= {1 / (4 * f_top):.4g} s for the kept modes")
        warnings.warn(
            f"At v = {self.max_speed:g} m/s and dt = {self.dt:g} s {band}. Not meaningful: "
            f"{', '.join(affected)}: {affected['deck accelerations']}. {barely} Use "
            f"{'; '.join(fixes)} for these outputs.",
            ResolutionWarning, stacklevel=stacklevel)
        return False

    # ---------------------------------------------------------------- subsystems
    @cached_property
    def modal(self):
        """Bridge modes kept: (omega (rad/s), zeta), each ``(n_modes,)``."""
        m = self.bridge.modes
        return m.omega[: self.n_modes], m.zeta[: self.n_modes]

    @cached_property
    def contact_modes(self) -> np.ndarray:
        """(n + 1, n_axles, n_modes) mode shapes at the contact points (zero off the span)."""
        phi = self.bridge_modal_values(self.axle_positions)
        phi.setflags(write=False)
        return phi

    @cached_property
    def vehicle_integrator(self) -> Newmark:
        """The vehicle's integrator (its M, C, K, this problem's Δt and scheme)."""
        v = self.vehicle
        return Newmark(v.M, v.C, v.K, self.dt, **self.scheme)

    @cached_property
    def bridge_integrator(self) -> Newmark:
        """Modal integrator: unit modal masses, damping 2ζω, stiffness ω²."""
        omega, zeta = self.modal
        return Newmark(np.ones_like(omega), 2 * zeta * omega, omega**2, self.dt, **self.scheme)

    def integrator(self, M, C, K) -> Newmark:
        """This problem's time-integration scheme for another system ``M, C, K``.

        Parameters
        ----------
        M, C, K : (n, n) array_like
            Mass, damping and stiffness of the system, SI.

        Returns
        -------
        Newmark
        """
        return Newmark(M, C, K, self.dt, **self.scheme)

    def bridge_modal_values(self, x, quantity: str = "deflection") -> np.ndarray:
        """Mode shapes at positions ``x`` (m): ``(*x.shape, n_modes)``.

        ``quantity`` "moment" or "shear" gives EI·φ″ or EI·φ‴ instead
        (:meth:`vbi.Bridge.modal_values`).

        Parameters
        ----------
        x : array_like
            Deck positions, m, any shape.
        quantity : {"deflection", "slope", "moment", "shear"}
            What the rows give.

        Returns
        -------
        ndarray of shape ``(*x.shape, n_modes)``
        """
        if quantity == "deflection":
            return self.bridge.modal_values(x, self.n_modes)
        return self.bridge.modal_values(x, self.n_modes, quantity=quantity)

    def __repr__(self) -> str:
        extra = "".join(f", {k}={getattr(self, k):g}" for k in ("approach", "taper") if getattr(self, k))
        if self.rho_inf != 1.0:
            extra += f", rho_inf={self.rho_inf:g}"
        if self.track is not None:
            extra += f", track={self.track!r}"
        if self.start != "zero":
            extra += f", start={self.start!r}"
        if self.contact != "linear":
            extra += f", contact={self.contact!r}"
        if self.max_frequency is not None:
            extra += f", max_frequency={self.max_frequency:g}"
        k = self.contact_stiffness
        k = f"{k:g}" if np.ndim(k) == 0 else np.array2string(np.asarray(k), precision=4)
        return (f"Problem(vehicle={self.vehicle.name!r}, bridge={self.bridge!r}, speed={self.speed:g}, "
                f"contact_stiffness={k}, dt={self.dt:g}{extra}, "
                f"n_steps={self.n_steps})")


def _duration(traffic, length: float, approach: float, duration) -> float:
    """The run's length (s): given, or until every vehicle's last axle has left the deck."""
    if len(traffic) == 1 and traffic[0].acceleration == 0.0:
        m = traffic[0]
        default = (approach + length + m.vehicle.length) / m.speed
    else:
        times = [leave_time(m, length) for m in traffic]
        default = max(times)
        if not math.isfinite(default):
            k = times.index(math.inf)
            m = traffic[k]
            raise ValueError(f"vehicle {k + 1} brakes at {m.acceleration:g} m/s² from {m.speed:g} m/s and "
                             f"stops after {m.speed**2 / (-2 * m.acceleration):.4g} m, before its last axle "
                             f"has left the deck: a vehicle may not stop on the deck")
    T = default if duration is None else positive("duration", duration, "s")
    for k, m in enumerate(traffic):
        if stop_time(m) < T:
            raise ValueError(f"vehicle {k + 1} would stop at t = {stop_time(m):.4g} s, within the run "
                             f"(duration {T:.4g} s): give a shorter duration or a smaller deceleration")
    return T


def _check_contact(contact, vehicle) -> str:
    choice("contact", contact, CONTACT_CHOICES)
    if contact == "rigid" and isinstance(vehicle, MovingLoads):
        raise ValueError("contact='rigid' needs a vehicle with wheels; moving loads have no contact")
    if contact in ("loss", "hertz"):
        if isinstance(vehicle, MovingLoads):
            raise ValueError(f"contact={contact!r} needs a vehicle with wheels; moving loads have "
                             f"no contact forces")
        if np.any(vehicle.axle_loads <= 0):
            raise ValueError(f"contact={contact!r} needs every axle load G_i > 0, got "
                             f"{vehicle.axle_loads}")
    return contact


def paper_problem(model: str = "simplified", speed: float | None = None, dt: float | None = None,
                  n_elements: int | None = None, damping=None, approach: float = 0.0,
                  taper: float = 0.0, rho_inf: float = 1.0, secondary=None, primary=None,
                  contact: str = "linear", max_frequency: float | str | None = None,
                  **vehicle_params) -> Problem:
    """The paper's example (Section 6) as a :class:`Problem`.

    Parameters
    ----------
    model : {"simplified", "conventional"}
    speed : float, optional
        m/s; default ``PAPER["speed"]`` (20 m/s, fixed by the model specification).
    dt : float, optional
        s; default ``PAPER["dt"]`` (0.02 s).
    n_elements : int, optional
        Beam elements; default 50.
    damping : optional
        Bridge damping, see :class:`vbi.Beam` (the paper: none).
    approach, taper : float
        m; see :class:`Problem` (the paper: 0, 0).
    rho_inf : float
        Generalised-α spectral radius (the paper: 1, average-acceleration Newmark).
    secondary, primary : vbi.BoucWen, optional
        Hysteretic secondary (primary) suspensions, see :func:`vbi.vehicle_model`.
    contact : {"linear", "loss", "hertz", "rigid"}
        Wheel–rail contact law, see :class:`Problem`.
    max_frequency : float or {"en1991"}, optional
        Keep the beam's modes up to this frequency, Hz, see :class:`Problem`. Default
        None: every mode (the paper's model, bit for bit).
    **vehicle_params
        Overrides of Table 1 (SI), e.g. ``J_c=2.2e6``.

    Returns
    -------
    Problem
        Section 6's example with the overrides given.
    """
    choice("model", model, MODELS)
    b = PAPER.group("bridge")
    beam = Beam(b["L"], b["EI"], b["rho_A"],
                n_elements=int(b["n_elements"]) if n_elements is None else n_elements,
                damping=damping)
    return Problem(
        vehicle_model(model, vehicle_params or None, secondary=secondary, primary=primary),
        beam,
        speed=PAPER["speed"].value if speed is None else speed,
        contact_stiffness=PAPER["k"].value,
        dt=PAPER["dt"].value if dt is None else dt,
        approach=approach, taper=taper, rho_inf=rho_inf, contact=contact,
        max_frequency=max_frequency,
    )
