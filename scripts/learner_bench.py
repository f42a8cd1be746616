"""PyTorch reference for `bench-suite bench learner`: the same SAC and TD3
updates (obs 24, act 6, 256x256, batch 256, Adam 3e-4, one thread), written as
CleanRL writes them. Prints JSON: updates per second (median of repeats).

Run from the venv `make bench-setup` creates (torch==2.13.0)."""
import argparse
import json
import math
import time

import torch
import torch.nn as nn
import torch.nn.functional as F

OBS, ACT, HID, B = 24, 6, 256, 256
LOG_STD_MIN, LOG_STD_MAX = -5.0, 2.0


def mlp(i, o):
    return nn.Sequential(nn.Linear(i, HID), nn.ReLU(), nn.Linear(HID, HID), nn.ReLU(), nn.Linear(HID, o))


class Replay:
    def __init__(self, n=20_000):
        g = torch.Generator().manual_seed(0)
        self.obs = torch.rand(n, OBS, generator=g) * 2 - 1
        self.next_obs = torch.rand(n, OBS, generator=g) * 2 - 1
        self.act = torch.rand(n, ACT, generator=g) * 2 - 1
        self.rew = torch.rand(n, 1, generator=g)
        self.done = torch.zeros(n, 1)
        self.n = n

    def sample(self):
        i = torch.randint(0, self.n, (B,))
        return self.obs[i], self.act[i], self.rew[i], self.next_obs[i], self.done[i]


class Actor(nn.Module):
    def __init__(self):
        super().__init__()
        self.net = mlp(OBS, 2 * ACT)

    def sample(self, s):
        mean, log_std = self.net(s).chunk(2, -1)
        log_std = LOG_STD_MIN + 0.5 * (LOG_STD_MAX - LOG_STD_MIN) * (torch.tanh(log_std) + 1)
        std = log_std.exp()
        eps = torch.randn_like(mean)
        x = mean + std * eps
        y = torch.tanh(x)
        logp = (-0.5 * eps.pow(2) - log_std - 0.5 * math.log(2 * math.pi)) - torch.log(1 - y.pow(2) + 1e-6)
        return y, logp.sum(-1, keepdim=True)


def sac(freeze_critics):
    actor, q1, q2 = Actor(), mlp(OBS + ACT, 1), mlp(OBS + ACT, 1)
    q1t, q2t = mlp(OBS + ACT, 1), mlp(OBS + ACT, 1)
    q1t.load_state_dict(q1.state_dict()); q2t.load_state_dict(q2.state_dict())
    q_opt = torch.optim.Adam(list(q1.parameters()) + list(q2.parameters()), lr=3e-4)
    a_opt = torch.optim.Adam(actor.parameters(), lr=3e-4)
    log_alpha = torch.zeros(1, requires_grad=True)
    al_opt = torch.optim.Adam([log_alpha], lr=3e-4)
    target_entropy = -ACT
    rb = Replay()
    critic_params = list(q1.parameters()) + list(q2.parameters())

    def update():
        s, a, r, s2, d = rb.sample()
        alpha = log_alpha.exp().detach()
        with torch.no_grad():
            a2, logp2 = actor.sample(s2)
            sa2 = torch.cat([s2, a2], -1)
            min_qf_next_target = torch.min(q1t(sa2), q2t(sa2)) - alpha * logp2
            next_q_value = r + (1 - d) * 0.99 * min_qf_next_target
        sa = torch.cat([s, a], -1)
        qf_loss = F.mse_loss(q1(sa), next_q_value) + F.mse_loss(q2(sa), next_q_value)
        q_opt.zero_grad(); qf_loss.backward(); q_opt.step()
        if freeze_critics:
            for p in critic_params:
                p.requires_grad_(False)
        pi, logp = actor.sample(s)
        spi = torch.cat([s, pi], -1)
        actor_loss = (alpha * logp - torch.min(q1(spi), q2(spi))).mean()
        a_opt.zero_grad(); actor_loss.backward(); a_opt.step()
        if freeze_critics:
            for p in critic_params:
                p.requires_grad_(True)
        alpha_loss = (-log_alpha.exp() * (logp.detach() + target_entropy)).mean()
        al_opt.zero_grad(); alpha_loss.backward(); al_opt.step()
        with torch.no_grad():
            for net, tgt in ((q1, q1t), (q2, q2t)):
                for p, tp in zip(net.parameters(), tgt.parameters()):
                    tp.mul_(0.995).add_(p, alpha=0.005)
    return update


def td3():
    actor, q1, q2 = mlp(OBS, ACT), mlp(OBS + ACT, 1), mlp(OBS + ACT, 1)
    at, q1t, q2t = mlp(OBS, ACT), mlp(OBS + ACT, 1), mlp(OBS + ACT, 1)
    for n, t in ((actor, at), (q1, q1t), (q2, q2t)):
        t.load_state_dict(n.state_dict())
    q_opt = torch.optim.Adam(list(q1.parameters()) + list(q2.parameters()), lr=3e-4)
    a_opt = torch.optim.Adam(actor.parameters(), lr=3e-4)
    rb = Replay()
    step = [0]

    def update():
        s, a, r, s2, d = rb.sample()
        with torch.no_grad():
            noise = (torch.randn_like(a) * 0.2).clamp(-0.5, 0.5)
            a2 = (torch.tanh(at(s2)) + noise).clamp(-1, 1)
            sa2 = torch.cat([s2, a2], -1)
            y = r + (1 - d) * 0.99 * torch.min(q1t(sa2), q2t(sa2))
        sa = torch.cat([s, a], -1)
        qf_loss = F.mse_loss(q1(sa), y) + F.mse_loss(q2(sa), y)
        q_opt.zero_grad(); qf_loss.backward(); q_opt.step()
        step[0] += 1
        if step[0] % 2 == 0:
            actor_loss = -q1(torch.cat([s, torch.tanh(actor(s))], -1)).mean()
            a_opt.zero_grad(); actor_loss.backward(); a_opt.step()
            with torch.no_grad():
                for net, tgt in ((actor, at), (q1, q1t), (q2, q2t)):
                    for p, tp in zip(net.parameters(), tgt.parameters()):
                        tp.mul_(0.995).add_(p, alpha=0.005)
    return update


def rates(updates_by_name, updates, repeats):
    """Median updates/s of each; the repeats go round the learners in turn,
    so that a burst of load on a shared machine slows them alike."""
    for update in updates_by_name.values():
        for _ in range(10):
            update()
    timings = {name: [] for name in updates_by_name}
    for _ in range(repeats):
        for name, update in updates_by_name.items():
            t = time.perf_counter()
            for _ in range(updates):
                update()
            timings[name].append(updates / (time.perf_counter() - t))
    return {name: sorted(r)[len(r) // 2] for name, r in timings.items()}


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--updates", type=int, default=100)
    p.add_argument("--repeats", type=int, default=5)
    args = p.parse_args()
    torch.set_num_threads(1)
    torch.manual_seed(0)
    out = {"torch": torch.__version__}
    out.update(rates({"sac": sac(False), "sac_frozen_critics": sac(True), "td3": td3()}, args.updates, args.repeats))
    print(json.dumps(out))


if __name__ == "__main__":
    main()
