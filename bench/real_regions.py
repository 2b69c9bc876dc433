#!/usr/bin/env python3
"""How the saliency models do on real meshes, as a person would judge them: for each shared real
mesh in bench/real_regions.json, the AUC between a region a person says is high for the modality
(a handle, a button, the top of a head) and one they say is low (a blade, a spout, the feet):
the chance that a random vertex of the first scores above a random vertex of the second (1 =
every one above, 0.5 = no better than chance, 0 = inverted). The meshes are read from the shared
folder and never copied.

    python3 bench/real_regions.py [--tactile ./target/release/tactile] [--meshes ../shared/meshes]
        [--models DIR_OR_NAMES] [--out FILE.json]

--models: a folder holding grasp.model.json, press.model.json and/or touch.model.json (the
default profiles, by name, for any it lacks)."""
import argparse, csv, json, os, subprocess, sys, tempfile


def region(points, boxes):
    lo_hi = {}
    out = []
    for i, p in enumerate(points):
        for box in boxes:
            ok = True
            for lim in box:
                d = tuple(lim["along"])
                if d not in lo_hi:
                    ts = [sum(a * b for a, b in zip(q, d)) for q in points]
                    lo_hi[d] = (min(ts), max(ts))
                lo, hi = lo_hi[d]
                t = (sum(a * b for a, b in zip(p, d)) - lo) / (hi - lo)
                if t < lim.get("min", 0.0) or t > lim.get("max", 1.0):
                    ok = False
                    break
            if ok:
                out.append(i)
                break
    return out


def auc(pos, neg):
    # Mann-Whitney U with ties counted half.
    allv = sorted([(v, 1) for v in pos] + [(v, 0) for v in neg])
    rank_sum, i = 0.0, 0
    while i < len(allv):
        j = i
        while j < len(allv) and allv[j][0] == allv[i][0]:
            j += 1
        r = (i + 1 + j) / 2.0
        rank_sum += r * sum(1 for k in range(i, j) if allv[k][1] == 1)
        i = j
    n1, n0 = len(pos), len(neg)
    return (rank_sum - n1 * (n1 + 1) / 2.0) / (n1 * n0)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--tactile", default="./target/release/tactile")
    ap.add_argument("--meshes", default="../shared/meshes")
    ap.add_argument("--models", default=None)
    ap.add_argument("--regions", default=os.path.join(os.path.dirname(__file__), "real_regions.json"))
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    spec = json.load(open(a.regions))
    rows = []
    work = tempfile.mkdtemp(prefix="tactile-real-")
    for m in spec["meshes"]:
        path = os.path.join(a.meshes, m["mesh"])
        if not os.path.exists(path):
            print(f"note: {path} missing, skipped")
            continue
        model = m["model"]
        if a.models is not None and os.path.exists(os.path.join(a.models, model + ".model.json")):
            model = os.path.join(a.models, model + ".model.json")
        out = os.path.join(work, m["mesh"] + ".csv")
        subprocess.run([a.tactile, "-q", "saliency", path, "--model", model, "-o", out], check=True)
        with open(out) as f:
            r = list(csv.DictReader(f))
        pts = [(float(x["x"]), float(x["y"]), float(x["z"])) for x in r]
        sal = [float(x["saliency"]) for x in r]
        more = region(pts, m["more_boxes"])
        less = region(pts, m["less_boxes"])
        if not more or not less:
            sys.exit(f"{m['mesh']}: an empty region ({len(more)} more, {len(less)} less vertices)")
        rows.append({"mesh": m["mesh"], "model": m["model"], "more": m["more"], "less": m["less"],
                     "more_vertices": len(more), "less_vertices": len(less),
                     "auc": round(auc([sal[i] for i in more], [sal[i] for i in less]), 3)})
    print("| mesh | model | high | low | AUC |")
    print("|---|---|---|---|---:|")
    for r in rows:
        print(f"| {r['mesh']} | {r['model']} | {r['more']} ({r['more_vertices']}) | {r['less']} ({r['less_vertices']}) | {r['auc']:.3f} |")
    for mod in ("grasp", "press", "touch"):
        v = [r["auc"] for r in rows if r["model"] == mod]
        if v:
            print(f"mean AUC {mod}: {sum(v) / len(v):.3f} over {len(v)} meshes")
    v = [r["auc"] for r in rows]
    print(f"mean AUC all: {sum(v) / len(v):.3f} over {len(v)} meshes")
    if a.out:
        json.dump(rows, open(a.out, "w"), indent=1)


if __name__ == "__main__":
    main()
