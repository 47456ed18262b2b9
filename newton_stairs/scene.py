"""N worlds of robot + stairs in Newton: build, finalize, SolverMuJoCo, wheel contact sensing, graph capture.

Every world holds one robot and one staircase at the same origin; Newton keeps worlds from colliding
with each other, so no spacing is needed (NEWTON_NOTES.md). Worlds whose stairs share parameters are
replicated in one batched call per group.

Contact forces on the wheels (wheeled biped) or feet (biped) come from Newton's ``SensorContact`` fed
by SolverMuJoCo's ``CONTACT_F`` observable (MuJoCo's own contacts; the CollisionPipeline only provides
the contact storage): ``scene.contact_forces`` is a ``(world_count, 2)`` array of ``wp.vec3`` [N] in
world frame, left first, updated once per control step (after the last substep) inside the captured
graph.
"""

from __future__ import annotations

import itertools
import time
from collections.abc import Sequence
from dataclasses import dataclass

from newton_stairs.assets import RobotInfo, load_robot
from newton_stairs.authoring.stairs import StairsParams, author_stairs
from newton_stairs.config import RobotCfg, SimCfg

CONTACT_SHAPES = {"wheeled_biped": "*_wheel_link/*", "biped": "*_foot_link/*"}
"""Shapes whose contact forces the scene senses, per robot kind (two per robot, left first)."""
FORBIDDEN_SHAPES = ["*/base/*", "*_thigh_link/*"]
"""Shapes that must not touch anything: base, then left and right thigh."""
DEFAULT_NJMAX = {"biped": 128}
"""Constraint rows per world MuJoCo Warp gets where ``sim.njmax`` is None, per robot kind (others: Newton's sizing).

Newton sizes the biped's rows at 64 (MuJoCo Warp's default for a scene without height fields); rows past
``njmax`` are dropped, so a foot loses contacts. The 12-17e scan biped on a 2 cm first rung peaked at 72
(``tools/solver_capacity.py``); the wheeled biped at 24, under its 64."""
HOLD_STIFFNESS = 200.0
"""[N m/rad] of a held joint (a wheel locked for the teacher task)."""
HOLD_DAMPING = 5.0
"""[N m s/rad]"""


@dataclass
class BuildTimes:
    """Wall times of scene construction [s]."""

    builder: float
    finalize: float
    solver: float
    capture: float


