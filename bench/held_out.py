#!/usr/bin/env python3
"""The held-out fifth: train on 80% of a modality's comparisons, score the other 20% per family.

How the profiles' settings were chosen (README, "How the defaults score"; the Makefile's notes on
GRASP_FLAGS and PRESS_FLAGS): the rankings file's comparison lines are shuffled with Python's
`random.Random(SPLIT_SEED)` (7), the first fifth is held out, a model is trained on the rest with
the given `tactile train` flags for each training seed, and `tactile eval` scores the held-out
`more` comparisons on the map the model is used with (its recorded blend). Prints one row per
family with each seed's % error and their mean, in Markdown, and writes it to OUT/held-out.md.

A single seed moves the figure by about a point (grasp 5.7%, 6.6%, 6.6% for seeds 1 to 3 with
the profile's settings), so compare settings over two or three seeds.

  make held-out MODALITY=grasp SEEDS=1,2          (the profile's flags, `make data` first)
  python3 bench/held_out.py --modality grasp --seeds 1,2 --out out/held-out -- --passes 100 ...

Each seed takes about as long as one profile's training at the flags' passes.
"""
import argparse, json, os, random, subprocess, sys, time

SPLIT_SEED = 7


def split(rankings, test_path, train_path):
    """Writes the held-out fifth and the rest; other lines (comments) go to both."""
    with open(rankings) as f:
        lines = f.read().splitlines()
    head = [l for l in lines if not l.strip().startswith("{")]
    body = [l for l in lines if l.strip().startswith("{")]
    random.Random(SPLIT_SEED).shuffle(body)
    k = len(body) // 5
    for path, part in ((test_path, body[:k]), (train_path, body[k:])):
        write(path, "\n".join(head + part) + "\n")
    return k, len(body) - k


def write(path, text):
    """Writes `text` through a temporary file, so no half-written file is left."""
    with open(path + ".tmp", "w") as f:
        f.write(text)
    os.replace(path + ".tmp", path)


def table(results):
    """(family, samples, % error) rows of `tactile eval`'s results.json, families in its order
    (names with spaces, as its Markdown table prints them), then "all"."""
    r = results["result"]
    rows = [(name.replace("_", " "), c["total"], c["wrong"]) for name, c in r["per_family"].items()]
    rows.append(("all", r["overall"]["total"], r["overall"]["wrong"]))
    return [(n, t, 100.0 * w / t if t else float("nan")) for n, t, w in rows]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tactile", default="target/release/tactile")
    ap.add_argument("--data", default="data")
    ap.add_argument("--modality", required=True, choices=["grasp", "press", "touch"])
    ap.add_argument("--seeds", default="1,2", help="training seeds, comma-separated")
    ap.add_argument("--out", required=True, help="folder for the split, the models and the table")
    ap.add_argument("flags", nargs=argparse.REMAINDER,
                    help="after --: `tactile train` flags (a --seed among them gives way to --seeds)")
    a = ap.parse_args()
    flags = [f for f in a.flags if f != "--"]
    # A profile's flags carry its own --seed: --seeds takes its place.
    while "--seed" in flags:
        i = flags.index("--seed")
        del flags[i:i + 2]
    src = os.path.join(a.data, a.modality)
    rankings = os.path.join(src, "rankings.jsonl")
    if not os.path.exists(rankings):
        sys.exit(f"{rankings} not found: run `make data` first")
    # The rankings name their meshes relative to the file, so the split sits beside a link to
    # the meshes folder.
    work = os.path.join(a.out, a.modality)
    os.makedirs(work, exist_ok=True)
    link = os.path.join(work, "meshes")
    if not os.path.lexists(link):
        os.symlink(os.path.abspath(os.path.join(src, "meshes")), link)
    test, train = os.path.join(work, "held_out.jsonl"), os.path.join(work, "train.jsonl")
    k, rest = split(rankings, test, train)
    print(f"{rankings}: {k} comparisons held out (split seed {SPLIT_SEED}), {rest} to train on",
          flush=True)
    seeds = [int(s) for s in a.seeds.split(",") if s.strip()]
    if not seeds:
        sys.exit("--seeds: give at least one training seed, such as 1,2")
    results = {}
    for seed in seeds:
        model = os.path.join(work, f"seed{seed}.model.json")
        t0 = time.perf_counter()
        subprocess.run([a.tactile, "-q", "train", train, "-o", model, "--seed", str(seed)] + flags,
                       check=True)
        secs = time.perf_counter() - t0
        ev = os.path.join(work, f"seed{seed}-eval")
        subprocess.run([a.tactile, "-q", "eval", test, "--model", model, "-o", ev], check=True,
                       stdout=subprocess.DEVNULL)
        with open(os.path.join(ev, "results.json")) as f:
            results[seed] = table(json.load(f))
        print(f"seed {seed}: trained in {secs:.0f} s, held-out error {results[seed][-1][2]:.1f}%",
              flush=True)
    families = [n for n, _, _ in results[seeds[0]]]
    lines = [f"{a.modality}, held-out fifth (split seed {SPLIT_SEED}), `tactile train "
             + " ".join(flags) + "`", "",
             "| object | samples | " + " | ".join(f"seed {s} (% error)" for s in seeds) + " | mean |",
             "|---|---:|" + "---:|" * (len(seeds) + 1)]
    # Every seed scores the same held-out comparisons, so the rows line up.
    for k, fam in enumerate(families):
        errors = [results[s][k][2] for s in seeds]
        name = f"**{fam}**" if fam == "all" else fam
        lines.append(f"| {name} | {results[seeds[0]][k][1]} | "
                     + " | ".join(f"{e:.1f}" for e in errors)
                     + f" | {sum(errors) / len(errors):.1f} |")
    text = "\n".join(lines) + "\n"
    write(os.path.join(a.out, "held-out.md"), text)
    print(text)


if __name__ == "__main__":
    main()
