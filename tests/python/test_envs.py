"""The Gymnasium environments dualhex/Hover-v0 and dualhex/Track-v0 and their vector form.

Needs the plugin library (DUALHEX_PLUGIN_LIB or the checkout's build/plugin/) and the package
(PYTHONPATH=python). Run:
  PYTHONPATH=python DUALHEX_PLUGIN_LIB=build/plugin/libdualhex_plugin.so .venv/bin/python -m pytest -q tests/python/test_envs.py
"""

import warnings

import gymnasium as gym
import mujoco
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import dualhex.envs as E
from dualhex.envs import _model

G = 9.8  # m/s^2, scene gravity


@pytest.mark.parametrize("env_id", ["dualhex/Hover-v0", "dualhex/Track-v0"])
def test_check_env_passes_without_warnings(env_id):
    env = gym.make(env_id)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped)
    # gymnasium's checker reports API doubts (infinite bounds, dtypes, non-determinism, ...)
    # as warnings: none expected.
    assert [str(w.message) for w in caught] == []
    env.close()


def rollout(env, seed, actions):
    obs, _ = env.reset(seed=seed)
    out = [obs]
    rewards = []
    for a in actions:
        obs, r, terminated, truncated, _ = env.step(a)
        out.append(obs)
        rewards.append(r)
        if terminated or truncated:
            break
    return np.array(out), np.array(rewards)


@pytest.mark.parametrize("env_id,dim", [("dualhex/Hover-v0", 6), ("dualhex/Track-v0", 4)])
def test_seeded_reset_reproducible(env_id, dim):
    rng = np.random.default_rng(0)
    if dim == 6:  # commands about hover, so the episode lasts
        actions = (0.709 + 0.02 * rng.uniform(-1, 1, (80, 6))).astype(np.float32)
    else:
        actions = rng.uniform(-1, 1, (80, 4)).astype(np.float32)
    a_obs, a_rew = rollout(gym.make(env_id), 7, actions)
    b_obs, b_rew = rollout(gym.make(env_id), 7, actions)  # a second environment
    env = gym.make(env_id)
    rollout(env, 99, actions)
    c_obs, c_rew = rollout(env, 7, actions)  # the same environment after another episode
    assert len(a_obs) == 81
    # Exact: the episode is a function of the seed and the actions alone.
    for obs, rew in ((b_obs, b_rew), (c_obs, c_rew)):
        assert np.array_equal(a_obs, obs)
        assert np.array_equal(a_rew, rew)
    d_obs, _ = rollout(gym.make(env_id), 8, actions)
    assert not np.array_equal(a_obs[1], d_obs[1])  # another seed, another episode


def sequential(env_id, kwargs, seed, actions, max_steps):
    """One single environment through the same actions, with the vector's next-step autoreset."""
    env = gym.make(env_id, max_episode_steps=max_steps, **kwargs)
    obs, _ = env.reset(seed=seed)
    out, rew, term, trunc = [obs], [], [], []
    done = False
    for a in actions:
        if done:
            obs, _ = env.reset()
            r, te, tr, done = 0.0, False, False, False
        else:
            obs, r, te, tr, _ = env.step(a)
            done = te or tr
        out.append(obs)
        rew.append(r)
        term.append(te)
        trunc.append(tr)
    return np.array(out), np.array(rew), np.array(term), np.array(trunc)


@pytest.mark.parametrize("env_id,cls,n,steps,max_steps", [("dualhex/Hover-v0", E.HoverVectorEnv, 3, 130, 60),
                                                           ("dualhex/Track-v0", E.TrackVectorEnv, 2, 70, 40)])
