"""The plant part: the vehicle's equations of motion, (eta', nu') = f(x, tau, tau_E).

The kinds are the entries of :data:`PLANTS`, chosen by the vehicle file: the key
``plant: torpedo`` for the full model, none for the chapter's diagonal one. The kinematics (13.2) that every plant
shares live in :mod:`auvpf.plants.kinematics`.
"""

from __future__ import annotations

from auvpf.registry import Kind, Registry

__all__ = ["PLANTS", "PLANT_DIAGONAL", "PLANT_TORPEDO"]

PLANTS: Registry[Kind] = Registry(
    "plant",
    (
        Kind(
            "diagonal",
            "the chapter's model class (13.1)-(13.9): diagonal mass and damping, restoring moments, the inputs "
            "as a surge force and three moments (auvpf.plants.diagonal)",
        ),
        Kind(
            "torpedo",
            "the full model of a torpedo AUV (Fossen 2021 sec. 8.4.2, as PythonVehicleSimulator's REMUS 100): "
            "coupled mass matrix, Coriolis from it, hull lift and drag, cross-flow drag, a propeller and fins "
            "(a vehicle file with plant: torpedo; auvpf.plants.torpedo)",
        ),
    ),
)
"""The plant kinds, by name."""

PLANT_DIAGONAL = PLANTS.code("diagonal")
PLANT_TORPEDO = PLANTS.code("torpedo")
