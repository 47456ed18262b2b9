"""Learning algorithms: extensions of rsl-rl-lib (PPO with behaviour cloning, left/right symmetry functions).

Import the modules themselves (``newton_stairs.algorithms.ppo_bc``); this package imports nothing so that the
numpy-only symmetry functions stay cheap to load.
"""
