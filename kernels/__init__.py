"""Warp kernels of newton-stairs and their plain-Python launchers (installed as ``newton_stairs.kernels``).

One module per concern, each kernel beside the launcher the env calls:

- ``contact_gate``: wheel contact forces -> gate_up, gate_down and the BC weight w
  (contact-guided PPO-BC seed, eqs. 4-6).
- ``height_scan``: scan pattern ahead of the base and base-minus-terrain heights from one shared
  height grid (prior-knowledge seed, x_ext); terrain height under the base.
- ``rewards``: the prior-knowledge reward terms (eqs. 1-8) and the contact-guided minimal reward,
  per-term outputs plus a weighted total; the one per-step bookkeeping kernel.
- ``observations``: ``ObsLayout`` (term sizes -> offsets) and one kernel that fills a group's
  ``(world_count, obs_dim)`` buffer.
- ``metrics``: non-finite state detection, fall detection, stair success flags, cost of transport
  (prior-knowledge seed, eq. 10).
- ``joints``: clipped actions (action order) -> joint position/velocity targets; joint state gathered
  into action order.
- ``stairs_layout``: a world's terrain level -> its stair boxes' shape transforms and scales, height-grid
  offset and last-riser x, at reset.
- ``curriculum``: terrain levels (legged_gym rule) and the command range widened on tracking
  (prior-knowledge seed), on device at reset.
- ``commands``: the per-step yaw-rate command that holds a heading (legged_gym's heading command).
- ``resets``: world resets (spawn noise, commands), done flags, pushes, and the device RNG seed that
  keeps captured graphs drawing fresh numbers.

Conventions shared by every module: Z up, gravity (0, 0, -9.81) m/s^2, SI units; base pose
``wp.transform`` and base velocity ``wp.spatial_vector`` (linear first, both world frame, Newton 1.8);
per-world joint quantities ``wp.array2d[float]`` of shape (world_count, joint_count) that may be
strided views; a world mask is an int32 array (world_count,) where zero leaves that world's outputs
untouched (the per-step launchers take it as ``mask``; the reset-time ones take the env's ``reset_mask``).
Launchers only read array metadata before ``wp.launch``: no host synchronisation.

Importing this package imports nothing; the submodules import warp and numpy only and never call
``wp.init`` or launch at import time.
"""
