"""The task logic of every MuJoCo Xi env over ``(num_envs, ...)`` arrays, for the batched env.

One ``Task`` per env class: what a step of its single env computes after the simulation (the
observation, the reward with v5's info terms, the termination), written once over the rows of
``mujoco.batch`` fields. ``TASKS`` maps each single env's class to its task, and the table's
entries read their weights and ranges from that env (``env._ctrl_cost_weight``, ...), so the
v5 keywords mean what they mean there.

Every row equals its single env to the last bit: the same operations in the same order, numpy
ufuncs where the single env uses numpy and Python floats where it uses Python floats (a Python
``x ** 2`` is the C library's ``pow``, which differs from numpy's ``x * x`` in a few cases in a
thousand); a vector norm goes through the same dot product as ``np.linalg.norm`` (``_norms``).
Resets are not here: each sub-env's own single env draws its start state (``batched``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from mvc_envs import mujoco_envs as v5
from mvc_envs.pendulum import PendulumXiEnv, angle_normalize


class Fields:
    """The batch's ``(nsim, ...)`` arrays by MjData field name, bound on first use."""

    def __init__(self, batch: Any) -> None:
        self._batch = batch

    def __getattr__(self, name: str) -> np.ndarray:
        value = self._batch.bind(name)
        setattr(self, name, value)  # bound once: later reads skip __getattr__
        return value


@dataclass
class PerEnv:
    """What differs between the sub-envs' models that a task reads, one row each."""

    body_mass: np.ndarray
    """(n, nbody): each model's ``body_mass``."""
    init_qpos: np.ndarray
    """(n, nq): each single env's ``init_qpos`` (a length edit lifts the robot)."""


@dataclass
class Step:
    """What a task gives for one step of every row."""

    obs: np.ndarray
    reward: np.ndarray
    terminated: np.ndarray | None
    info: dict[str, np.ndarray]


def _norms(x: np.ndarray) -> np.ndarray:
    """``np.linalg.norm`` of every row of ``x`` (n, k), by the dot product it computes."""
    return np.sqrt(np.matmul(x[:, None, :], x[:, :, None])[:, 0, 0])


def _squares(x: np.ndarray) -> np.ndarray:
    """``np.sum(np.square(row))`` of every row of ``x`` (n, ...), summed as numpy sums a row."""
    return np.sum(np.square(x).reshape(len(x), -1), axis=1)


def _pow2(x: np.ndarray) -> list[float]:
    """``x ** 2`` of every element as Python (and numpy's scalars) compute it: the C ``pow``."""
    return [v**2 for v in x.tolist()]


class Task:
    """The step logic of one env class over rows. ``env`` is the sub-envs' single env (its v5
    keywords are the same in every sub-env), ``f`` the batch's fields."""

    needs_contact_forces: ClassVar[bool] = False
    """Whether the task reads ``cfrc_ext``, which only ``mj_rnePostConstraint`` computes (the
    batched env calls it after the step, as Gymnasium's MuJoCo envs do)."""
    derived: ClassVar[tuple[str, ...]] = ()
    """The derived MjData fields the task reads: bound before the batch's first call, as a
    field bound between calls holds zeros until the next one."""

    def __init__(self, env: Any) -> None:
        self.env = env
        self.dt = env.dt

    def before(self, f: Fields, per: PerEnv) -> Any:
        """What the step needs from the state before the simulation (positions)."""
        return None

    def controls(self, action: np.ndarray) -> np.ndarray:
        """The controls an action sets (v5's ``do_simulation`` writes the action as it is)."""
        return action

    def step(self, f: Fields, before: Any, action: np.ndarray, per: PerEnv) -> Step:
        raise NotImplementedError

    def ctrl_cost(self, action: np.ndarray) -> np.ndarray:
        return self.env._ctrl_cost_weight * np.sum(np.square(action), axis=1)


