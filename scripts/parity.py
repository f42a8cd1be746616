#!/usr/bin/env python3
"""Step-for-step parity of the suite's MuJoCo tasks with the references.

For each task and seed this script draws random actions (a third of each
action's values fall outside the actuator range), has `bench-suite rollout`
play them, puts the reference environment (dm_control 1.0.50 or gymnasium
1.4.0, on mujoco 3.17.0) into the initial state the rollout reports, replays
the same actions there, and records the largest deviation of the observation
and the reward, and any difference of the terminated/truncated flags.

For the dm_control tasks one more rollout puts a control MuJoCo rejects at
step 6 (NaN, written as null): the reference raises PhysicsError there, and ours must end the
episode (truncated) at the same step.

A task that terminates early gets more seeds until as many steps have been
compared as `--seeds` x `--steps` (at most 50x the seeds).

It then compares the initial-state distributions: `bench-suite init-states`
and the reference each reset N times; the means and standard deviations of
every qpos/qvel/extra coordinate must agree within sampling error:
|mean_a - mean_b| <= 5 * sqrt((sd_a^2 + sd_b^2) / N) + 1e-12 and
|sd_a - sd_b| <= 0.15 * max(sd_a, sd_b) + 1e-12 (for N = 1000, 5 standard
errors of the mean difference and about 5 of the standard-deviation ratio).

Last, CarRacing's track: `bench-suite car-racing-track` generates the track
of seeds 0..N (default 40; seed 36 needs a second attempt) and gymnasium 1.4.0's CarRacing-v3 resets with the
same seeds; the attempts, the checkpoints of the attempt that succeeded, every
track point and every road and kerb polygon (with its kind) must agree within
the bound.

Then CarRacing's car: `bench-suite car-racing-rollout` drives fresh episodes
on the tracks of `--car-racing-episodes` seeds with four action scripts (straight
on, gentle steering that never reaches the ±0.4 rad steering limit, full lock
alternating every 60 steps, and uniform random actions with occasional braking),
and a fresh gymnasium CarRacing-v3 (its renderer switched off, which changes no
state) replays them after `reset(seed)`; every coordinate of the hull and the
wheels (position, angle, velocities, joint angle, axle speed, phase), the
rewards, the flags and the visited-tile count must agree within the bound, and
the largest deviation is reported separately for the steps before and after a
steering joint first reaches its limit.

Last, CarRacing's observation: the same rollouts with `--frames` write every
96x96 frame, and gymnasium's observations (pygame's GENERIC smoothscale backend,
whose fixed-point arithmetic the renderer models) must be close: the mean
|Δpixel| per channel of every frame within `--frame-tol` (out of 255), reported
for the whole frame and for the part above the indicator band (the band holds
the score digits, whose glyphs FreeType hints in pygame and ab_glyph does not here).

Run it from the venv `make parity-setup` creates; `make parity` runs it.
Exit status 1 when any bound is exceeded.
"""
import argparse
import concurrent.futures
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

# No rendering here: keep dm_control from probing for an OpenGL display.
os.environ.setdefault("MUJOCO_GL", "disable")

DMC = {
    "cartpole_swingup": ("cartpole", "swingup"),
    "reacher_easy": ("reacher", "easy"),
    "ball_in_cup_catch": ("ball_in_cup", "catch"),
    "walker_run": ("walker", "run"),
}
GYM = {"half_cheetah": "HalfCheetah-v5", "humanoid": "Humanoid-v5"}


