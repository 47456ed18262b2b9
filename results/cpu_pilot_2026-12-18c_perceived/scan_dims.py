"""Where a scan biped's checkpoint holds its height-scan rays in rsl-rl's observation normalisers, from its run's
config.json ``obs`` (``env.stairs_env``'s layout): the actor normalises the policy group, its scan last; the critic
the policy group, then the critic group [base_lin_vel_b (3), the privileged scan], then the contact group. Imported
by scan_std_floor.py and offset_warmstart.py.
"""

from newton_stairs.kernels.height_scan import make_scan_pattern

SCALE = 5.0  # the height scan's observation scale (env.stairs_env.policy_terms, the critic layout)


def scan_spans(obs: dict, policy_dim: int) -> dict[str, list[tuple[int, int]]]:
    """{"actor": [(lo, hi)], "critic": [(lo, hi), (lo, hi)]}: the normaliser dims of the policy scan (and, in the
    critic, of its privileged scan) for a policy group of ``policy_dim`` entries."""
    rays = len(make_scan_pattern(obs["height_scan_px"], obs["height_scan_py"]))
    critic_rays = len(make_scan_pattern(obs["critic_scan_px"], obs["height_scan_py"]))
    policy_scan = (policy_dim - rays, policy_dim)
    return {"actor": [policy_scan], "critic": [policy_scan, (policy_dim + 3, policy_dim + 3 + critic_rays)]}
