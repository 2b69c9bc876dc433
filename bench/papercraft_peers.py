#!/usr/bin/env python3
"""tactile papercraft against Blender's paper-model add-on on the same meshes (make bench-peers).

For each mesh and face count: tactile simplifies the mesh, the simplified mesh is scaled to 100 mm
on its longest side, and both tools unfold that same OBJ at real size on A4 with 10 mm margins and
5 mm tabs, on one paper stock (Blender has no saliency; tactile gets `--clusters 1`).

Times, each the best of --rounds rounds (default 3) that alternate one tactile timing (itself the
best of --reps runs) and one Blender export, so both tools are timed in the same state of the
machine, whose speed drifts by tens of percent within an hour here (before, Blender ran once per
mesh after all of tactile's runs):
- tactile s: the net and its SVG pages in memory, in process (`cargo bench -p papersvg --bench
  peers`), the same work as Blender's export operator; mesh reading left out on both sides;
- tactile command s: the whole `tactile papercraft` command, for reference: process start-up,
  reading, the no-op simplification, report.html with its pictures, and every file written;
- Blender s: its export operator alone, start-up and import excluded (bench/blender_paper_model.py).
The speed-up is Blender s / tactile s. Also reported: islands, pages, and overlapping piece pairs,
found by one check for both tools (this file's polygon clipping: pieces on the same page whose
intersection is larger than 1e-4 mm²; Blender's tabs are checked as drawn, tactile's likewise).

Usage: bench/papercraft_peers.py [--tactile target/release/tactile] [--meshes DIR]
       [--faces 1000,5000] [--out bench/results] [--reps 10] [--rounds 3]
       [--reuse-blender OLD.json] [mesh names ...]
(--reuse-blender takes Blender's columns from an earlier results file for the same mesh and
face count instead of running Blender again.)
"""
import argparse, json, os, shutil, subprocess, sys, tempfile, time

DEFAULT_MESHES = ["spot_cow.obj", "homer.obj", "stanford_bunny.obj"]


def area(p):
    a = 0.0
    for i in range(len(p)):
        x0, y0 = p[i]
        x1, y1 = p[(i + 1) % len(p)]
        a += x0 * y1 - x1 * y0
    return 0.5 * a


def clip(subject, clip_poly):
    out = list(subject)
    for i in range(len(clip_poly)):
        if not out:
            break
        ax, ay = clip_poly[i]
        bx, by = clip_poly[(i + 1) % len(clip_poly)]
        side = lambda p: (bx - ax) * (p[1] - ay) - (by - ay) * (p[0] - ax)
        inp, out = out, []
        for j in range(len(inp)):
            p, q = inp[j], inp[(j + 1) % len(inp)]
            sp, sq = side(p), side(q)
            if sp >= 0:
                out.append(p)
            if (sp >= 0) != (sq >= 0):
                t = sp / (sp - sq)
                out.append((p[0] + (q[0] - p[0]) * t, p[1] + (q[1] - p[1]) * t))
    return out


def overlaps(pieces, threshold=1e-4):
    polys = []
    for pc in pieces:
        p = [tuple(v) for v in pc["polygon"]]
        if len(p) < 3:
            continue
        if area(p) < 0:
            p.reverse()
        xs = [v[0] for v in p]
        ys = [v[1] for v in p]
        polys.append((pc["page"], min(xs), max(xs), min(ys), max(ys), p))
    polys.sort(key=lambda t: (t[0], t[1]))
    count = 0
    for i, a in enumerate(polys):
        for b in polys[i + 1:]:
            if b[0] != a[0] or b[1] > a[2]:
                break
            if b[3] > a[4] or a[3] > b[4]:
                continue
            if abs(area(clip(a[5], b[5]))) > threshold:
                count += 1
    return count


def scale_obj(src, dst, longest):
    lines = open(src).read().splitlines()
    vs = [list(map(float, l.split()[1:4])) for l in lines if l.startswith("v ")]
    lo = [min(v[i] for v in vs) for i in range(3)]
    hi = [max(v[i] for v in vs) for i in range(3)]
    s = longest / max(hi[i] - lo[i] for i in range(3))
    with open(dst, "w") as f:
        for l in lines:
            if l.startswith("v "):
                x, y, z = (float(c) * s for c in l.split()[1:4])
                f.write(f"v {x:.6f} {y:.6f} {z:.6f}\n")
            else:
                f.write(l + "\n")


def faces_of(obj):
    return sum(1 for l in open(obj) if l.startswith("f "))


