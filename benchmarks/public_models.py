#!/usr/bin/python3
"""Issue #5's table: `eikomesh mesh` with its defaults on every watertight model of ../shared/data, then
`eikomesh check` and OpenFOAM's checkMesh on the polyMesh it wrote. Prints a Markdown table.

usage: benchmarks/public_models.py [--eikomesh build/eikomesh] [--shared ../shared/data] [--work DIR]
                                   [--timeout 600] [--extra "--layers 5"] [--only a.off,b.stl]
                                   [--random-options SEED] [--transform SEED]

--random-options SEED draws per model a side (inside, or outside in a box or sphere farfield), 1-20
layers, growth 1.05-1.35 and, for half of them, a first height of 1e-4..5e-3 of the diagonal (the
options in the table's first column).

--transform SEED meshes, instead of each model, a copy under a random affine map: a rotation, scale
factors 0.3-3 per axis (stretched triangles, thinner gaps one way) and a shift by up to a diagonal
(written by meshio as OFF; patches are lost). The factors are in the table's first column.
"""
import argparse, glob, json, os, random, re, shutil, subprocess, sys, tempfile, time

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(here)
SYSTEM = {
    'controlDict': 'application simpleFoam;\nstartFrom startTime;\nstartTime 0;\nstopAt endTime;\nendTime 1;\n'
                   'deltaT 1;\nwriteControl timeStep;\nwriteInterval 1;\n',
    'fvSchemes': 'ddtSchemes{default steadyState;}\ngradSchemes{default Gauss linear;}\ndivSchemes{default none;}\n'
                 'laplacianSchemes{default Gauss linear corrected;}\ninterpolationSchemes{default linear;}\n'
                 'snGradSchemes{default corrected;}\n',
    'fvSolution': '',
}
HEADER = 'FoamFile\n{\n    version 2.0;\n    format ascii;\n    class dictionary;\n    object %s;\n}\n'


def checkmesh(case):
    sysdir = os.path.join(case, 'system')
    os.makedirs(sysdir, exist_ok=True)
    for name, body in SYSTEM.items():
        path = os.path.join(sysdir, name)
        if not os.path.exists(path):
            with open(path, 'w') as f:
                f.write(HEADER % name + body)
    rc = 'source /usr/share/openfoam/etc/bashrc >/dev/null 2>&1; checkMesh -case ' + case
    p = subprocess.run(['bash', '-c', rc], capture_output=True, text=True)
    out = p.stdout
    if 'Mesh OK' in out:
        return 'Mesh OK'
    failed = re.findall(r'\*\*\*([^\n]*)', out)
    m = re.search(r'Failed (\d+) mesh checks', out)
    return ('Failed %s: ' % (m.group(1) if m else '?')) + '; '.join(x.strip()[:70] for x in failed[:2])


def random_options(rng, diag):
    """Options a user might pass, drawn per model (--random-options); lengths relative to the diagonal."""
    o = ["--layers", str(rng.choice([1, 2, 3, 5, 8, 12, 20])), "--growth", "%.2f" % rng.uniform(1.05, 1.35)]
    if rng.random() < 0.5:
        o += ["--first-height", "%.3g" % (diag * 10 ** rng.uniform(-4, -2.3))]
    if rng.random() < 0.5:
        o += ["--side", "out", "--farfield", rng.choice(["box", "sphere"])]
    return o


