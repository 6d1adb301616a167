#!/usr/bin/python3
# eikomesh benchmark — the ball-valve case of Wang & Murgie, "Hybrid Mesh Generation for Viscous Flow
# Simulation", IMR 2006, §5 (Tables 1–4), run through the eikomesh CLI and printed as Markdown beside
# the paper's figures (issue #6):
#   (a) the paper's setting: the surface split into 12 patches (the --feature-angle giving 12 patches,
#       or the closest count, is searched with `eikomesh info`), 3 layers on every patch — Tables 1–4;
#   (b) 5, 10, 20 layers (and 3), growth 1.2, inlet/outlet without layers: invalid cells, coverage,
#       thickness reached, NES, bad cells, cells by type, time;
#   (c) per run: the `eikomesh check` verdict (.vtu) and OpenFOAM's checkMesh verdict (polyMesh).
#
#   /usr/bin/python3 benchmarks/ball_valve_tables.py [--eikomesh BIN] [--out tables.md] [--work DIR]
#
# Debian's /usr/bin/python3, standard library only. OpenFOAM: /usr/share/openfoam/etc/bashrc is
# sourced in a subshell; without it the checkMesh column says "not run".
# SPDX-License-Identifier: AGPL-3.0-or-later
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(HERE)

# The paper's Tables 1–4 (IMR 2006 §5; 5286 prisms from 1762 surface triangles, 3 layers).
PAPER = {
    "prisms": 5286,
    "layer_volume": [(4.776e-5, 4.516e-4), (2.374e-5, 2.851e-4), (1.504e-5, 2.701e-4)],
    "prism_volume": (1.503e-5, 4.516e-4),
    "tet_volume": (2.904e-5, 1.802e-3),
    "aspect_bins": [(0.003443, 0.007660, 2241), (0.007660, 0.011877, 1010), (0.011877, 0.016093, 562),
                    (0.016093, 0.020310, 423), (0.020310, 0.024527, 362), (0.024527, 0.028743, 293),
                    (0.028743, 0.032960, 183), (0.032960, 0.037177, 68), (0.037177, 0.041393, 64),
                    (0.041393, 0.045610, 80)],
    "aspect_mean": 0.012623,  # Table 3 (the text says 0.012632)
    "nes_classes": [710, 3827, 391, 332, 26],  # prisms: Excellent Good Fair Poor Bad
    "nes_mean": 0.16386,
}
NES_LABELS = ["Excellent", "Good", "Fair", "Poor", "Bad"]
NES_RANGES = ["0–0.25", "0.25–0.5", "0.5–0.75", "0.75–0.9", "0.9–1"]


def find_eikomesh(given):
    """The eikomesh binary: --eikomesh, $EIKOMESH, a build*/eikomesh of this tree, or PATH."""
    if given:
        return given
    if os.environ.get("EIKOMESH"):
        return os.environ["EIKOMESH"]
    for d in sorted(os.listdir(SOURCE)):
        p = os.path.join(SOURCE, d, "eikomesh")
        if d.startswith("build") and os.access(p, os.X_OK):
            return p
    p = shutil.which("eikomesh")
    if not p:
        sys.exit("ball_valve_tables.py: eikomesh binary not found (use --eikomesh)")
    return p


def run(cmd, log):
    """Runs cmd, stdout+stderr appended to log; returns (exit code, stdout, seconds)."""
    t = time.monotonic()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    dt = time.monotonic() - t
    with open(log, "a") as f:
        f.write("$ " + " ".join(cmd) + f"\n[exit {p.returncode}, {dt:.2f} s]\n{p.stderr}\n")
    return p.returncode, p.stdout, dt


def one_solid(stl, out):
    """Copy of an ascii STL with all its solids merged into one (no patches), so that
    `--feature-angle` splits it as the paper split its boundary."""
    with open(stl) as f:
        lines = [ln for ln in f if not re.match(r"\s*(end)?solid\b", ln)]
    with open(out, "w") as f:
        f.write("solid ball_valve\n" + "".join(lines) + "endsolid ball_valve\n")


def patch_count(eiko, stl, angle, log):
    rc, out, _ = run([eiko, "info", stl, "--json", "--feature-angle", f"{angle:g}", "--no-self-intersections"], log)
    if rc != 0:
        return None
    return len(json.loads(out)["patches"])