class Forward(Task):
    """HalfCheetah, Hopper, Walker2d: x-velocity of the root, optional health."""

    clip_velocity: ClassVar[bool] = False
    healthy: ClassVar[bool] = False

    def before(self, f: Fields, per: PerEnv) -> np.ndarray:
        return f.qpos[:, 0].copy()

    def observe(self, f: Fields) -> np.ndarray:
        position = f.qpos[:, 1:] if self.env._exclude_current_positions_from_observation else f.qpos
        velocity = np.clip(f.qvel, -10, 10) if self.clip_velocity else f.qvel
        return np.concatenate((position, velocity), axis=1)

    def is_healthy(self, f: Fields) -> np.ndarray:
        env, qpos = self.env, f.qpos
        z, angle = qpos[:, 1], qpos[:, 2]
        min_z, max_z = env._healthy_z_range
        min_angle, max_angle = env._healthy_angle_range
        ok = (min_z < z) & (z < max_z) & (min_angle < angle) & (angle < max_angle)
        if hasattr(env, "_healthy_state_range"):  # the Hopper
            state = np.concatenate((qpos, f.qvel), axis=1)[:, 2:]
            low, high = env._healthy_state_range
            ok &= np.all((low < state) & (state < high), axis=1)
        return ok

    def step(self, f: Fields, before: Any, action: np.ndarray, per: PerEnv) -> Step:
        env = self.env
        x_after = f.qpos[:, 0].copy()
        x_velocity = (x_after - before) / self.dt
        obs = self.observe(f)
        forward = env._forward_reward_weight * x_velocity
        ctrl = self.ctrl_cost(action)
        info = {"x_position": x_after}
        terminated = None
        if self.healthy:
            healthy = self.is_healthy(f)
            survive = healthy * env._healthy_reward
            reward = (forward + survive) - ctrl
            terminated = ~healthy & bool(env._terminate_when_unhealthy)
            info["z_distance_from_origin"] = f.qpos[:, 1] - per.init_qpos[:, 1]
            info.update(x_velocity=x_velocity, reward_forward=forward, reward_ctrl=-ctrl,
                        reward_survive=survive)
        else:
            reward = forward - ctrl
            info.update(x_velocity=x_velocity, reward_forward=forward, reward_ctrl=-ctrl)
        return Step(obs, reward, terminated, info)


class HalfCheetah(Forward):
    pass


class Hopper(Forward):
    clip_velocity = True
    healthy = True


class Walker2d(Hopper):
    pass


class Swimmer(Task):
    def before(self, f: Fields, per: PerEnv) -> np.ndarray:
        return f.qpos[:, 0:2].copy()

    def step(self, f: Fields, before: Any, action: np.ndarray, per: PerEnv) -> Step:
        env = self.env
        xy_after = f.qpos[:, 0:2].copy()
        xy_velocity = (xy_after - before) / self.dt
        position = f.qpos[:, 2:] if env._exclude_current_positions_from_observation else f.qpos
        obs = np.concatenate([position, f.qvel], axis=1)
        forward = env._forward_reward_weight * xy_velocity[:, 0]
        ctrl = self.ctrl_cost(action)
        info = {"x_position": xy_after[:, 0], "y_position": xy_after[:, 1],
                "distance_from_origin": _norms(xy_after), "x_velocity": xy_velocity[:, 0],
                "y_velocity": xy_velocity[:, 1], "reward_forward": forward, "reward_ctrl": -ctrl}
        return Step(obs, forward - ctrl, None, info)


