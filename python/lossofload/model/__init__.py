"""The multibody model: bodies, the tandem lift and its force models, states, and the
time-domain simulation by lol-core (conventions: docs/conventions.md)."""
from .bodies import RigidBody
from .state import COORDINATES, Phase, SeedState, State, Support
from .linear import LinearHydrostatics
from .damping import RollDamping
from .lift import TandemLift, load_cog_plan
from ..errors import SimulationError
from .simulation import simulate, simulate_many

__all__ = ["RigidBody", "COORDINATES", "SeedState", "State", "LinearHydrostatics", "RollDamping", "TandemLift",
           "load_cog_plan", "Phase", "Support", "SimulationError", "simulate", "simulate_many"]
