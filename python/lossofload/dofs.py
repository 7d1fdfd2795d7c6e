"""The six rigid-body degrees of freedom: their names and order, the one list every
module uses (docs/conventions.md: surge, sway, heave along x, y, z; roll, pitch, yaw
about them)."""
from __future__ import annotations

from .errors import InputError

DOF_NAMES = ("Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw")
#: a DOF's index by its lower-case name
DOF_INDEX = {name.lower(): k for k, name in enumerate(DOF_NAMES)}


def dof_name(name: str) -> str:
    """The DOF's name as in `DOF_NAMES`, whatever its case and surrounding blanks, or an
    InputError naming the unknown one."""
    try:
        return DOF_NAMES[DOF_INDEX[str(name).strip().lower()]]
    except KeyError:
        raise InputError(
            f"unknown degree of freedom {name!r}: expected one of {', '.join(DOF_NAMES)}"
        ) from None