class Ant(Task):
    needs_contact_forces = True
    derived = ("xpos", "cfrc_ext")

    def __init__(self, env: Any) -> None:
        super().__init__(env)
        self.main_body = env.data.body(env._main_body).id

    def before(self, f: Fields, per: PerEnv) -> np.ndarray:
        return f.xpos[:, self.main_body, :2].copy()

    def step(self, f: Fields, before: Any, action: np.ndarray, per: PerEnv) -> Step:
        env, qpos, qvel = self.env, f.qpos, f.qvel
        xy_velocity = (f.xpos[:, self.main_body, :2].copy() - before) / self.dt
        low, high = env._contact_force_range
        contact_forces = np.clip(f.cfrc_ext, low, high)
        position = qpos[:, 2:] if env._exclude_current_positions_from_observation else qpos
        parts = [position, qvel]
        if env._include_cfrc_ext_in_observation:
            parts.append(contact_forces[:, 1:].reshape(len(qpos), -1))
        obs = np.concatenate(parts, axis=1)
        state = np.concatenate((qpos, qvel), axis=1)
        min_z, max_z = env._healthy_z_range
        healthy = np.isfinite(state).all(axis=1) & (min_z <= state[:, 2]) & (state[:, 2] <= max_z)
        forward = xy_velocity[:, 0] * env._forward_reward_weight
        survive = healthy * env._healthy_reward
        ctrl = self.ctrl_cost(action)
        contact = env._contact_cost_weight * _squares(contact_forces)
        reward = (forward + survive) - (ctrl + contact)
        info = {"x_position": qpos[:, 0].copy(), "y_position": qpos[:, 1].copy(),
                "distance_from_origin": _norms(qpos[:, 0:2]), "x_velocity": xy_velocity[:, 0],
                "y_velocity": xy_velocity[:, 1], "reward_forward": forward, "reward_ctrl": -ctrl,
                "reward_contact": -contact, "reward_survive": survive}
        return Step(obs, reward, ~healthy & bool(env._terminate_when_unhealthy), info)


class Humanoid(Task):
    """Humanoid and HumanoidStandup share the observation; the standup's reward differs."""

    needs_contact_forces = True
    derived = ("xipos", "cinert", "cvel", "qfrc_actuator", "cfrc_ext", "ten_length", "ten_velocity")

    def observe(self, f: Fields) -> np.ndarray:
        env, n = self.env, len(f.qpos)
        position = f.qpos[:, 2:] if env._exclude_current_positions_from_observation else f.qpos
        parts = [position, f.qvel]
        if env._include_cinert_in_observation is True:
            parts.append(f.cinert[:, 1:].reshape(n, -1))
        if env._include_cvel_in_observation is True:
            parts.append(f.cvel[:, 1:].reshape(n, -1))
        if env._include_qfrc_actuator_in_observation is True:
            parts.append(f.qfrc_actuator[:, 6:].reshape(n, -1))
        if env._include_cfrc_ext_in_observation is True:
            parts.append(f.cfrc_ext[:, 1:].reshape(n, -1))
        return np.concatenate(parts, axis=1)

    @staticmethod
    def mass_center(f: Fields, per: PerEnv) -> np.ndarray:
        """Gymnasium's ``mass_center`` of every row."""
        masses = per.body_mass
        return (np.sum(masses[:, :, None] * f.xipos, axis=1) / np.sum(masses, axis=1)[:, None])[:, 0:2].copy()

    def before(self, f: Fields, per: PerEnv) -> np.ndarray:
        return self.mass_center(f, per)

    def step(self, f: Fields, before: Any, action: np.ndarray, per: PerEnv) -> Step:
        env, qpos = self.env, f.qpos
        xy_velocity = (self.mass_center(f, per) - before) / self.dt
        obs = self.observe(f)
        min_z, max_z = env._healthy_z_range
        healthy = (min_z < qpos[:, 2]) & (qpos[:, 2] < max_z)
        forward = env._forward_reward_weight * xy_velocity[:, 0]
        survive = healthy * env._healthy_reward
        ctrl = env._ctrl_cost_weight * _squares(f.ctrl)
        min_cost, max_cost = env._contact_cost_range
        contact = np.clip(env._contact_cost_weight * _squares(f.cfrc_ext), min_cost, max_cost)
        reward = (forward + survive) - (ctrl + contact)
        info = {"x_position": qpos[:, 0].copy(), "y_position": qpos[:, 1].copy(),
                "tendon_length": f.ten_length.copy(), "tendon_velocity": f.ten_velocity.copy(),
                "distance_from_origin": _norms(qpos[:, 0:2]), "x_velocity": xy_velocity[:, 0],
                "y_velocity": xy_velocity[:, 1], "reward_survive": survive,
                "reward_forward": forward, "reward_ctrl": -ctrl, "reward_contact": -contact}
        return Step(obs, reward, ~healthy & bool(env._terminate_when_unhealthy), info)


