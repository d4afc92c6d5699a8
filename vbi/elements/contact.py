"""Wheel–rail contact laws: linear, with contact loss, Hertzian.

With δ_i the dynamic compression of contact i (m: ``δ = y_b(x_i) + r(x_i) − y_w,i``, the
deflection of the linear contact spring of Eq. 18), k_i its stiffness and G_i the static
axle load, the dynamic contact force F_i (N, positive in compression, the wheel carries
G_i + F_i in total) is

* ``"linear"``: F = k δ (Eq. 18);
* ``"loss"``: the total force cannot become tensile, the wheel leaves the rail and lands
  again: G + F = max(G + k δ, 0), i.e. F = max(k δ, −G);                      (CL1)
* ``"hertz"``: G + F = C_H·(δ0 + δ)^(3/2) for δ0 + δ > 0, else 0 (contact loss
  included), with the static compression δ0 and the Hertz constant C_H chosen so that
  the static load and the linearised stiffness at it are the problem's:

      G = C_H·δ0^(3/2),   k = (3/2)·C_H·δ0^(1/2)   ⇒   δ0 = 3G/(2k),   C_H = G/δ0^(3/2).   (CL2)

  For the paper's example (G = 113.0 kN, k = 2.006e9 N/m) δ0 = 84.5 µm and
  C_H = 1.455e11 N/m^(3/2).

Every law returns the force and its derivative dF/dδ (N/m) for Newton's method; at the
kink of (CL1) the derivative of the side δ > −G/k is taken.

Besides these laws a problem may take ``contact="rigid"`` (:data:`CONTACT_CHOICES`): no
spring at all, the wheel follows the deck (or the rail) plus r(x) exactly, ``δ ≡ 0``; the
force is then whatever the coupled equations need. It is linear, the limit k → ∞ of
``"linear"``, and has no :class:`ContactLaw` (the linear engines drop the 1/k term of
their compatibility system instead).
"""

from __future__ import annotations

import numpy as np

__all__ = ["CONTACT_MODELS", "CONTACT_CHOICES", "ContactLaw"]

#: the contact laws of a spring between wheel and deck (or rail)
CONTACT_MODELS = ("linear", "loss", "hertz")
#: what :class:`vbi.Problem` takes as ``contact``: the laws and the rigid contact
CONTACT_CHOICES = CONTACT_MODELS + ("rigid",)


class ContactLaw:
    """One contact law for every axle of a problem.

    Parameters
    ----------
    mode : {"linear", "loss", "hertz"}
        The law: linear springs, springs that cannot pull (contact loss), or Hertz's
        F ∝ δ^(3/2) linearised at the static load.
    stiffness : (n_axles,) array
        Contact stiffness k of each axle, N/m.
    axle_loads : (n_axles,) array
        Static axle loads G, N (> 0 for "loss" and "hertz").

    Raises
    ------
    ValueError
        For an unknown mode, or an axle load not > 0 for "loss" and "hertz".

    """


    def __init__(self, mode: str, stiffness, axle_loads):
        if mode not in CONTACT_MODELS:
            raise ValueError(f"contact must be one of {CONTACT_MODELS}, got {mode!r}")
        self.mode = mode
        self.k = np.asarray(stiffness, dtype=float)
        self.G = np.asarray(axle_loads, dtype=float)
        if mode != "linear" and np.any(self.G <= 0):
            raise ValueError(f"contact={mode!r} needs every axle load G_i > 0 (got {self.G}): "
                             f"a wheel without static load has no contact to lose")
        self.delta0 = 1.5 * self.G / self.k  #: static compression of (CL2), m
        with np.errstate(divide="ignore", invalid="ignore"):
            self.C_H = np.where(self.G > 0, self.G / self.delta0**1.5, 0.0)  #: N/m^1.5

    @property
    def is_linear(self) -> bool:
        """True for the linear law (no Newton iteration needed)."""
        return self.mode == "linear"

    def force(self, delta):
        """Dynamic contact force and its derivative for given compressions.

        Parameters
        ----------
        delta : (..., n_axles) array_like
            Contact compression δ = y_b + r − y_w, m (Eq. 18).

        Returns
        -------
        F : (..., n_axles) ndarray
            Dynamic contact force, N, positive in compression (the total is G + F).
        dF : (..., n_axles) ndarray
            dF/dδ, N/m.
        """
        delta = np.asarray(delta, dtype=float)
        if self.mode == "linear":
            return self.k * delta, np.broadcast_to(self.k, delta.shape)
        if self.mode == "loss":
            F = self.k * delta
            on = F > -self.G
            return np.where(on, F, -self.G), np.where(on, self.k, 0.0)
        d = np.maximum(self.delta0 + delta, 0.0)
        root = np.sqrt(d)
        return self.C_H * d * root - self.G, 1.5 * self.C_H * root

    def correction(self, delta):
        """The nonlinear part of the contact force, F − k δ, and its derivative.

        Parameters
        ----------
        delta : (..., n_axles) array_like
            Contact compression δ, m.

        Returns
        -------
        correction : (..., n_axles) ndarray
            F − k δ, N.
        derivative : (..., n_axles) ndarray
            dF/dδ − k, N/m.
        """
        F, dF = self.force(delta)
        return F - self.k * delta, dF - self.k
