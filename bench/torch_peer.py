#!/usr/bin/env python3
"""Peer comparison for `tactile train` (issue 3): the same network, loss, batch and data trained
with PyTorch on the CPU, timed against tactile's own training loop.

What is compared: tactile trains PASSES passes over a rankings file (its `train_seconds`, the
training loop only, after the depth patches are rendered); it also exports its patch pool and the
first pass's patch pairs (`--export-pool`). PyTorch then trains the same 225-100-100-50-20-1
tanh/sigmoid network, initialised from N(0, 0.1), with the paper's loss (1/2 ||W||^2 plus
C N / (B |I|) * max(0, margin - (yA - yB))^2 per inequality pair and C N / (B |E|) * (yC - yD)^2 per
equality pair of each batch of B pairs), the same optimiser, learning rate and batch size, for the
same number of passes over the same number of patch pairs (reshuffled every pass), on the same
number of CPU threads (or, by default, PyTorch's faster choice of 1 thread or all cores: on a busy
2-core machine its OpenMP threads can slow it down many times over). The script prints both times
and their ratio.

Usage: python3 bench/torch_peer.py --tactile target/release/tactile --data DIR [--passes 5]
where DIR holds rankings.jsonl (make one with
`cargo run --release -p saliency --example synthetic_rankings -- DIR`).
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--tactile", default="target/release/tactile")
    ap.add_argument("--data", required=True, help="folder with rankings.jsonl")
    ap.add_argument("--passes", type=int, default=5)
    ap.add_argument("--optimizer", choices=["paper", "adam"], default="paper")
    ap.add_argument("--threads", type=int, default=0,
                    help="PyTorch intra-op threads; 0 (default) tries 1 and all cores on a few batches and keeps the faster")
    args = ap.parse_args()

    try:
        import numpy as np
        import torch
    except ImportError as e:
        print(f"torch peer skipped: {e} (pip install torch numpy to run it)")
        return 0

    with tempfile.TemporaryDirectory() as tmp:
        pool = os.path.join(tmp, "pool")
        summary = os.path.join(tmp, "summary.json")
        cmd = [
            args.tactile, "train", os.path.join(args.data, "rankings.jsonl"),
            "-o", os.path.join(tmp, "peer.model.json"),
            "--passes", str(args.passes), "--optimizer", args.optimizer,
            "--export-pool", pool, "--summary", summary, "--quiet",
        ]
        subprocess.run(cmd, check=True)
        with open(summary) as f:
            s = json.load(f)
        with open(os.path.join(pool, "meta.json")) as f:
            meta = json.load(f)
        patches = np.fromfile(os.path.join(pool, "patches.f32"), dtype="<f4").reshape(-1, meta["inputs"])
        pairs = np.fromfile(os.path.join(pool, "pairs.u32"), dtype="<u4").reshape(-1, 3).astype(np.int64)

    x = torch.from_numpy(patches)
    pa = torch.from_numpy(pairs[:, 0])
    pb = torch.from_numpy(pairs[:, 1])
    more = torch.from_numpy(pairs[:, 2] == 1)
    n = len(pairs)
    n_more = int(more.sum())
    n_same = n - n_more
    c, margin, batch = meta["c"], meta["margin"], meta["batch"]
    sizes = meta["sizes"]

    def make():
        torch.manual_seed(meta["seed"])
        layers = []
        for i, (a, b) in enumerate(zip(sizes[:-1], sizes[1:])):
            lin = torch.nn.Linear(a, b)
            torch.nn.init.normal_(lin.weight, 0.0, meta["init_std"])
            torch.nn.init.normal_(lin.bias, 0.0, meta["init_std"])
            layers += [lin, torch.nn.Tanh() if i + 2 < len(sizes) else torch.nn.Sigmoid()]
        net = torch.nn.Sequential(*layers)
        lr = meta["learning_rate"]
        if meta["optimizer"] == "adam":
            opt = torch.optim.Adam(net.parameters(), lr=lr, betas=(0.9, 0.999), eps=1e-8)
        else:
            opt = torch.optim.SGD(net.parameters(), lr=lr)
        return net, opt

    def step(net, opt, idx):
        weights = [m.weight for m in net if isinstance(m, torch.nn.Linear)]
        b = len(idx)
        rows = torch.cat([pa[idx], pb[idx]])
        y = net(x[rows]).squeeze(1)
        t = y[:b] - y[b:]
        m = more[idx]
        w_more = c * n / (b * n_more) if n_more else 0.0
        w_same = c * n / (b * n_same) if n_same else 0.0
        data = w_more * torch.clamp(margin - t[m], min=0).pow(2).sum() + w_same * t[~m].pow(2).sum()
        reg = 0.5 * sum((w * w).sum() for w in weights)
        loss = reg + data
        opt.zero_grad()
        loss.backward()
        opt.step()
        return loss.item()

    threads = args.threads
    if threads <= 0:
        best = None
        for th in sorted({1, os.cpu_count() or 1}):
            torch.set_num_threads(th)
            net, opt = make()
            order = torch.randperm(n)
            t = time.perf_counter()
            for k in range(60):
                step(net, opt, order[k * batch:(k + 1) * batch])
            dt = time.perf_counter() - t
            print(f"pytorch with {th} thread(s): {60 * batch / dt:,.0f} patch pairs/s on a trial run")
            if best is None or dt < best[1]:
                best = (th, dt)
        threads = best[0]
    torch.set_num_threads(threads)
    net, opt = make()

    t0 = time.perf_counter()
    last = float("nan")
    for _ in range(args.passes):
        order = torch.randperm(n)
        total, count = 0.0, 0
        for start in range(0, n, batch):
            total += step(net, opt, order[start:start + batch])
            count += 1
        last = total / count
    torch_s = time.perf_counter() - t0
    args.threads = threads

    tactile_s = s["train_seconds"]
    steps = n * args.passes
    print(f"training set: {s['comparisons']} comparisons over {s['meshes']} meshes, {s['patches']} patches, "
          f"{n} patch pairs per pass, {args.passes} passes, batch {batch}, {meta['optimizer']} optimizer")
    print(f"tactile train ({os.cpu_count()} cores): {tactile_s:.2f} s ({steps / tactile_s:,.0f} patch pairs/s), final loss {s['final_loss']:.3f}")
    print(f"pytorch {torch.__version__} ({args.threads} thread(s)): {torch_s:.2f} s ({steps / torch_s:,.0f} patch pairs/s), final loss {last:.3f}")
    print(f"time ratio pytorch / tactile: {torch_s / tactile_s:.2f} ({'tactile' if torch_s > tactile_s else 'pytorch'} is faster)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