def find_feature_angle(eiko, stl, target, log):
    """The feature angle whose split gives `target` patches, or the closest count: a scan over
    1..89° in 1° steps, refined by 0.05° steps where the count crosses the target. Returns
    (angle, patches, [(angle, patches)] scanned)."""
    scan = [(a, patch_count(eiko, stl, a, log)) for a in range(1, 90)]
    scan = [(a, n) for a, n in scan if n is not None]
    fine = []
    for (a0, n0), (a1, n1) in zip(scan, scan[1:]):
        if (n0 - target) * (n1 - target) < 0:
            fine += [(a0 + 0.05 * k, patch_count(eiko, stl, a0 + 0.05 * k, log)) for k in range(1, 20)]
    allv = sorted([x for x in scan + fine if x[1] is not None])
    best = min(abs(n - target) for _, n in allv)
    hits = [a for a, n in allv if abs(n - target) == best]
    # the middle of the first window of angles that gives the best count (least sensitive)
    window = [hits[0]]
    for a in hits[1:]:
        if any(b > window[-1] and b < a for b, _ in allv):
            break
        window.append(a)
    angle = window[len(window) // 2]
    return angle, dict(allv)[angle], allv, (window[0], window[-1])


def checkmesh(case_dir, log):
    """OpenFOAM checkMesh on a case (system/ copied from tests/flow/case when eikomesh wrote none).
    Returns a short verdict: 'Mesh OK' or 'Failed N: <failed checks>'."""
    rc_file = "/usr/share/openfoam/etc/bashrc"
    if not os.path.exists(rc_file):
        return "not run (no OpenFOAM)"
    if not os.path.exists(os.path.join(case_dir, "system", "controlDict")):
        shutil.copytree(os.path.join(SOURCE, "tests", "flow", "case", "system"), os.path.join(case_dir, "system"),
                        dirs_exist_ok=True)
    p = subprocess.run(["bash", "-c", f'set +eu; . {rc_file} > /dev/null 2>&1; checkMesh -case "{case_dir}"'],
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    with open(log, "a") as f:
        f.write(f"$ checkMesh -case {case_dir}\n{p.stdout}\n")
    no = re.search(r"Mesh non-orthogonality Max: (\S+)", p.stdout)
    nonortho = f" (max non-orthogonality {float(no.group(1)):.1f}°)" if no else ""
    if re.search(r"^\s*Mesh OK\.", p.stdout, re.M):
        return "Mesh OK" + nonortho
    m = re.search(r"Failed (\d+) mesh checks", p.stdout)
    if not m:
        return f"checkMesh exit {p.returncode} (see log)"
    failed = []
    for ln in p.stdout.splitlines():
        ln = ln.strip()
        if ln.startswith("***"):
            ln = re.sub(r"\s*(detected)? which may impair the quality of the results", "", ln)
            failed.append(re.sub(r"\s+", " ", ln.lstrip("* ").rstrip(".")))
    return f"Failed {m.group(1)}: " + "; ".join(failed) + nonortho


def eiko_check(eiko, vtu, surface, log):
    """`eikomesh check` verdict, with --surface (boundary == input surface, vertex for vertex) and,
    when that fails, without it (the no-layer patches are re-stitched, so they differ by design)."""
    def verdict(extra):
        rc, out, _ = run([eiko, "check", vtu, "--json"] + extra, log)
        try:
            j = json.loads(out)
        except json.JSONDecodeError:
            return False, f"exit {rc} (see log)"
        bad = ", ".join(f"{k} {v['count']}" for k, v in j["checks"].items() if v["count"])
        return bool(j.get("ok")), bad
    ok, bad = verdict(["--surface", surface])
    if ok:
        return "ok"
    ok2, bad2 = verdict([])
    return f"with --surface: {bad}; without: " + ("ok" if ok2 else bad2)


def read_foam_list(path, pattern):
    with open(path) as f:
        s = re.sub(r"/\*.*?\*/", "", f.read(), flags=re.S)
    s = s[s.index("}", s.index("FoamFile")) + 1:]
    return re.findall(pattern, s)


def foam_patches_vs_stl(case_dir, stl):
    """Per polyMesh patch: (faces, faces that are not a triangle of the ascii STL `stl`, vertex for
    vertex to 1e-9). Shows which patches the layers changed (the no-layer ones are re-stitched)."""
    pm = os.path.join(case_dir, "constant", "polyMesh")
    P = [tuple(round(float(x), 9) for x in t.split()) for t in read_foam_list(os.path.join(pm, "points"), r"\(([^()]*)\)")]
    F = [[int(x) for x in t.split()] for t in read_foam_list(os.path.join(pm, "faces"), r"\d+\(([^()]*)\)")]
    tri, cur = set(), []
    with open(stl) as f:
        for ln in f:
            t = ln.split()
            if t and t[0] == "vertex":
                cur.append(tuple(round(float(x), 9) for x in t[1:4]))
                if len(cur) == 3:
                    tri.add(tuple(sorted(cur)))
                    cur = []
    with open(os.path.join(pm, "boundary")) as f:
        b = f.read()
    out = {}
    for name, nf, sf in re.findall(r"(\w+)\s*\{[^}]*?nFaces\s+(\d+);\s*startFace\s+(\d+);", b, re.S):
        faces = F[int(sf):int(sf) + int(nf)]
        out[name] = (len(faces), sum(1 for fc in faces if tuple(sorted(P[i] for i in fc)) not in tri))
    return out


def mesh(eiko, surface, name, args, work, log, foam=True):
    """One `eikomesh mesh` run to .vtu (+ --json, --report) and, when foam, the same case to a polyMesh.
    Returns the JSON summary with 'seconds', 'check' and 'checkmesh' added, or {'error': ...}."""
    vtu = os.path.join(work, name + ".vtu")
    cmd = [eiko, "mesh", surface, "-o", vtu, "--json", "--report", os.path.join(work, name + ".html")] + args
    rc, out, dt = run(cmd, log)
    if rc != 0:
        return {"error": f"eikomesh mesh exit {rc}", "cmd": " ".join(cmd)}
    j = json.loads(out)
    j["seconds"] = dt
    j["cmd"] = " ".join(["eikomesh"] + cmd[1:])
    j["check"] = eiko_check(eiko, vtu, surface, log)
    if foam:
        fdir = os.path.join(work, name + "_foam")
        shutil.rmtree(fdir, ignore_errors=True)
        rc, out2, _ = run([eiko, "mesh", surface, "-o", fdir, "--format", "foam", "--json"] + args, log)
        if rc != 0:
            j["checkmesh"] = f"foam write failed (exit {rc})"
        else:
            cells2 = json.loads(out2)["cells"]["total"]
            j["checkmesh"] = checkmesh(fdir, log)
            try:
                j["patches_vs_stl"] = foam_patches_vs_stl(fdir, surface)
            except (OSError, ValueError, IndexError) as e:
                j["patches_vs_stl"] = {"error": str(e)}
            if cells2 != j["cells"]["total"]:
                j["checkmesh"] += f" (polyMesh run: {cells2} cells)"
    else:
        j["checkmesh"] = "not run"
    return j


def extract_cut_svg(html):
    """The mesh-cut SVG (the one whose <desc> starts 'eikomesh mesh cut') from an eikomesh report."""
    for m in re.finditer(r"<svg\b.*?</svg>", html, re.S):
        if "<desc>eikomesh mesh cut" in m.group(0):
            return m.group(0)
    raise ValueError("no mesh cut in the report")


def cut_with_zoom(svg, zoom, width=960):
    """A standalone SVG: eikomesh's mesh cut as it is, and below it the same polygons cropped to the
    window zoom = (u0, u1, v0, v1) in plane coordinates (the cut's <desc> gives the window it drew),
    with the zoomed region outlined in the full cut. Only polygons meeting the window are copied."""
    desc = re.search(r"window u (\S+)\.\.(\S+), v (\S+)\.\.(\S+);", svg)
    clip = re.search(r'<clipPath id="cutwin"><rect x="(\S+)" y="(\S+)" width="(\S+)" height="(\S+)"/>', svg)
    if not desc or not clip:
        raise ValueError("unexpected mesh-cut SVG layout")
    U0, U1, V0, V1 = (float(x.rstrip(";,")) for x in desc.groups())
    X, Y, W, H = (float(x) for x in clip.groups())
    sx, sy = W / (U1 - U0), H / (V1 - V0)
    px = lambda u: X + (u - U0) * sx  # noqa: E731
    py = lambda v: Y + (V1 - v) * sy  # noqa: E731  (v points up, SVG y down)
    u0, u1, v0, v1 = zoom
    x0, x1, y0, y1 = px(u0), px(u1), py(v1), py(v0)
    k = width / (x1 - x0)  # zoom scale
    zh = (y1 - y0) * k
    full_w = int(re.search(r'width="(\d+)"', svg).group(1))
    full_h = int(re.search(r'height="(\d+)"', svg).group(1))
    inner = svg[svg.index(">") + 1: svg.rindex("</svg>")]
    # zoom panel: the polygon groups, polygons outside the window dropped
    groups = []
    for g in re.finditer(r'<g fill="([^"]+)">(.*?)</g>', svg, re.S):
        polys = []
        for pm in re.finditer(r'<polygon points="([^"]+)"/>', g.group(2)):
            pts = [tuple(map(float, q.split(","))) for q in pm.group(1).split()]
            xs, ys = [q[0] for q in pts], [q[1] for q in pts]
            if max(xs) >= x0 and min(xs) <= x1 and max(ys) >= y0 and min(ys) <= y1:
                polys.append(pm.group(0))
        if polys:
            groups.append(f'<g fill="{g.group(1)}">' + "\n".join(polys) + "</g>")
    top = full_h + 30
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{max(full_w, width + 20)}" height="{int(top + zh + 10)}" '
           f'font-family="sans-serif">',
           f'<rect x="0" y="0" width="{max(full_w, width + 20)}" height="{int(top + zh + 10)}" fill="white"/>',
           f'<g>{inner}</g>',
           f'<rect x="{x0:.2f}" y="{y0:.2f}" width="{x1 - x0:.2f}" height="{y1 - y0:.2f}" fill="none" '
           f'stroke="#d62728" stroke-width="1.5"/>',
           f'<text x="10" y="{full_h + 20}" font-size="14">zoom (red box): u = {u0:g}..{u1:g}, '
           f'v = {v0:g}..{v1:g} (mesh units), magnified {k:.1f}x</text>',
           f'<svg x="10" y="{top}" width="{width}" height="{zh:.1f}" viewBox="{x0:.2f} {y0:.2f} {x1 - x0:.2f} {y1 - y0:.2f}">',
           f'<g stroke="#202020" stroke-width="{0.8 / k:.4f}" stroke-linejoin="round">',
           *groups, "</g></svg>",
           f'<rect x="10" y="{top}" width="{width}" height="{zh:.1f}" fill="none" stroke="#d62728" stroke-width="1.5"/>',
           "</svg>"]
    return "\n".join(out)


def make_picture(eiko, surface, work, log, out_svg, layers, h1, zoom):
    """Meshes `surface` (layers, h1, growth 1.2, inlet/outlet without layers) with --report, takes the
    report's mesh cut, adds a zoom and writes out_svg (+ .png beside it when rsvg-convert exists)."""
    html = os.path.join(work, "picture.html")
    rc, _, _ = run([eiko, "mesh", surface, "-o", os.path.join(work, "picture.vtu"), "--layers", str(layers),
                    "--first-height", f"{h1:g}", "--growth", "1.2", "--no-layers", "inlet,outlet",
                    "--report", html], log)
    if rc != 0:
        sys.exit(f"ball_valve_tables.py: the picture mesh failed (exit {rc}); log: {log}")
    with open(html) as f:
        svg = cut_with_zoom(extract_cut_svg(f.read()), zoom)
    tmp = out_svg + ".tmp"
    with open(tmp, "w") as f:
        f.write(svg + "\n")
    os.replace(tmp, out_svg)
    png = os.path.splitext(out_svg)[0] + ".png"
    if shutil.which("rsvg-convert"):
        subprocess.run(["rsvg-convert", "-o", png + ".tmp", out_svg], check=True)
        os.replace(png + ".tmp", png)
    return out_svg, png


def g(v, p=4):
    return f"{v:.{p}g}" if isinstance(v, (int, float)) else str(v)


def tables_a(r, angle, patches, window, h1):
    q = r["quality"]
    P = PAPER
    o = []
    o.append(f"### (a) The paper's setting: {patches} patches, 3 layers\n")
    o.append(f"`{r['cmd']}`\n")
    o.append(f"Surface merged into one solid, split at `--feature-angle {angle:g}` → {patches} patches "
             f"(counts from {window[0]:g}° to {window[1]:g}°); layers on every patch, as the paper does "
             f"(all its 1762 faces carry prisms). First height {h1:g} in, growth 1.2 (the paper gives neither).\n")
    o.append("| | paper | eikomesh |\n|---|---:|---:|")
    o.append(f"| surface triangles | 1762 | {r['surface']['triangles']} |")
    o.append(f"| prisms | {P['prisms']} | {r['cells']['prism']} |")
    o.append(f"| tetrahedra | — | {r['cells']['tet']} |")
    o.append(f"| mean NES (prisms) | {P['nes_mean']} | {q['nes']['meanPrisms']:.5f} |")
    o.append(f"| Bad prisms (NES ≥ 0.9) | {P['nes_classes'][4]} | {q['nes']['classes'][4]['prisms']} |")
    o.append(f"| mean aspect ratio | {P['aspect_mean']} | {q['aspectRatio']['mean']:.6f} |")
    o.append(f"| invalid cells | — | {r['invalid_cells']} |")
    o.append("")
    o.append("**Table 1. Prism volume range per layer (in³)**\n")
    o.append("| layer | paper min | paper max | eikomesh min | eikomesh max |\n|---:|---:|---:|---:|---:|")
    for k, lv in enumerate(q["layerVolume"]):
        pm = P["layer_volume"][k] if k < 3 else ("—", "—")
        o.append(f"| {lv['layer']} | {g(pm[0])} | {g(pm[1])} | {lv['min']:.4g} | {lv['max']:.4g} |")
    o.append("")
    o.append("**Table 2. Overall volume range (in³)**\n")
    o.append("| type | paper min | paper max | eikomesh count | eikomesh min | eikomesh max |\n|---|---:|---:|---:|---:|---:|")
    tv = q["typeVolume"]
    for name, pv in (("prism", P["prism_volume"]), ("tetrahedron", P["tet_volume"])):
        t = tv.get(name)
        if t:
            o.append(f"| {name} | {pv[0]:.4g} | {pv[1]:.4g} | {t['count']} | {t['min']:.4g} | {t['max']:.4g} |")
    o.append("")
    o.append("**Table 3. Aspect ratio of prisms (paper eq. 4), 10 equal bins between min and max**\n")
    o.append("| bin | paper range | paper prisms | % | eikomesh range | eikomesh prisms | % |\n|---:|---|---:|---:|---|---:|---:|")
    n = max(1, q["aspectRatio"]["prisms"])
    for b, (h, pb) in enumerate(zip(q["aspectRatio"]["histogram"], P["aspect_bins"])):
        o.append(f"| {b + 1} | {pb[0]:.6f}–{pb[1]:.6f} | {pb[2]} | {100 * pb[2] / P['prisms']:.2f} | "
                 f"{h['from']:.6f}–{h['to']:.6f} | {h['count']} | {100 * h['count'] / n:.2f} |")
    o.append(f"| mean | | {P['aspect_mean']} | | | {q['aspectRatio']['mean']:.6f} | |")
    o.append("")
    o.append("**Table 4. Normalised equiangular skewness**\n")
    o.append("| NES | class | paper prisms | % | eikomesh prisms | % | eikomesh all cells | % |\n"
             "|---|---|---:|---:|---:|---:|---:|---:|")
    cells = max(1, q["cells"])
    for c in range(5):
        cl = q["nes"]["classes"][c]
        o.append(f"| {NES_RANGES[c]} | {NES_LABELS[c]} | {P['nes_classes'][c]} | "
                 f"{100 * P['nes_classes'][c] / P['prisms']:.2f} | {cl['prisms']} | {100 * cl['prisms'] / n:.2f} | "
                 f"{cl['cells']} | {100 * cl['cells'] / cells:.2f} |")
    o.append(f"| mean | | {P['nes_mean']} | | {q['nes']['meanPrisms']:.5f} | | {q['nes']['mean']:.5f} | |")
    o.append("")
    return "\n".join(o)


def table_b(runs, h1):
    o = []
    o.append("### (b) Layers 3, 5, 10, 20 — growth 1.2, inlet/outlet without layers\n")
    o.append(f"First height h1 = {h1:g} in for every count (20 layers: total = h1·(1.2²⁰−1)/0.2 = "
             f"{h1 * (1.2 ** 20 - 1) / 0.2:.4g} in = {100 * h1 * (1.2 ** 20 - 1) / 0.2 / 0.5:.1f}% of the 0.5 in "
             "pipe radius).\n")
    hdr = ["layers", "total T (in)", "invalid cells", "wall faces at full T", "thickness reached", "min ratio",
           "mean NES (all / prisms)", "Bad (NES ≥ 0.9) all / prisms", "prisms", "tets", "cells", "time (s)",
           "eikomesh check", "OpenFOAM checkMesh"]
    o.append("| " + " | ".join(hdr) + " |\n|" + "---:|" * 12 + "---|---|")
    for n, r in runs:
        if "error" in r:
            o.append(f"| {n} | " + " | ".join(["—"] * 11) + f" | {r['error']} | |")
            continue
        q, L = r["quality"], r["layers"]
        o.append(f"| {n} | {L['distances'][-1]:.4g} | {r['invalid_cells']} | {100 * L['wall_faces_full_thickness']:.2f}% | "
                 f"{100 * L['thickness_reached']:.2f}% | {L['min_thickness_ratio']:.3f} | "
                 f"{q['nes']['mean']:.4f} / {q['nes']['meanPrisms']:.4f} | {q['badCells']} / {q['nes']['classes'][4]['prisms']} | "
                 f"{r['cells']['prism']} | {r['cells']['tet']} | {r['cells']['total']} | {r['seconds']:.1f} | "
                 f"{r['check']} | {r['checkmesh']} |")
    o.append("")
    return "\n".join(o)


def table_side_by_side(a, runs):
    """The closing note's table: paper vs eikomesh at 3 (paper setting), 3, 5, 10, 20 layers."""
    cols = [("paper (3)", None), ("3, 12-patch setting", a)] + [(f"{n}", r) for n, r in runs]
    o = ["### Side by side\n", "| | " + " | ".join(c for c, _ in cols) + " |", "|---|" + "---:|" * len(cols)]

    def row(label, f, paper):
        vals = [paper] + [("—" if (r is None or "error" in r) else f(r)) for _, r in cols[1:]]
        o.append(f"| {label} | " + " | ".join(str(v) for v in vals) + " |")

    row("prisms", lambda r: r["cells"]["prism"], PAPER["prisms"])
    row("tetrahedra", lambda r: r["cells"]["tet"], "—")
    row("invalid cells", lambda r: r["invalid_cells"], "—")
    row("mean NES, prisms", lambda r: f"{r['quality']['nes']['meanPrisms']:.4f}", PAPER["nes_mean"])
    row("Bad prisms (NES ≥ 0.9)", lambda r: r["quality"]["nes"]["classes"][4]["prisms"], PAPER["nes_classes"][4])
    row("mean aspect ratio", lambda r: f"{r['quality']['aspectRatio']['mean']:.5f}", PAPER["aspect_mean"])
    row("wall faces with all layers", lambda r: f"{100 * r['layers'].get('wall_faces_all_layers', float('nan')):.1f}%", "—")
    row("wall faces at full thickness", lambda r: f"{100 * r['layers']['wall_faces_full_thickness']:.1f}%", "—")
    row("nodes where the layers end", lambda r: r['layers'].get('nodes_layers_end', '—'), "—")
    row("thickness reached", lambda r: f"{100 * r['layers']['thickness_reached']:.1f}%", "—")
    row("eikomesh check", lambda r: "ok" if r["check"] == "ok" else
        ("ok without --surface" if r["check"].endswith("without: ok") else "FAIL"), "—")
    row("checkMesh", lambda r: r["checkmesh"].split(":")[0], "—")
    o.append("")
    return "\n".join(o)


def pvs(r):
    """'wall 0/1592, inlet 102/102, ...' from mesh()'s patches_vs_stl."""
    v = r.get("patches_vs_stl")
    if not v:
        return "—"
    if "error" in v:
        return v["error"]
    if len(v) > 4:
        bad = sum(b for _, b in v.values())
        return f"{bad} of {sum(n for n, _ in v.values())} faces in {len(v)} patches"
    return ", ".join(f"{k} {b}/{n}" for k, (n, b) in v.items())


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--eikomesh", help="eikomesh binary (default $EIKOMESH or build*/eikomesh)")
    ap.add_argument("--surface", default=os.path.join(SOURCE, "data", "ball_valve.stl"))
    ap.add_argument("--out", help="also write the Markdown here")
    ap.add_argument("--work", help="keep meshes, reports and the log here (default: a temporary directory)")
    ap.add_argument("--patches", type=int, default=12, help="patch count of the paper's setting")
    ap.add_argument("--paper-first-height", type=float, default=0.005, help="h1 of the paper's setting (in)")
    ap.add_argument("--first-height", type=float, default=2e-4, help="h1 of the layer-count runs (in)")
    ap.add_argument("--layers", default="3,5,10,20", help="layer counts of table (b)")
    ap.add_argument("--no-foam", action="store_true", help="skip the OpenFOAM checkMesh runs")
    ap.add_argument("--cut-svg", help="also write the README picture: the report's mesh cut + a zoom (SVG, PNG)")
    ap.add_argument("--cut-layers", type=int, default=5, help="layers of the picture's mesh (h1 = --paper-first-height)")
    ap.add_argument("--cut-zoom", default="-1.1,0.1,0,0.6", help="zoom window u0,u1,v0,v1 in the cut plane")
    ap.add_argument("--picture-only", action="store_true", help="only the picture (with --cut-svg)")
    a = ap.parse_args()

    eiko = find_eikomesh(a.eikomesh)
    work = a.work or tempfile.mkdtemp(prefix="eiko_valve_")
    os.makedirs(work, exist_ok=True)
    log = os.path.join(work, "log.txt")
    open(log, "w").close()

    if a.cut_svg:
        svg, png = make_picture(eiko, a.surface, work, log, a.cut_svg, a.cut_layers, a.paper_first_height,
                                [float(x) for x in a.cut_zoom.split(",")])
        print(f"wrote {svg} ({os.path.getsize(svg)} bytes)" + (f" and {png}" if os.path.exists(png) else ""),
              file=sys.stderr)
        if a.picture_only:
            return

    one = os.path.join(work, "ball_valve_one_solid.stl")
    one_solid(a.surface, one)
    angle, patches, scan, window = find_feature_angle(eiko, one, a.patches, log)
    ra = mesh(eiko, one, "paper_3", ["--layers", "3", "--first-height", f"{a.paper_first_height:g}",
                                     "--growth", "1.2", "--feature-angle", f"{angle:g}"], work, log, not a.no_foam)
    if "error" in ra:
        sys.exit(f"ball_valve_tables.py: the paper's setting failed: {ra['error']} ({ra['cmd']}); log: {log}")
    runs = []
    for n in [int(x) for x in a.layers.split(",") if x]:
        runs.append((n, mesh(eiko, a.surface, f"layers_{n}",
                             ["--layers", str(n), "--first-height", f"{a.first_height:g}", "--growth", "1.2",
                              "--no-layers", "inlet,outlet"], work, log, not a.no_foam)))

    md = [f"## Ball valve (Wang & Murgie 2006 §5) — `{os.path.relpath(a.surface, SOURCE)}`\n",
          f"eikomesh {eiko}; work directory {work}.\n",
          "Feature-angle scan (angle° → patches): " +
          ", ".join(f"{x:g}→{n}" for x, n in scan if float(x).is_integer() and (x % 5 == 0 or x < 20)) + "\n",
          tables_a(ra, angle, patches, window, a.paper_first_height),
          table_b(runs, a.first_height),
          "### (c) Checks\n",
          "| run | eikomesh check (.vtu) | OpenFOAM checkMesh (polyMesh) | polyMesh faces not in the STL, per patch |\n"
          "|---|---|---|---|",
          f"| paper setting, 3 layers | {ra['check']} | {ra['checkmesh']} | {pvs(ra)} |"]
    md += [f"| {n} layers | {r.get('check', '—')} | {r.get('checkmesh', r.get('error', '—'))} | {pvs(r)} |"
           for n, r in runs]
    md += ["", table_side_by_side(ra, runs)]
    text = "\n".join(md)
    print(text)
    if a.out:
        tmp = a.out + ".tmp"
        with open(tmp, "w") as f:
            f.write(text + "\n")
        os.replace(tmp, a.out)


if __name__ == "__main__":
    main()
