"""The stair-locomotion environment: :class:`StairsEnv`, an rsl-rl ``VecEnv``."""

from newton_stairs.env.stairs_env import StairsEnv

__all__ = ["StairsEnv"]
