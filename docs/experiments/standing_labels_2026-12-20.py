"""What a student does where it stands (docs/RESULTS.md, twenty-sixth session): the student drives
one terrain cell, pi_s and pi_l both label every frame (shadowing it, as in DAgger), and for
standing with the gait off, standing while stepping in place, and walking it prints the mean
|student - label| per expert, the mean signed difference per joint (FL, FR, RL, RR; hip, thigh,
calf), and, every 10th frame, how much the student's mean depends on its last action in o^p
(trace of d mean / d a_{t-1} over 12: near 1 would be a student copying its last output).

Usage: .venv/bin/python docs/experiments/standing_labels_2026-12-20.py RUN_DIR EPISODES TYPE:LEVEL SEED
"""

import sys

import numpy as np
import torch

from distill.policy import StudentPolicy, load_student
from tawbc_data.experts import load_policy
from tawbc_data.experts.protocol import batch_obs
from tawbc_data.sim.env import B2Z1Env, EnvConfig
from tawbc_data.sim.observation import PROPRIO_SLICES

run, episodes, cell, seed0 = sys.argv[1], int(sys.argv[2]), sys.argv[3], int(sys.argv[4])
terrain, level = cell.split(":")
env = B2Z1Env(EnvConfig(terrain=terrain, level=int(level), episode_length_s=20.0))
student = StudentPolicy(load_student(run))  # eager PyTorch (not the ONNX export), for the gradient
experts = {name: load_policy(name, env.course) for name in ("wbc", "loco")}
last_action = PROPRIO_SLICES["last_action"]
rows, copy = [], []  # (standing, gait on, student - pi_s (12), student - pi_l (12)); (standing, gait on, trace / 12)
for i in range(episodes):
    obs, info = env.reset(seed=seed0 + i)
    student.reset(1)
    for e in experts.values():
        e.reset(1)
    for t in range(env.max_steps):
        b = batch_obs([obs])
        history = student._history
        mean, _ = student.act(b, [info])
        labels = [e.act(b, [info])[0][0] for e in experts.values()]
        key = (env.base_command.standing, env.clock.on)
        rows.append((*key, *(mean[0] - labels[0]), *(mean[0] - labels[1])))
        if t % 10 == 0:
            p = torch.tensor(np.asarray(b["proprio"], dtype=np.float32).reshape(1, -1), requires_grad=True)
            x = torch.tensor(np.asarray(b["extero"], dtype=np.float32).reshape(1, -1))
            if history is None:  # the first frame: the policy padded its history with it
                history = np.repeat(p.detach().numpy()[:, None], student.student.cfg.history, axis=1)
            h = torch.tensor(history)
            m, _ = student.student(p, x, h)
            trace = sum(torch.autograd.grad(m[0, j], p, retain_graph=True)[0][0, last_action.start + j].item() for j in range(12))
            copy.append((*key, trace / 12))
        obs, _, term, trunc, info = env.step(mean[0])
        if term or trunc:
            break
r, c = np.array(rows, dtype=float), np.array(copy, dtype=float)
print(f"student {run} on {cell}, {episodes} episodes")
for name, st, on in (("standing, gait off", 1, 0), ("standing, stepping in place", 1, 1), ("walking", 0, 1)):
    m, mc = (r[:, 0] == st) & (r[:, 1] == on), (c[:, 0] == st) & (c[:, 1] == on)
    print(f"{name}: {m.sum()} frames; d mean / d a_(t-1), trace / 12: {c[mc, 2].mean():.3f}")
    for k, expert in enumerate(experts):
        d = r[m, 2 + 12 * k : 14 + 12 * k]
        print(f"  vs {expert}: |student - label| {np.abs(d).mean():.3f} rad; mean difference {np.round(d.mean(0), 2)}")