def test_vector_equals_sequential(env_id, cls, n, steps, max_steps):
    rng = np.random.default_rng(1)
    if cls is E.HoverVectorEnv:
        actions = (0.709 + 0.03 * rng.uniform(-1, 1, (steps, n, 6))).astype(np.float32)
        actions[:, 1] = 0.0  # environment 1 falls: terminated after about 0.47 s (< 60 steps), then autoreset
    else:
        actions = rng.uniform(-1, 1, (steps, n, 4)).astype(np.float32)
    venv = cls(num_envs=n, nthread=2, max_episode_steps=max_steps)
    obs, _ = venv.reset(seed=20)
    v_obs, v_rew, v_term, v_trunc = [obs], [], [], []
    for a in actions:
        obs, r, te, tr, _ = venv.step(a)
        v_obs.append(obs)
        v_rew.append(r)
        v_term.append(te)
        v_trunc.append(tr)
    v_obs, v_rew, v_term, v_trunc = map(np.array, (v_obs, v_rew, v_term, v_trunc))
    venv.close()
    for i in range(n):
        s_obs, s_rew, s_term, s_trunc = sequential(env_id, {}, 20 + i, actions[:, i], max_steps)
        # Exact: two C++ threads stepping the N mjData through mujoco.rollout compute what N
        # environments stepping alone with mj_step compute, float for float.
        assert np.array_equal(v_obs[:, i], s_obs), i
        assert np.array_equal(v_rew[:, i], s_rew), i
        assert np.array_equal(v_term[:, i], s_term), i
        assert np.array_equal(v_trunc[:, i], s_trunc), i
    assert v_trunc.sum() >= n  # every environment reached its time limit at least once
    if cls is E.HoverVectorEnv:
        assert v_term[:, 1].any()  # and the falling one terminated (the autoreset after it is covered)


def test_make_vec_gives_the_threaded_vector():
    venv = gym.make_vec("dualhex/Hover-v0", num_envs=2, vectorization_mode="vector_entry_point")
    assert isinstance(venv.unwrapped, E.HoverVectorEnv)
    obs, _ = venv.reset(seed=0)
    assert obs.shape == (2, 32)
    venv.close()


def test_hover_reward_formula():
    assert E.hover_reward(np.zeros(3), np.zeros(3), np.zeros(3), 0.0) == 1.0  # the documented maximum
    # 1 - |(0.3, 0.4, 0)| - 0.1 |(0, 0, 1)| - 0.05 |(0, 0, 2)| - 0.5 * 0.2 = 1 - 0.5 - 0.1 - 0.1 - 0.1
    r = E.hover_reward(np.array([0.3, 0.4, 0.0]), np.array([0.0, 0.0, 1.0]), np.array([0.0, 0.0, 2.0]), 0.2)
    assert abs(r - 0.2) < 1e-15  # rounding of the four terms only


def test_hover_at_the_reference_gets_the_maximum_reward():
    env = E.HoverEnv(init_position=0.0, init_velocity=0.0, init_attitude_deg=0.0)
    obs, info = env.reset(seed=0)
    veh = env.task.veh
    assert np.max(np.abs(obs[0:3])) < 1e-12 and info["tilt"] == 0.0  # at the target, level
    # Rotors at hover speed from the start (the pre-roll): w / w_max = the hover command's, to
    # the ESC loop's steady-state error (1e-5 of w_max, 0.02 rad/s).
    assert np.max(np.abs(obs[26:32] - env.hover_command)) < 1e-5
    u = np.full(6, env.hover_command, np.float32)
    rewards, errors = [], []
    for _ in range(100):  # 1 s
        obs, r, terminated, truncated, info = env.step(u)
        rewards.append(r)
        errors.append(info["position_error"])
        assert not terminated
    # The hover command sits on the DShot grid, up to 0.5/1999 of w_max from the exact hover
    # speed: up to 1e-3 of the weight, so an acceleration up to 0.0098 m/s^2 and, in 1 s, up to
    # 4.9 mm and 9.8 mm/s. The reward stays within those of its maximum 1 (and never above it).
    print(f"\nhover command for 1 s: reward min {min(rewards):.6f}, max error {max(errors) * 1e3:.4f} mm")
    assert max(rewards) <= 1.0
    assert min(rewards) > 1.0 - 4.9e-3 - 0.1 * 9.8e-3
    assert max(errors) < 4.9e-3
    assert np.allclose(env.task.target, [0.0, 0.0, 1.5])
    assert veh.mass > 0.7  # the vehicle the formula of hover_speed used: 0.8 kg (models/dualhex.xml)


def test_hover_termination_when_it_falls():
    env = E.HoverEnv(init_position=0.0, init_velocity=0.0, init_attitude_deg=0.0)
    env.reset(seed=0)
    steps = 0
    while True:
        steps += 1
        _, _, terminated, _, info = env.step(np.zeros(6, np.float32))  # all rotors off
        if terminated:
            break
        assert steps < 100
    print(f"\nall commands 0: terminated after {steps} steps, |e_p| = {info['position_error']:.4f} m")
    # |e_p| > 1 m terminates. Free fall covers 1 m in sqrt(2 / 9.8) = 0.452 s, so not before step
    # 46 (10 ms steps); the rotors brake down from hover within about 0.1 s, so well before 60.
    assert 46 <= steps <= 60
    assert info["position_error"] > 1.0