class DmcReference:
    """A dm_control task that can be put into a given initial state."""

    def __init__(self, task, seed):
        from dm_control import suite

        domain, name = DMC[task]
        self.task = task
        self.env = suite.load(domain, name, task_kwargs={"random": seed})
        spec = self.env.action_spec()
        self.low, self.high = spec.minimum.astype(float), spec.maximum.astype(float)

    def _obs(self, observation):
        return np.concatenate([np.asarray(v, dtype=float).ravel() for v in observation.values()])

    def random_init(self):
        ts = self.env.reset()
        p = self.env.physics
        extra = {}
        if self.task == "reacher_easy":
            extra = {"target_x": float(p.named.model.geom_pos["target", "x"]), "target_y": float(p.named.model.geom_pos["target", "y"])}
        return p.data.qpos.copy(), p.data.qvel.copy(), extra

    def set_initial_state(self, init):
        self.env.reset()
        p = self.env.physics
        with p.reset_context():
            p.data.qpos[:] = init["qpos"]
            p.data.qvel[:] = init["qvel"]
            p.data.act[:] = init["act"]
            if self.task == "reacher_easy":
                p.named.model.geom_pos["target", "x"] = init["extra"]["target_x"]
                p.named.model.geom_pos["target", "y"] = init["extra"]["target_y"]
        return self._obs(self.env.task.get_observation(p))

    def step(self, action):
        from dm_control.rl.control import PhysicsError

        try:
            ts = self.env.step(np.asarray(action, dtype=float))
        except PhysicsError:
            return None, None, False, True
        terminated = ts.last() and ts.discount == 0.0
        return self._obs(ts.observation), float(ts.reward), bool(terminated), bool(ts.last() and not terminated)


class GymReference:
    """A gymnasium task that can be put into a given initial state."""

    def __init__(self, task, seed):
        import gymnasium as gym

        self.env = gym.make(GYM[task])
        self.env.reset(seed=seed)
        self.low, self.high = self.env.action_space.low.astype(float), self.env.action_space.high.astype(float)

    def random_init(self):
        self.env.reset()
        u = self.env.unwrapped
        return u.data.qpos.copy(), u.data.qvel.copy(), {}

    def set_initial_state(self, init):
        self.env.reset()
        u = self.env.unwrapped
        u.set_state(np.asarray(init["qpos"], dtype=float), np.asarray(init["qvel"], dtype=float))
        return u._get_obs()

    def step(self, action):
        obs, reward, terminated, truncated, _ = self.env.step(np.asarray(action, dtype=float))
        return obs, float(reward), bool(terminated), bool(truncated)


def reference(task, seed):
    return DmcReference(task, seed) if task in DMC else GymReference(task, seed)


def random_actions(low, high, steps, seed):
    """Uniform in the range widened by half its width on each side (so a third
    of the values lie outside it); unbounded dimensions use [-1.5, 1.5]."""
    rng = np.random.default_rng(10_000 + seed)
    lo = np.where(np.abs(low) < 1e9, low, -1.0)
    hi = np.where(np.abs(high) < 1e9, high, 1.0)
    width = hi - lo
    return rng.uniform(lo - width / 2, hi + width / 2, size=(steps, len(low))).tolist()


def run(cmd):
    # MuJoCo's compiler warnings about gymnasium's models are not news here.
    env = dict(os.environ, RUST_LOG="warn,mujoco=error")
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, env=env)


def compare_rollout(binary, task, seed, steps, tmp, diverge_at=None):
    ref = reference(task, seed)
    actions = random_actions(ref.low, ref.high, steps, seed)
    if diverge_at is not None:
        # A NaN control (null in JSON): MuJoCo warns, dm_control raises PhysicsError.
        actions[diverge_at] = [None] * len(ref.low)
    actions_path, out_path = os.path.join(tmp, "actions.json"), os.path.join(tmp, "out.jsonl")
    with open(actions_path, "w") as f:
        json.dump(actions, f)
    run([binary, "rollout", "--task", task, "--seed", str(seed), "--actions", actions_path, "--out", out_path])
    with open(out_path) as f:
        lines = [json.loads(line) for line in f]
    first, ours = lines[0], lines[1:]
    obs = ref.set_initial_state(first["init"])
    d_obs = float(np.max(np.abs(obs - np.asarray(first["obs"]))))
    d_rew, flags, ref_steps = 0.0, 0, 0
    for action, mine in zip(actions, ours):
        obs, reward, terminated, truncated = ref.step([np.nan if a is None else a for a in action])
        ref_steps += 1
        if obs is None:  # the reference raised PhysicsError
            flags += int(not mine["truncated"])
            break
        d_obs = max(d_obs, float(np.max(np.abs(obs - np.asarray(mine["obs"])))))
        d_rew = max(d_rew, abs(reward - mine["reward"]))
        flags += int(terminated != mine["terminated"]) + int(truncated != mine["truncated"])
        if terminated or truncated:
            break
    # Ours stopped early or late relative to the reference.
    flags += int(ref_steps != len(ours))
    return d_obs, d_rew, flags, len(ours)