class HumanoidStandup(Humanoid):
    def before(self, f: Fields, per: PerEnv) -> None:
        return None

    def step(self, f: Fields, before: Any, action: np.ndarray, per: PerEnv) -> Step:
        env, qpos = self.env, f.qpos
        pos_after = qpos[:, 2].copy()
        uph = (pos_after - 0) / env.model.opt.timestep
        ctrl = env._ctrl_cost_weight * _squares(f.ctrl)
        low, high = env._impact_cost_range
        impact = np.clip(env._impact_cost_weight * _squares(f.cfrc_ext), low, high)
        reward = uph - ctrl - impact + 1
        info = {"x_position": qpos[:, 0].copy(), "y_position": qpos[:, 1].copy(),
                "z_distance_from_origin": qpos[:, 2] - per.init_qpos[:, 2],
                "tendon_length": f.ten_length.copy(), "tendon_velocity": f.ten_velocity.copy(),
                "reward_linup": uph, "reward_quadctrl": -ctrl, "reward_impact": -impact}
        return Step(self.observe(f), reward, None, info)


class Reacher(Task):
    derived = ("xpos",)

    def __init__(self, env: Any) -> None:
        super().__init__(env)
        self.fingertip, self.target = env.data.body("fingertip").id, env.data.body("target").id

    def step(self, f: Fields, before: Any, action: np.ndarray, per: PerEnv) -> Step:
        env, qpos = self.env, f.qpos
        vec = f.xpos[:, self.fingertip] - f.xpos[:, self.target]
        reward_dist = -_norms(vec) * env._reward_dist_weight
        reward_ctrl = -np.square(action).sum(axis=1) * env._reward_control_weight
        theta = qpos[:, :2]
        obs = np.concatenate([np.cos(theta), np.sin(theta), qpos[:, 2:], f.qvel[:, :2], vec[:, :2]],
                             axis=1)
        info = {"reward_dist": reward_dist, "reward_ctrl": reward_ctrl}
        return Step(obs, reward_dist + reward_ctrl, None, info)


class Pusher(Task):
    derived = ("xpos",)

    def __init__(self, env: Any) -> None:
        super().__init__(env)
        self.tips, self.object, self.goal = (env.data.body(b).id for b in ("tips_arm", "object", "goal"))

    def step(self, f: Fields, before: Any, action: np.ndarray, per: PerEnv) -> Step:
        env, xpos = self.env, f.xpos
        tips, obj, goal = xpos[:, self.tips], xpos[:, self.object], xpos[:, self.goal]
        reward_near = -_norms(obj - tips) * env._reward_near_weight
        reward_dist = -_norms(obj - goal) * env._reward_dist_weight
        reward_ctrl = -np.square(action).sum(axis=1) * env._reward_control_weight
        obs = np.concatenate([f.qpos[:, :7], f.qvel[:, :7], tips, obj, goal], axis=1)
        info = {"reward_dist": reward_dist, "reward_ctrl": reward_ctrl, "reward_near": reward_near}
        return Step(obs, reward_dist + reward_ctrl + reward_near, None, info)


class InvertedPendulum(Task):
    def step(self, f: Fields, before: Any, action: np.ndarray, per: PerEnv) -> Step:
        obs = np.concatenate([f.qpos, f.qvel], axis=1)
        terminated = ~np.isfinite(obs).all(axis=1) | (np.abs(obs[:, 1]) > 0.2)
        reward = (~terminated).astype(np.int64)
        return Step(obs, reward.astype(np.float64), terminated, {"reward_survive": reward})


