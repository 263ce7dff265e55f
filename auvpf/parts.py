"""The four replaceable parts of the closed loop and their tables of kinds.

    environment  tau_E(t, x): forces and moments on the vehicle (13.8)
    controller   inputs tau_c = (tau_u, tau_p, tau_q, tau_r), s' (13.43), estimate rates
    actuators    tau = A(t, x, tau_c): the inputs the plant receives (13.7)
    plant        (eta1', eta2', v1', v2') = f(x, tau, tau_E) (13.1)

:func:`auvpf.core.closed_loop_rhs` calls them in that order, each through its dispatch
function below. A kind is an integer chosen once per run (:class:`Kinds`, built from the
names in the tables by :func:`kinds`), so the dispatch is a branch on a constant of the
run: numba compiles it once, keeps ``cache=True`` and the branch costs nothing
measurable (docs/architecture.md). The integrators never see the parts.

Interfaces (every part reads the run's constants from ``model``, :class:`auvpf.core.Model`,
and writes into ``work``, :class:`auvpf.core.Work`):

* environment: ``environment(kind, t, x, model, tau_e)`` writes the six forces and
  moments tau_E (N, N m; body axes u, v, w, p, q, r) into ``tau_e``.
* controller: ``controller(kind, t, x, phase, t0, model, work, dth)`` fills ``work.e``
  (the error coordinates, :func:`auvpf.errors.error_coordinates`, which the plant reuses
  for its sines, cosines and J1), ``work.aux`` (at least the commanded inputs
  ``aux[ATU..ATR]`` and what the guards and saved columns read: ``ADE``, ``AAE``,
  ``AG1``, ``AG2``, ``ACG``, ``AUD``, ``APD..ARD``), writes the estimate rates into
  ``dth`` (zeros for a controller without estimates) and returns s' (13.43).
* actuators: ``actuators(kind, t, x, model, aux)`` returns the applied (tau_u, tau_p,
  tau_q, tau_r) (N, N m) from the commands in ``aux[ATU..ATR]``.
* plant: ``plant(kind, model, x, e, tau, tau_e, dx)`` writes dx[0:12].

Adding a kind (for example a baseline controller): write its compiled function in a
module of its own with the interface above, give it the next integer in the table
(``CONTROLLERS``) and one branch in the dispatch function; the mission layer chooses
it by name. Its constants travel as a record in :class:`auvpf.core.Model`.
"""

from __future__ import annotations

from typing import NamedTuple

from numba import njit

from . import controller as C
from .errors import CF, CT, RJ, SF, ST
from .controller import control
from .environment import sinusoidal_disturbance
from .vehicle import plant_rhs_trig

__all__ = [
    "PLANTS", "ENVIRONMENTS", "ACTUATORS", "CONTROLLERS", "Kinds", "kinds",
    "environment", "controller", "actuators", "plant",
]  # fmt: skip

PLANTS = {"chapter13": 0}
"""Plants: 0 = the six-degree-of-freedom underactuated vehicle (13.1), :mod:`auvpf.vehicle`."""
ENVIRONMENTS = {"sinusoids": 0}
"""Environments: 0 = bias plus sinusoids per axis (13.8), faded near a point
(section 13.6.1), :func:`auvpf.environment.sinusoidal_disturbance`."""
ACTUATORS = {"ideal": 0}
"""Actuators: 0 = ideal, the plant receives the commanded inputs."""
CONTROLLERS = {"chapter13": 0}
"""Controllers: 0 = the adaptive path-following controller (13.41)-(13.61),
:func:`auvpf.controller.control`."""

PLANT_CH13 = PLANTS["chapter13"]
ENV_SINUSOIDS = ENVIRONMENTS["sinusoids"]
ACT_IDEAL = ACTUATORS["ideal"]
CTL_CH13 = CONTROLLERS["chapter13"]


class Kinds(NamedTuple):
    """The kind of each part for one run (integers of the tables above)."""

    plant: int
    environment: int
    actuators: int
    controller: int


def kinds(plant: str = "chapter13", environment: str = "sinusoids", actuators: str = "ideal",
          controller: str = "chapter13") -> Kinds:  # fmt: skip
    """The record of kinds from their names in the tables (KeyError for an unknown name)."""
    return Kinds(PLANTS[plant], ENVIRONMENTS[environment], ACTUATORS[actuators], CONTROLLERS[controller])


@njit(cache=True, error_model="numpy")
def environment(kind, t, x, model, tau_e):
    """tau_E(t, x) (N, N m) into tau_e, by the environment ``kind``."""
    if kind == ENV_SINUSOIDS:
        sinusoidal_disturbance(t, x, model.env, tau_e)


@njit(cache=True, error_model="numpy")
def controller(kind, t, x, phase, t0, model, work, dth):
    """Fill work and the estimate rates dth by the controller ``kind``; returns s'."""
    if kind == CTL_CH13:
        return control(t, x, phase, t0, model, work, dth)
    return 0.0


@njit(cache=True, error_model="numpy")
def actuators(kind, t, x, model, aux):
    """The applied (tau_u, tau_p, tau_q, tau_r) from the commands aux[ATU..ATR], by the
    actuator ``kind`` (ACT_IDEAL: unchanged)."""
    tau = (aux[C.ATU], aux[C.ATP], aux[C.ATQ], aux[C.ATR])
    if kind == ACT_IDEAL:
        return tau
    return tau


@njit(cache=True, error_model="numpy")
def plant(kind, model, x, e, tau, tau_e, dx):
    """dx[0:12] of the plant ``kind`` under the inputs tau and the environment tau_e;
    e holds the sines, cosines and J1 of x (errors.error_coordinates)."""
    if kind == PLANT_CH13:
        plant_rhs_trig(model.vehicle, x, e[CF], e[SF], e[CT], e[ST], e[RJ : RJ + 9], tau, tau_e, dx)  # (13.1)