def compare_init_distribution(binary, task, n, tmp):
    path = os.path.join(tmp, "init.jsonl")
    run([binary, "init-states", "--task", task, "--seeds", str(n), "--out", path])
    with open(path) as f:
        ours = [json.loads(line)["init"] for line in f]
    ref = reference(task, 0)
    theirs = [ref.random_init() for _ in range(n)]

    def table(states, get):
        return np.asarray([get(s) for s in states], dtype=float)

    keys = sorted(ours[0]["extra"])
    a = np.hstack([table(ours, lambda s: s["qpos"]), table(ours, lambda s: s["qvel"]), table(ours, lambda s: [s["extra"][k] for k in keys]).reshape(n, -1)])
    b = np.hstack([table(theirs, lambda s: s[0]), table(theirs, lambda s: s[1]), table(theirs, lambda s: [s[2][k] for k in keys]).reshape(n, -1)])
    ma, mb, sa, sb = a.mean(0), b.mean(0), a.std(0), b.std(0)
    mean_bound = 5 * np.sqrt((sa**2 + sb**2) / n) + 1e-12
    sd_bound = 0.15 * np.maximum(sa, sb) + 1e-12
    bad = np.flatnonzero((np.abs(ma - mb) > mean_bound) | (np.abs(sa - sb) > sd_bound))
    worst_mean = float(np.max(np.abs(ma - mb) / mean_bound))
    worst_sd = float(np.max(np.abs(sa - sb) / sd_bound))
    return worst_mean, worst_sd, bad.tolist(), a.shape[1]


def car_racing_reference(seed):
    """gymnasium's CarRacing-v3 track for `seed`, with what `_create_track` keeps to itself:
    how many attempts `reset` made, and the checkpoints of the last (replayed from the
    generator's state before it, with the same draws and arithmetic)."""
    import math

    import gymnasium as gym
    from gymnasium.envs.box2d import car_racing as cr

    env = gym.make("CarRacing-v3").unwrapped
    states = []
    create = env._create_track

    def recording():
        states.append(env.np_random.bit_generator.state)
        return create()

    env._create_track = recording
    env.reset(seed=seed)
    replay = np.random.Generator(np.random.PCG64())
    replay.bit_generator.state = states[-1]
    checkpoints = []
    for c in range(12):
        noise = replay.uniform(0, 2 * math.pi * 1 / 12)
        alpha = 2 * math.pi * c / 12 + noise
        rad = replay.uniform(cr.TRACK_RAD / 3, cr.TRACK_RAD)
        if c == 0:
            alpha, rad = 0, 1.5 * cr.TRACK_RAD
        if c == 11:
            alpha, rad = 2 * math.pi * c / 12, 1.5 * cr.TRACK_RAD
        checkpoints.append((alpha, rad * math.cos(alpha), rad * math.sin(alpha)))
    polygons = []
    for vertices, color in env.road_poly:
        kind = "white" if tuple(color) == (255, 255, 255) else "red" if tuple(color) == (255, 0, 0) else "tile"
        polygons.append((kind, [list(v) for v in vertices]))
    track = [list(p) for p in env.track]
    env.close()
    return len(states), checkpoints, track, polygons


