"""Type stubs of the lol-core binding (crates/lol-py). Internal: use the package API."""

from collections.abc import Sequence
from typing import Literal, overload

import numpy as np
import numpy.typing as npt
from typing_extensions import Self, final

__all__ = ["ConvolutionRadiation", "HydrostaticTable", "LinearHydrostatics", "RollDamping", "StateSpaceRadiation",
           "System", "__version__", "channels", "check_rigid_body", "hanging_load",
           "tait_bryan_angles"]

__version__: str

_F64 = npt.NDArray[np.float64]

@final
class LinearHydrostatics:
    def __new__(cls, stiffness: npt.NDArray[np.float64], buoyancy: float, z_ref: float, roll_ref: float,
                 pitch_ref: float) -> Self: ...

@final
class HydrostaticTable:
    def __new__(cls, z0: float, dz: float, nz: int, nheel: int, trim0: float, dtrim: float, ntrim: int,
                 hermite: npt.NDArray[np.float64], potential_hermite: npt.NDArray[np.float64] | None,
                 cog_to_reference: npt.NDArray[np.float64]) -> Self: ...
    def placed(self, cog_to_reference: npt.NDArray[np.float64]) -> HydrostaticTable: ...
    def level_heave(self, weight: float, heel: _F64, trim: _F64) -> _F64: ...
    @overload
    def evaluate(self, z: _F64, heel: _F64, trim: _F64, gradient: Literal[False] = False) -> _F64: ...
    @overload
    def evaluate(self, z: _F64, heel: _F64, trim: _F64, gradient: Literal[True]) -> tuple[_F64, _F64]: ...
    @overload
    def evaluate(self, z: _F64, heel: _F64, trim: _F64, gradient: bool = False) -> _F64 | tuple[_F64, _F64]: ...
    @overload
    def potential(self, z: _F64, heel: _F64, trim: _F64, gradient: Literal[False] = False) -> _F64 | None: ...
    @overload
    def potential(self, z: _F64, heel: _F64, trim: _F64, gradient: Literal[True]) -> tuple[_F64, _F64] | None: ...
    @overload
    def potential(self, z: _F64, heel: _F64, trim: _F64,
                  gradient: bool = False) -> _F64 | tuple[_F64, _F64] | None: ...

@final
class StateSpaceRadiation:
    def __new__(cls, influenced: list[int], radiating: list[int], poles: list[tuple[float, float]],
                 residues: list[tuple[float, float]], weights: list[float],
                 added_mass_inf: npt.NDArray[np.float64], cog_to_reference: npt.NDArray[np.float64]) -> Self: ...
    @property
    def n_states(self) -> int: ...

@final
class ConvolutionRadiation:
    def __new__(cls, kernel: npt.NDArray[np.float64], dt: float, added_mass_inf: npt.NDArray[np.float64],
                 cog_to_reference: npt.NDArray[np.float64]) -> Self: ...

@final
class RollDamping:
    def __new__(cls, linear: float, quadratic: float) -> Self: ...

_State = tuple[str, npt.NDArray[np.float64], npt.NDArray[np.float64], float]
_Run = tuple[npt.NDArray[np.float64], npt.NDArray[np.float64] | None, _State]
#: outcomes by name (lol_core::sweep::Outcome): "delay", "failed", "roll_max", ... (bool flags, float values)
_Outcomes = dict[str, npt.NDArray[np.float64] | npt.NDArray[np.bool_]]
_ForceModel = LinearHydrostatics | HydrostaticTable | StateSpaceRadiation | ConvolutionRadiation | RollDamping

@final
class System:
    def __new__(cls, ship_mass: float, ship_inertia: npt.NDArray[np.float64], load_mass: float,
                 load_inertia: npt.NDArray[np.float64], crane_tips: npt.NDArray[np.float64],
                 eyes: npt.NDArray[np.float64], hook_length: float, gravity: float,
                 forces: list[_ForceModel]) -> Self: ...
    @property
    def n_extra(self) -> int: ...
    @property
    def state_offsets(self) -> list[int]: ...
    def initial_extra(self, kind: str, state: npt.NDArray[np.float64], time: float) -> npt.NDArray[np.float64]: ...
    def check_tandem_geometry(self) -> None: ...
    def static_state(self, support: str, start: tuple[float, float, float] | None = None
                     ) -> tuple[npt.NDArray[np.float64], tuple[float, float]]: ...
    def metacentric_height(self, support: str) -> tuple[float, npt.NDArray[np.float64], float,
                                                        npt.NDArray[np.float64]]: ...
    def seed_state(self, y: npt.NDArray[np.float64], ydot: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]: ...
    def run(self, kind: str, state: npt.NDArray[np.float64], extra: npt.NDArray[np.float64], time: float,
            delay: float | None, duration: float, dt: float, output_every: int = 1,
            record_states: bool = False) -> _Run: ...
    def sweep_delays(self, state: npt.NDArray[np.float64], extra: npt.NDArray[np.float64], time: float,
                     delays: list[float], duration: float, dt: float, side: float, capsize_angle: float,
                     early_stop: tuple[float, int] | None = None) -> _Outcomes: ...
    def sample_configurations(self, crane_tips: npt.NDArray[np.float64], hook_lengths: npt.NDArray[np.float64],
                              delays: npt.NDArray[np.float64], duration: float, dt: float, side: float,
                              capsize_angle: float, early_stop: tuple[float, int] | None = None) -> _Outcomes: ...
    def run_many(self, kind: str, state: npt.NDArray[np.float64], extra: npt.NDArray[np.float64], time: float,
                 delays: Sequence[float | None], duration: float, dt: float, output_every: int = 1,
                 record_states: bool = False) -> list[_Run]: ...

def channels() -> list[tuple[str, int]]: ...
def check_rigid_body(name: str, mass: float, inertia: npt.NDArray[np.float64]) -> None: ...
def hanging_load(crane_tips: npt.NDArray[np.float64], eyes: npt.NDArray[np.float64], hook_length: float
                 ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], npt.NDArray[np.float64]]: ...
def tait_bryan_angles(quaternions: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]: ...
