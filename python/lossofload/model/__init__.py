"""The multibody model: bodies, the tandem lift and its force models, states, and the
time-domain simulation by lol-core (conventions: docs/conventions.md)."""
from .bodies import RigidBody
from .state import COORDINATES, SeedState, State
from .linear import LinearHydrostatics
from .damping import RollDamping
from .lift import TandemLift, load_cog_plan
from .simulation import SimulationError, simulate, simulate_many

__all__ = ["RigidBody", "COORDINATES", "SeedState", "State", "LinearHydrostatics", "RollDamping", "TandemLift",
           "load_cog_plan", "SimulationError", "simulate", "simulate_many"]