def compare_car_racing(binary, seeds, tmp):
    """Largest deviation over `seeds` tracks, and the seeds whose structure differs."""
    out = os.path.join(tmp, "tracks.jsonl")
    run([binary, "car-racing-track", "--seeds", str(seeds), "--out", out])
    worst, bad, tiles = 0.0, [], []
    for line in open(out):
        ours = json.loads(line)
        attempts, checkpoints, track, polygons = car_racing_reference(ours["seed"])
        same_shape = (
            attempts == ours["attempts"]
            and len(track) == len(ours["track"])
            and [k for k, _ in polygons] == [p["kind"] for p in ours["polygons"]]
        )
        if not same_shape:
            bad.append(ours["seed"])
            continue
        tiles.append(len(track))
        pairs = [(checkpoints, ours["checkpoints"]), (track, ours["track"]), ([v for _, v in polygons], [p["vertices"] for p in ours["polygons"]])]
        for ref, got in pairs:
            worst = max(worst, float(np.max(np.abs(np.array(ref, dtype=float) - np.array(got, dtype=float)))))
    return worst, bad, tiles


CAR_SCRIPTS = ("straight", "gentle", "full_lock", "random")


def car_actions(script, seed, n):
    """`n` actions `[steer, gas, brake]` (float32 values) of one script."""
    t = np.arange(n)
    if script == "straight":
        a = np.stack([0 * t, 0.4 + 0 * t, 0 * t], 1)
    elif script == "gentle":
        a = np.stack([0.15 * np.sin(t / 30), 0.3 + 0 * t, 0 * t], 1)
    elif script == "full_lock":
        a = np.stack([np.where((t // 60) % 2 == 0, 1.0, -1.0), 0.3 + 0 * t, 0 * t], 1)
    else:
        rng = np.random.default_rng(1000 + seed)
        a = np.stack([rng.uniform(-1, 1, n), rng.uniform(0, 1, n), rng.uniform(0, 1, n) * (rng.uniform(0, 1, n) < 0.2)], 1)
    return a.astype(np.float32)


def car_state(car):
    """The car's state in `bench-suite car-racing-rollout`'s layout, flattened."""
    h = car.hull
    out = [h.position[0], h.position[1], h.angle, h.linearVelocity[0], h.linearVelocity[1], h.angularVelocity]
    for w in car.wheels:
        out += [w.position[0], w.position[1], w.angle, w.linearVelocity[0], w.linearVelocity[1], w.angularVelocity, w.joint.angle, w.omega, w.phase]
    return np.array(out)


def compare_car_frames(binary, seeds, steps, tmp):
    """Worst and mean per-channel mean |Δpixel| of the whole frame and of the part above the
    indicator band, and frames compared, over `seeds` x CAR_SCRIPTS."""
    import gymnasium as gym
    import pygame

    pygame.transform.set_smoothscale_backend("GENERIC")
    worst_all = worst_view = 0.0
    sums, frames = np.zeros(2), 0
    for seed in range(seeds):
        for script in CAR_SCRIPTS:
            actions = car_actions(script, seed, steps)
            path, out, raw = (os.path.join(tmp, f) for f in ("car_actions.json", "car_rollout.jsonl", "car_frames.bin"))
            json.dump(actions.astype(float).tolist(), open(path, "w"))
            run([binary, "car-racing-rollout", "--seed", str(seed), "--actions", path, "--out", out, "--frames", raw])
            ours = np.fromfile(raw, dtype=np.uint8).reshape(-1, 96, 96, 3).astype(np.int16)
            env = gym.make("CarRacing-v3").unwrapped
            obs, _ = env.reset(seed=seed)
            refs = [obs]
            for k, action in enumerate(actions[: len(ours) - 1]):
                obs, _, terminated, _, _ = env.step(action)
                refs.append(obs)
                if terminated:
                    break
            env.close()
            ref = np.array(refs, dtype=np.int16)[: len(ours)]
            d = np.abs(ref - ours[: len(ref)])
            whole, view = d.mean(axis=(1, 2)), d[:, :84].mean(axis=(1, 2))
            worst_all, worst_view = max(worst_all, float(whole.max())), max(worst_view, float(view.max()))
            sums += [whole.mean(axis=1).sum(), view.mean(axis=1).sum()]
            frames += len(ref)
    return worst_all, worst_view, sums / max(frames, 1), frames


def compare_car_physics(binary, seeds, steps, tmp):
    """Largest state deviation before and after a steering limit is first reached, largest
    reward deviation, flag/count differences, and steps compared, over `seeds` x CAR_SCRIPTS."""
    import gymnasium as gym

    before = after = d_rew = 0.0
    flags = compared = limited = 0
    for seed in range(seeds):
        for script in CAR_SCRIPTS:
            actions = car_actions(script, seed, steps)
            path, out = os.path.join(tmp, "car_actions.json"), os.path.join(tmp, "car_rollout.jsonl")
            json.dump(actions.astype(float).tolist(), open(path, "w"))
            run([binary, "car-racing-rollout", "--seed", str(seed), "--actions", path, "--out", out])
            ours = [json.loads(line) for line in open(out)]
            env = gym.make("CarRacing-v3").unwrapped
            env._render = lambda *args, **kwargs: None
            env.reset(seed=seed)
            flat = lambda s: np.array(s["hull"] + sum(s["wheels"], []))
            at_limit = False
            before = max(before, float(np.max(np.abs(flat(ours[0]["init"]) - car_state(env.car)))))
            for k, action in enumerate(actions):
                _, reward, terminated, _, _ = env.step(action)
                truncated = k + 1 >= 1000
                if k + 1 >= len(ours):
                    flags += 1
                    break
                row = ours[k + 1]
                ref = car_state(env.car)
                at_limit = at_limit or max(abs(w.joint.angle) for w in env.car.wheels) >= 0.4
                d = float(np.max(np.abs(flat(row["state"]) - ref)))
                before, after = (before, max(after, d)) if at_limit else (max(before, d), after)
                d_rew = max(d_rew, abs(row["reward"] - reward))
                flags += int(row["terminated"] != terminated) + int(row["truncated"] != truncated) + int(row["tiles_visited"] != env.tile_visited_count)
                compared += 1
                limited += int(at_limit)
                if terminated or truncated:
                    flags += int(k + 2 != len(ours))
                    break
            env.close()
    return before, after, d_rew, flags, compared, limited


def check_task(args, task, tmp):
    """One MuJoCo task: step-for-step rollouts and the initial-state distribution."""
    d_obs = d_rew = 0.0
    flags = steps = seed = 0
    # A task that terminates early (Humanoid falls within ~20 random
    # actions) gets more seeds, until as many steps are compared.
    while seed < args.seeds or (steps < args.seeds * args.steps and seed < 50 * args.seeds):
        o, r, fl, n = compare_rollout(args.bin, task, seed, args.steps, tmp)
        d_obs, d_rew, flags, steps = max(d_obs, o), max(d_rew, r), flags + fl, steps + n
        seed += 1
    if task in DMC:
        # Divergence: the episode must end where the reference raises.
        o, r, fl, n = compare_rollout(args.bin, task, 0, 20, tmp, diverge_at=5)
        d_obs, d_rew, flags = max(d_obs, o), max(d_rew, r), flags + fl + int(n != 6)
    worst_mean, worst_sd, bad, dims = compare_init_distribution(args.bin, task, args.resets, tmp)
    ok = d_obs <= args.tol and d_rew <= args.tol and flags == 0 and not bad
    init_text = f"{dims} coords, worst mean {worst_mean:.2f} / sd {worst_sd:.2f} of bound" + (f", outside: {bad}" if bad else "")
    return f"{task:<18} {seed:>5} {steps:>6} {d_obs:>10.2e} {d_rew:>10.2e} {flags:>10}   {init_text}  {'ok' if ok else 'FAIL'}", ok


def check_car_track(args, name, tmp):
    worst, bad, tiles = compare_car_racing(args.bin, args.car_racing_seeds, tmp)
    ok = worst <= args.tol and not bad
    detail = f"tiles {min(tiles)}..{max(tiles)}" if tiles else "no track compared"
    return f"{name:<18} {args.car_racing_seeds:>5} seeds, max|Δ| of checkpoints, points and polygons {worst:.2e}, {detail}" + (f", structure differs for seeds {bad}" if bad else "") + f"  {'ok' if ok else 'FAIL'}", ok


def check_car_physics(args, name, tmp):
    before, after, d_rew, flags, compared, limited = compare_car_physics(args.bin, args.car_racing_episodes, args.steps, tmp)
    ok = before <= args.tol and after <= args.tol and d_rew <= args.tol and flags == 0
    return (
        f"{name:<18} {args.car_racing_episodes:>5} {compared:>6} max|Δstate| {before:.2e} before a steering limit, {after:.2e} after ({limited} steps); "
        f"max|Δrew| {d_rew:.2e}; flag/tile-count diffs {flags} ({len(CAR_SCRIPTS)} scripts per seed)  {'ok' if ok else 'FAIL'}"
    ), ok


def check_car_frames(args, name, tmp):
    worst_all, worst_view, means, frames = compare_car_frames(args.bin, args.car_racing_frame_episodes, min(args.steps, 300), tmp)
    ok = worst_all <= args.frame_tol
    return (
        f"{name:<18} {args.car_racing_frame_episodes:>5} {frames:>6} mean|Δpixel| per channel: whole frame worst {worst_all:.2f}, mean {means[0]:.2f}; "
        f"above the indicator band worst {worst_view:.2f}, mean {means[1]:.2f} (bound {args.frame_tol:g} of 255)  {'ok' if ok else 'FAIL'}"
    ), ok


def run_check(check, args, name, tmp):
    """`check` in a folder of its own (the checks run in parallel)."""
    return check(args, name, tempfile.mkdtemp(dir=tmp))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bin", default="target/release/bench-suite")
    parser.add_argument("--tasks", nargs="*", default=list(DMC) + list(GYM))
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--steps", type=int, default=1000)
    parser.add_argument("--resets", type=int, default=1000)
    parser.add_argument("--tol", type=float, default=1e-8)
    parser.add_argument("--car-racing-seeds", type=int, default=40, help="CarRacing tracks to compare (0: none)")
    parser.add_argument("--car-racing-frame-episodes", type=int, default=1, help="CarRacing tracks whose frames are compared with each script (0: none)")
    parser.add_argument("--frame-tol", type=float, default=10.0, help="bound on a frame's mean |Δpixel| per channel")
    parser.add_argument("--car-racing-episodes", type=int, default=5, help="CarRacing tracks on which the car is driven with each script (0: none)")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="checks run in parallel, each in a process of its own")
    args = parser.parse_args()

    checks = [(check_task, task) for task in args.tasks]
    if args.car_racing_seeds > 0:
        checks.append((check_car_track, "car_racing track"))
    if args.car_racing_episodes > 0:
        checks.append((check_car_physics, "car_racing car"))
    if args.car_racing_frame_episodes > 0:
        checks.append((check_car_frames, "car_racing frames"))
    failed = []
    print(f"{'task':<18} {'seeds':>5} {'steps':>6} {'max|Δobs|':>10} {'max|Δrew|':>10} {'flag diffs':>10}   initial states ({args.resets} resets)", flush=True)
    with tempfile.TemporaryDirectory() as tmp, concurrent.futures.ProcessPoolExecutor(max_workers=max(args.jobs, 1)) as pool:
        futures = [(name, pool.submit(run_check, check, args, name, tmp)) for check, name in checks]
        # In the order of the table, whichever finishes first.
        for name, future in futures:
            line, ok = future.result()
            print(line, flush=True)
            if not ok:
                failed.append(name)
    if failed:
        print(f"parity: FAILED for {', '.join(failed)} (bound {args.tol:g})")
        return 1
    checked = [f"{len(args.tasks)} tasks"] + [name for name, n in (("the CarRacing tracks", args.car_racing_seeds), ("car", args.car_racing_episodes)) if n > 0]
    frames = f"; CarRacing frames within {args.frame_tol:g} of 255" if args.car_racing_frame_episodes > 0 else ""
    print(f"parity: {', '.join(checked)} within {args.tol:g}{frames}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