def test_track_follows_the_trajectory_and_its_corrections():
    env = E.TrackEnv()
    env.reset(seed=3)
    errors = []
    for _ in range(300):  # 3 s, no correction
        _, r, terminated, _, info = env.step(np.zeros(4, np.float32))
        errors.append(info["position_error"])
        assert not terminated
    print(f"\ntrack, no correction: max error over 3 s {max(errors) * 1e3:.3f} mm")
    # The in-step controller with the trajectory's feedforward: 0.63 mm measured on MuJoCo 4.0.1;
    # 2 mm is 3x that (the reward is then within 2 mm of its maximum 0).
    assert max(errors) < 2e-3
    assert -2e-3 - 0.1 * np.radians(1.0) < r <= 0.0

    env.reset(seed=3)
    for _ in range(300):  # a full +x correction: the ghost 0.1 m ahead in x
        obs, r, _, _, info = env.step(np.array([1.0, 0.0, 0.0, 0.0], np.float32))
    print(f"track, +0.1 m x correction: error {obs[0:3]} m")
    # The vehicle flies the corrected ghost: 0.1 m off the trajectory in x, to the 2 mm above.
    assert abs(obs[0] - 0.1) < 2e-3 and np.max(np.abs(obs[1:3])) < 2e-3
    assert abs(r + 0.1) < 3e-3

    env.reset(seed=3)
    for _ in range(300):
        obs, r, _, _, info = env.step(np.array([0.0, 0.0, 0.0, 1.0], np.float32))
    yaw_err = np.degrees(np.arctan2(obs[18], obs[19]))
    print(f"track, +10 deg yaw correction: yaw error {yaw_err:.3f} deg")
    assert abs(yaw_err - 10.0) < 0.5  # the yaw loop's tracking lag on a moving yaw: 0.06 deg measured


def test_observation_is_the_state():
    env = E.HoverEnv(sensor_readings=True)
    obs, _ = env.reset(seed=5)
    for _ in range(20):
        obs, *_ = env.step(np.full(6, env.hover_command, np.float32))
    d, veh = env.data, env.task.veh
    # Exact: the observation is read off the same mjData.
    assert np.array_equal(obs[0:3], d.subtree_com[veh.fuselage] - env.task.target)
    assert np.array_equal(obs[6:15], d.xmat[veh.fuselage])
    assert np.array_equal(obs[26:32], d.act[veh.rotor_act] / veh.omega_max)
    assert len(env.observation_names) == obs.shape[0] == 32 + veh.nsensor_obs
    # With ideal sensing (the default) the plugin's estimate is the truth of the last physics step.
    est = obs[32 + 24:32 + 27]  # estimate_position
    assert np.max(np.abs(est - (obs[0:3] + env.task.target))) < 1e-3  # within a step's motion


def test_bad_arguments_are_errors():
    with pytest.raises(ValueError, match="frame_skip"):
        E.HoverEnv(frame_skip=0)
    with pytest.raises(ValueError, match="tau_esc"):
        E.HoverEnv(config={"tau_esc": -1})  # the plugin's own range check
    with pytest.raises(ValueError, match="render_mode"):
        E.HoverEnv(render_mode="human")
    with pytest.raises(ValueError, match="num_envs"):
        E.HoverVectorEnv(num_envs=0)


def test_layout_is_recognised():
    env = E.HoverEnv()
    lay = env.task.veh.layout
    # The offsets come from the plugin by name (plugin_state_offsets.h); a fresh mjData holds
    # the documented defaults there: no fault (1e300 s), full scales, a full battery.
    d = mujoco.MjData(env.task.veh.m)
    run = env.task.veh.rotor_run(d)
    assert np.all(run[lay.fault_time:lay.fault_time + 6] == 1e300)
    assert np.all(run[lay.fault_scale:lay.fault_scale + 6] == 1.0)
    # The delay lines close the state: 1 command row and 2 telemetry rows at 1 ms (6 doubles each).
    assert env.task.veh.m.plugin_statenum[0] == lay.delay_lines + 6 * 3