def vertices_of(obj):
    return sum(1 for l in open(obj) if l.startswith("v "))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--tactile", default="target/release/tactile")
    ap.add_argument("--meshes", default=os.environ.get("TACTILE_SHARED_MESHES", "../shared/meshes"))
    ap.add_argument("--faces", default="1000,5000")
    ap.add_argument("--out", default="bench/results")
    ap.add_argument("--size-mm", type=float, default=100.0,
                    help="longest side of the model on paper (Blender's page limit counts the whole page, "
                         "not the printable area, so islands near page size make it fail)")
    ap.add_argument("--cargo", default="cargo")
    ap.add_argument("--reps", type=int, default=10, help="tactile runs per round (the best is kept)")
    ap.add_argument("--rounds", type=int, default=3,
                    help="rounds of one tactile timing and one Blender export, alternated (the best of each is kept)")
    ap.add_argument("--reuse-blender", default=None,
                    help="take Blender's columns from this earlier papercraft-peers.json")
    ap.add_argument("names", nargs="*", default=DEFAULT_MESHES)
    a = ap.parse_args()
    blender = shutil.which("blender")
    reused = {}
    if a.reuse_blender:
        for r in json.load(open(a.reuse_blender)):
            if "blender_s" in r:
                reused[(r["mesh"], r["faces"])] = {k: r[k] for k in r if k.startswith("blender_")}
    os.makedirs(a.out, exist_ok=True)
    work = tempfile.mkdtemp(prefix="tactile-peers-")
    rows = []
    for name in a.names:
        src = os.path.join(a.meshes, name)
        if not os.path.exists(src):
            print(f"note: {src} missing, skipped")
            continue
        for n in map(int, a.faces.split(",")):
            tag = f"{os.path.splitext(name)[0]}-{n}"
            d = os.path.join(work, tag)
            # Simplification only (the saliency model's values are not used: one stock).
            r = subprocess.run([a.tactile, "-q", "papercraft", src, "--faces", str(n), "--height-mm", str(a.size_mm),
                                "--model", "touch", "--clusters", "1", "-o", d + "-s"],
                               capture_output=True, text=True)
            if r.returncode != 0:
                print(f"note: {name} at {n} faces: {r.stderr.strip()}")
                continue
            obj = d + ".obj"
            scale_obj(os.path.join(d + "-s", "simplified.obj"), obj, a.size_mm)
            faces = faces_of(obj)
            flat = d + "-flat.csv"
            with open(flat, "w") as f:
                f.write("saliency\n" + "0.5\n" * vertices_of(obj))
            cmd = [a.tactile, "-q", "papercraft", obj, "--units", "mm", "--faces", str(faces),
                   "--saliency", flat, "--clusters", "1", "--net-json", "-o", d + "-t"]
            best = None
            for _ in range(3):
                t0 = time.perf_counter()
                subprocess.run(cmd, check=True)
                dt = time.perf_counter() - t0
                best = dt if best is None else min(best, dt)
            rep = json.load(open(os.path.join(d + "-t", "report.json")))["papercraft"]
            net = json.load(open(os.path.join(d + "-t", "net.json")))
            row = {"mesh": name, "faces": faces, "tactile_command_s": best,
                   "tactile_islands": rep["islands"], "tactile_pages": rep["pages"], "tactile_overlaps": overlaps(net)}
            run_blender = blender and (name, faces) not in reused
            # Rounds of one in-process tactile timing (best of --reps) and one Blender export, so
            # both tools see the same state of the machine (its speed drifts by tens of percent
            # within an hour here); each keeps its best round.
            for _ in range(a.rounds):
                b = subprocess.run([a.cargo, "bench", "-q", "--locked", "-p", "papersvg", "--bench", "peers", "--",
                                    "--reps", str(a.reps), obj], capture_output=True, text=True, check=True)
                inproc = json.loads(b.stdout.strip().splitlines()[-1])
                if (inproc["islands"], inproc["pages"]) != (rep["islands"], rep["pages"]):
                    sys.exit(f"{name} at {n}: the bench made {inproc['islands']} islands on {inproc['pages']} pages, "
                             f"the command {rep['islands']} on {rep['pages']}: not the same net")
                row["tactile_s"] = min(row.get("tactile_s", inproc["seconds"]), inproc["seconds"])
                if not run_blender:
                    continue
                stats = d + "-blender.json"
                if os.path.exists(stats):
                    os.remove(stats)
                b = subprocess.run([blender, "-b", "--factory-startup", "--python",
                                    "bench/blender_paper_model.py", "--", obj, d + "-blender.svg", stats],
                                   capture_output=True, text=True)
                if os.path.exists(stats):
                    s = json.load(open(stats))
                    if "blender_s" not in row or s["seconds"] < row["blender_s"]:
                        row.update({"blender_s": s["seconds"], "blender_islands": s["islands"],
                                    "blender_pages": s["pages"], "blender_overlaps": overlaps(s["pieces"])})
                else:
                    # A failure after a timed round keeps that round's figures.
                    if "blender_s" not in row:
                        err = [l for l in (b.stdout + b.stderr).splitlines() if "Error" in l]
                        row["blender_error"] = err[-1] if err else "exit %d" % b.returncode
                    break
            if (name, faces) in reused:
                row.update(reused[(name, faces)])
            if "blender_s" in row:
                row["speedup"] = row["blender_s"] / row["tactile_s"]
            if not blender and (name, faces) not in reused:
                print("note: blender not installed: peer columns left empty")
            rows.append(row)
            print(json.dumps(row), flush=True)
    with open(os.path.join(a.out, "papercraft-peers.json"), "w") as f:
        json.dump(rows, f, indent=1)
    with open(os.path.join(a.out, "papercraft-peers.md"), "w") as f:
        f.write("| mesh | faces | tactile s (net + SVG) | tactile command s | Blender s (operator) | speed-up | islands (tactile / Blender) | pages | overlaps |\n")
        f.write("|---|---|---|---|---|---|---|---|---|\n")
        for r in rows:
            f.write("| {mesh} | {faces} | {t:.4f} | {c:.3f} | {b} | {sp} | {ti} / {bi} | {tp} / {bp} | {to} / {bo} |\n".format(
                mesh=r["mesh"], faces=r["faces"], t=r["tactile_s"], c=r["tactile_command_s"],
                b=f'{r["blender_s"]:.2f}' if "blender_s" in r else "-",
                sp=f'{r["speedup"]:.0f}x' if "speedup" in r else "-",
                ti=r["tactile_islands"], bi=r.get("blender_islands", "-"),
                tp=r["tactile_pages"], bp=r.get("blender_pages", "-"),
                to=r["tactile_overlaps"], bo=r.get("blender_overlaps", "-")))
    print(open(os.path.join(a.out, "papercraft-peers.md")).read())
    shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
