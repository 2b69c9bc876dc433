#!/usr/bin/env python3
"""Where a model's pairwise errors sit on the generated data (issue 4's error analysis).

For every `more` comparison of data/MOD/rankings.jsonl, compares the model's per-vertex saliency
(`tactile saliency --blend-iterations 0`, the unblended mean over views; with `--blended`, the
map blended as the model file says, which `tactile eval` scores) with the simulated crowd's
latent saliency (data/MOD/meshes/*.latent.csv, written by
`make data`), and prints the share of pairs ranked the wrong way by latent gap, within a part
against across parts, and per family by part pair.

  python3 bench/latent_errors.py --tactile target/release/tactile --data data --modality grasp \
      --model profiles/grasp.model.json
"""
import argparse, collections, csv, json, os, subprocess, sys, tempfile


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tactile", default="target/release/tactile")
    ap.add_argument("--data", default="data")
    ap.add_argument("--modality", required=True, choices=["grasp", "press", "touch"])
    ap.add_argument("--model", required=True, help="a model file, or grasp/press/touch")
    ap.add_argument("--top", type=int, default=6, help="part pairs listed per family")
    ap.add_argument("--blended", action="store_true",
                    help="score the model's blended map instead of the vertices alone")
    a = ap.parse_args()
    base = os.path.join(a.data, a.modality)
    if not os.path.exists(os.path.join(base, "rankings.jsonl")):
        sys.exit(f"{base}/rankings.jsonl not found: run `make data` first")
    latent, part, sal = {}, {}, {}
    with tempfile.TemporaryDirectory() as tmp:
        def load(mesh):
            if mesh in latent:
                return
            stem = os.path.splitext(os.path.basename(mesh))[0]
            path = os.path.join(base, "meshes", stem + ".latent.csv")
            with open(path) as f:
                rows = list(csv.reader(f))[1:]
            latent[mesh] = [float(r[0]) for r in rows]
            part[mesh] = [r[1] for r in rows]
            out = os.path.join(tmp, stem + ".csv")
            blend = [] if a.blended else ["--blend-iterations", "0"]
            subprocess.run([a.tactile, "-q", "saliency", os.path.join(base, mesh), "--model",
                            a.model, *blend, "-o", out], check=True)
            with open(out) as f:
                sal[mesh] = [float(r[3]) for r in list(csv.reader(f))[1:]]

        gaps = collections.defaultdict(lambda: [0, 0])
        kinds = collections.defaultdict(lambda: [0, 0])
        fams = collections.defaultdict(lambda: collections.defaultdict(lambda: [0, 0]))
        n = contra = 0
        with open(os.path.join(base, "rankings.jsonl")) as f:
            for line in f:
                c = json.loads(line)
                if c["relation"] != "more":
                    continue
                m, va, vb = c["mesh"], c["a"], c["b"]
                load(m)
                gap = latent[m][va] - latent[m][vb]
                wrong = sal[m][va] <= sal[m][vb]
                n += 1
                contra += gap < 0
                g = gaps[min(int(abs(gap) / 0.05), 6)]
                g[0] += wrong
                g[1] += 1
                pa, pb = part[m][va], part[m][vb]
                k = kinds["within a part" if pa == pb else "across parts"]
                k[0] += wrong
                k[1] += 1
                fam = os.path.basename(m).rsplit("_", 1)[0]
                fp = fams[fam][pa if pa == pb else f"{pa} > {pb}"]
                fp[0] += wrong
                fp[1] += 1
    pct = lambda e, t: 100.0 * e / max(t, 1)
    print(f"{a.model} on {base}/rankings.jsonl: {n} `more` pairs, {contra} against the latent order")
    print("\n| latent gap | pairs | % wrong |\n|---|---:|---:|")
    for k in sorted(gaps):
        lo = k * 0.05
        label = f">= {lo:.2f}" if k == 6 else f"{lo:.2f}-{lo + 0.05:.2f}"
        print(f"| {label} | {gaps[k][1]} | {pct(*gaps[k]):.1f} |")
    print("\n| pairs | count | % wrong |\n|---|---:|---:|")
    for k, (e, t) in sorted(kinds.items()):
        print(f"| {k} | {t} | {pct(e, t):.1f} |")
    print("\n| family | part pair (a > b by the crowd) | pairs | wrong |\n|---|---|---:|---:|")
    for fam in sorted(fams):
        for pp, (e, t) in sorted(fams[fam].items(), key=lambda x: -x[1][0])[: a.top]:
            print(f"| {fam} | {pp} | {t} | {e} |")


if __name__ == "__main__":
    main()