class InvertedDoublePendulum(Task):
    derived = ("site_xpos", "qfrc_constraint")

    def step(self, f: Fields, before: Any, action: np.ndarray, per: PerEnv) -> Step:
        env, qpos, qvel = self.env, f.qpos, f.qvel
        x, y = f.site_xpos[:, 0, 0].copy(), f.site_xpos[:, 0, 2].copy()
        obs = np.concatenate([qpos[:, :1], np.sin(qpos[:, 1:]), np.cos(qpos[:, 1:]),
                              np.clip(qvel, -10, 10), np.clip(f.qfrc_constraint, -10, 10)[:, :1]], axis=1)
        terminated = y <= 1
        # Python floats, as v5 computes its penalties from numpy scalars (``x ** 2`` is pow).
        dist = np.array([0.01 * a + b for a, b in zip(_pow2(x), _pow2(y - 2), strict=True)])
        vel = np.array([0.001 * a + 0.005 * b
                        for a, b in zip(_pow2(qvel[:, 1]), _pow2(qvel[:, 2]), strict=True)])
        alive = env._healthy_reward * (~terminated).astype(np.float64)
        info = {"reward_survive": alive, "distance_penalty": -dist, "velocity_penalty": -vel}
        return Step(obs, alive - dist - vel, terminated, info)


class Pendulum(Task):
    """``PendulumXi-v0``: Pendulum-v1's reward and speed clip, in Python floats as its step."""

    def before(self, f: Fields, per: PerEnv) -> tuple[list[float], list[float]]:
        return f.qpos[:, 0].tolist(), f.qvel[:, 0].tolist()

    def controls(self, action: np.ndarray) -> np.ndarray:
        high = self.env.max_torque
        return np.array([min(max(u, -high), high) for u in action[:, 0].tolist()])[:, None]

    def step(self, f: Fields, before: Any, action: np.ndarray, per: PerEnv) -> Step:
        env = self.env
        thetas, dots = before
        us = f.ctrl[:, 0].tolist()
        cost = np.array([angle_normalize(t) ** 2 + 0.1 * d**2 + 0.001 * u**2
                         for t, d, u in zip(thetas, dots, us, strict=True)])
        qpos, qvel = f.qpos, f.qvel
        fast = np.flatnonzero(np.abs(qvel[:, 0]) > env.max_speed)
        for i in fast.tolist():  # Pendulum-v1 clips the speed before the position update
            new_dot = math.copysign(env.max_speed, float(qvel[i, 0]))
            qvel[i, 0] = new_dot
            qpos[i, 0] = thetas[i] + new_dot * env.model.opt.timestep
        obs = np.array([[math.cos(t), math.sin(t), d]
                        for t, d in zip(qpos[:, 0].tolist(), qvel[:, 0].tolist(), strict=True)],
                       dtype=np.float32)
        return Step(obs, -cost, None, {})


TASKS: dict[type, type[Task]] = {
    PendulumXiEnv: Pendulum,
    v5.ReacherXiEnv: Reacher,
    v5.InvertedPendulumXiEnv: InvertedPendulum,
    v5.InvertedDoublePendulumXiEnv: InvertedDoublePendulum,
    v5.HalfCheetahXiEnv: HalfCheetah,
    v5.HopperXiEnv: Hopper,
    v5.Walker2dXiEnv: Walker2d,
    v5.AntXiEnv: Ant,
    v5.SwimmerXiEnv: Swimmer,
    v5.HumanoidXiEnv: Humanoid,
    v5.HumanoidStandupXiEnv: HumanoidStandup,
    v5.PusherXiEnv: Pusher,
}
"""Single env class -> its task over rows."""


def task_of(cls: type) -> type[Task] | None:
    """The task of an env class (or of a subclass of one), or None."""
    for klass in cls.__mro__:
        if klass in TASKS:
            return TASKS[klass]
    return None