class Scene:
    """A finalized Newton model of ``world_count`` worlds with its solver, states and control.

    ``step()`` advances one control step (``sim.decimation`` substeps of ``sim.physics_dt``); with
    ``sim.use_graph`` the substeps (and the contact sensor update) replay from a captured graph.
    """

    def __init__(
        self,
        robot: RobotCfg,
        stairs: StairsParams | Sequence[StairsParams] | None,
        world_count: int,
        device: str | None = None,
        sim: SimCfg | None = None,
        *,
        held_joints: Sequence[str] = (),
        forbidden_contacts: bool = False,
    ):
        import newton
        import warp as wp

        if world_count < 1:
            raise ValueError(f"world_count must be >= 1, got {world_count}")
        if stairs is None or isinstance(stairs, StairsParams):
            stairs = [stairs] * world_count
        if len(stairs) != world_count:
            raise ValueError(f"stairs: expected one StairsParams per world ({world_count}), got {len(stairs)}")
        self.sim = sim or SimCfg()
        self.device = wp.get_device(device)
        self.world_count = world_count
        self.stairs = tuple(stairs)

        t0 = time.perf_counter()
        robot_builder = newton.ModelBuilder()
        self.robot: RobotInfo = load_robot(
            robot_builder, robot.resolved_usd_path, robot.kind, floating=not robot.fixed_base
        )
        if not robot.fixed_base:
            spawn_z = self.robot.standing_base_height + robot.spawn_height_margin
            robot_builder.joint_q[0:7] = [0.0, 0.0, spawn_z, 0.0, 0.0, 0.0, 1.0]
        self._hold_joints(robot_builder, held_joints)

        builder = newton.ModelBuilder()
        for params, group in itertools.groupby(self.stairs):
            count = len(list(group))
            world = newton.ModelBuilder()
            world.add_builder(robot_builder)
            if params is None:
                world.add_ground_plane()
            else:
                world.add_usd(author_stairs(params))
            builder.replicate(world, count)
        t1 = time.perf_counter()
        self.model = builder.finalize(device=self.device)
        t2 = time.perf_counter()

        s = self.sim
        self.solver = newton.solvers.SolverMuJoCo(
            self.model,
            iterations=s.iterations,
            ls_iterations=s.ls_iterations,
            enable_multiccd=s.enable_multiccd,
            nconmax=s.nconmax,
            njmax=s.njmax if s.njmax is not None else DEFAULT_NJMAX.get(robot.kind),
            use_mujoco_contacts=True,
        )
        self.state_0 = self.model.state()
        self.state_1 = self.model.state()
        self.control = self.model.control()
        newton.eval_fk(self.model, self.model.joint_q, self.model.joint_qd, self.state_0)

        pipeline = newton.CollisionPipeline(
            self.model, rigid_contact_max=self.solver.get_max_contact_count(), soft_contact_max=0
        )
        self.contacts = pipeline.contacts()
        self.sensor = newton.sensors.SensorContact(
            self.model, sensing_shapes=CONTACT_SHAPES[self.robot.kind], request_contact_attributes=False
        )
        # Base and thighs touching anything ends an episode (a fall), sensed the same way.
        self.forbidden_sensor = (
            newton.sensors.SensorContact(self.model, sensing_shapes=FORBIDDEN_SHAPES, request_contact_attributes=False)
            if forbidden_contacts
            else None
        )
        kinds = set(self.sensor.solver_observable_kinds) | {
            self.solver.ObservableKind.QFRC_ACTUATOR,
            self.solver.ObservableKind.OVERFLOW,
        }
        self.observables = self.solver.observables(kinds=kinds, contacts=self.contacts)
        self.solver_overflows = wp.zeros(1, dtype=wp.int32, device=self.device)
        """(1,) int32 running count of world-substeps in which a solver or collision buffer overflowed (contacts
        or constraint rows dropped, an EPA horizon cut short: raise ``sim.njmax`` / ``sim.nconmax``)."""
        from mujoco_warp import OverflowType

        # every bit but the solver's iteration limits (a step that did not converge dropped nothing)
        self._capacity_bits = ~int(OverflowType.ITERATIONS | OverflowType.LS_ITERATIONS)
        t3 = time.perf_counter()
        self.graph = None
        if s.use_graph:
            self._simulate()  # warm-up outside the capture compiles every kernel first
            with wp.ScopedCapture(device=self.device) as capture:
                self._simulate()
            self.graph = capture.graph
            self.reset_state()
            self.solver_overflows.zero_()  # the warm-up's substeps are not the run's
        t4 = time.perf_counter()
        self.build_times = BuildTimes(t1 - t0, t2 - t1, t3 - t2, t4 - t3)

    # ----------------------------------------------------------------------------------------------
    @property
    def contact_forces(self):
        """Contact force on each wheel (wheeled biped) or foot (biped) [N], world frame, ``(world_count, 2)``
        vec3, left first; a view of the sensor's buffer, valid after :meth:`step`."""
        return self.sensor.total_force.reshape((self.world_count, 2))

    @property
    def forbidden_forces(self):
        """Contact force on the base and each thigh [N], world frame, ``(world_count, 3)`` vec3 (or None)."""
        if self.forbidden_sensor is None:
            return None
        return self.forbidden_sensor.total_force.reshape((self.world_count, -1))

    @property
    def joint_torque(self):
        """Actuator torque per DoF [N m] of the last substep, ``(world_count, dofs_per_world)`` float view
        (SolverMuJoCo's ``qfrc_actuator`` observable, Newton DoF order; the free joint's 6 entries are 0)."""
        return self.observables.qfrc_actuator.reshape((self.world_count, -1))

    def _hold_joints(self, builder, names: Sequence[str]) -> None:
        """Turns the named joints into stiff position holds at their default angle (the teacher's wheels)."""
        import newton

        for name in names:
            if name not in self.robot.dof_joints:
                raise ValueError(f"held_joints: no joint {name!r} (joints: {', '.join(self.robot.dof_joints)})")
            k = self.robot.dof_joints.index(name)
            dof, coord = self.robot.dof_offset + k, self.robot.coord_offset + k
            builder.joint_target_mode[dof] = int(newton.JointTargetMode.POSITION)
            builder.joint_target_ke[dof] = HOLD_STIFFNESS
            builder.joint_target_kd[dof] = HOLD_DAMPING
            builder.joint_target_q[coord] = builder.joint_q[coord]

    def reset_state(self) -> None:
        """All worlds back to the model's initial joint state (spawn pose, default joint angles)."""
        import newton

        self.state_0.joint_q.assign(self.model.joint_q)
        self.state_0.joint_qd.assign(self.model.joint_qd)
        newton.eval_fk(self.model, self.state_0.joint_q, self.state_0.joint_qd, self.state_0)

    def _simulate(self) -> None:
        from newton_stairs.kernels.metrics import count_solver_overflows

        dt = self.sim.physics_dt
        for _ in range(self.sim.decimation):
            self.solver.step(self.state_0, self.state_1, self.control, self.contacts, dt, observables=self.observables)
            count_solver_overflows(self.observables.overflow, self.solver_overflows, bits=self._capacity_bits)
            self.state_0, self.state_1 = self.state_1, self.state_0
        if self.sim.decimation % 2:
            # An odd substep count leaves the result in the other buffer; copy so every replay of the
            # graph reads and writes the same arrays.
            self.state_1.assign(self.state_0)
            self.state_0, self.state_1 = self.state_1, self.state_0
        self.sensor.update(self.state_0, self.contacts, observables=self.observables)
        if self.forbidden_sensor is not None:
            self.forbidden_sensor.update(self.state_0, self.contacts, observables=self.observables)

    def step(self) -> None:
        """Advances one control step; no host synchronisation."""
        import warp as wp

        if self.graph is not None:
            wp.capture_launch(self.graph)
        else:
            self._simulate()