def transformed(rng, path, out):
    """A copy of the surface at path under a random rotation, per-axis scale and shift (--transform)."""
    import meshio
    import numpy as np
    m = meshio.read(path)
    q, r = np.linalg.qr(np.array([[rng.gauss(0, 1) for _ in range(3)] for _ in range(3)]))
    q = q * np.sign(np.diag(r))  # a uniformly random orthogonal map
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]  # a rotation: a reflection would turn the surface inside out
    scale = [10 ** rng.uniform(-0.52, 0.48) for _ in range(3)]
    p = m.points.astype(float)
    diag = float(np.linalg.norm(p.max(axis=0) - p.min(axis=0)))
    p = (p * scale) @ q.T + [rng.uniform(-diag, diag) for _ in range(3)]
    tri = [c.data for c in m.cells if c.type == 'triangle']
    meshio.write(out, meshio.Mesh(p, [('triangle', np.concatenate(tri))]), file_format='off')
    return 'scale %.2f %.2f %.2f' % tuple(scale)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--eikomesh', default=os.path.join(root, 'build', 'eikomesh'))
    ap.add_argument('--shared', default=os.path.join(root, '..', 'shared', 'data'))
    ap.add_argument('--work', default=None)
    ap.add_argument('--timeout', type=float, default=600)
    ap.add_argument('--extra', default='')
    ap.add_argument('--only', default='')
    ap.add_argument('--skip', default='', help='models to leave out, e.g. bunny00.off,cubeandring_netgen.stl (the largest)')
    ap.add_argument('--random-options', type=int, default=None, metavar='SEED', help='draw options per model')
    ap.add_argument('--transform', type=int, default=None, metavar='SEED', help='mesh a randomly mapped copy')
    a = ap.parse_args()
    work = a.work or tempfile.mkdtemp(prefix='eiko_models_')
    models = sorted(glob.glob(os.path.join(a.shared, '*.*')))
    models = [m for m in models if os.path.splitext(m)[1].lower() in ('.stl', '.off', '.obj', '.ply')]
    if a.only:
        models = [m for m in models if os.path.basename(m) in a.only.split(',')]
    models = [m for m in models if os.path.basename(m) not in a.skip.split(',')]
    print('| model | cells | prisms | tets | pyramids | wall faces with all layers / at full thickness / thickness reached '
          '| time (s), TetGen share | eikomesh check | checkMesh |')
    print('|---|---:|---:|---:|---:|---|---|---|---|')
    for m in models:
        name = os.path.splitext(os.path.basename(m))[0].replace('.', '_')  # a case directory has no extension
        case = os.path.join(work, name)
        shutil.rmtree(case, ignore_errors=True)
        t0 = time.time()
        extra = a.extra.split()
        label = name
        if a.transform is not None:
            os.makedirs(work, exist_ok=True)
            mapped = os.path.join(work, name + '_mapped.off')
            label += ' (' + transformed(random.Random('%d %s' % (a.transform, name)), m, mapped) + ')'
            m = mapped
        if a.random_options is not None:
            info = json.loads(subprocess.run([a.eikomesh, 'info', '--json', m], capture_output=True, text=True).stdout)
            lo, hi = info['bbox']['min'], info['bbox']['max']
            diag = sum((h - l) ** 2 for l, h in zip(lo, hi)) ** 0.5
            extra += random_options(random.Random('%d %s' % (a.random_options, name)), diag)
            label += ' `' + ' '.join(extra) + '`'
        try:
            p = subprocess.run([a.eikomesh, 'mesh', m, '-o', case, '--json', '-q'] + extra,
                               capture_output=True, text=True, timeout=a.timeout)
        except subprocess.TimeoutExpired:
            print(f'| {label} | timed out after {a.timeout:.0f} s | | | | | | | |', flush=True)
            continue
        if p.returncode:
            err = p.stderr.strip().splitlines()
            err = [l for l in err if 'error' in l or 'failed' in l] or err
            print(f'| {label} | exit {p.returncode}: {err[-1][:160] if err else ""} | | | | | | | |', flush=True)
            continue
        j = json.loads(p.stdout)
        c = j['cells']
        t = j['timings']
        share = t.get('core (TetGen alone)', 0) / max(t['total'], 1e-9)
        vtu = os.path.join(work, name + '.vtu')
        # A surface of slivers is remeshed by default, --remesh / --defeature change it too: check
        # against the surface meshed, not the input.
        meshed = os.path.join(work, name + '_meshed.stl')
        extra = extra + ['--write-surface', meshed]
        try:
            subprocess.run([a.eikomesh, 'mesh', m, '-o', vtu, '-q'] + extra, capture_output=True,
                           timeout=a.timeout)
        except subprocess.TimeoutExpired:
            pass
        chk = subprocess.run([a.eikomesh, 'check', vtu, '--surface', meshed, '-q'], capture_output=True, text=True)
        verdict = 'ok' if chk.returncode == 0 else 'FAIL: ' + ' '.join(
            l.strip() for l in chk.stdout.splitlines() if l.strip().startswith('FAIL'))[:100]
        lay = j['layers']
        print(f"| {label} | {c['total']} | {c['prism']} | {c['tet']} | {c['pyramid']} | "
              f"{100 * lay.get('wall_faces_all_layers', float('nan')):.1f} % / "
              f"{100 * lay['wall_faces_full_thickness']:.1f} % / {100 * lay['thickness_reached']:.1f} % | "
              f"{t['total']:.1f}, {100 * share:.0f} % | {verdict} | {checkmesh(case)} |", flush=True)
    print(f'\n(work directory: {work})', file=sys.stderr)


if __name__ == '__main__':
    main()
