#!/usr/bin/python3
"""Scaling benchmark (issue #7): the whole `eikomesh mesh` pipeline on 0.15M-10M-triangle surfaces.

Inputs are generated (not committed) from ../shared/data models by its tools/subdivide.py (Loop), one model
family at several levels so the slope measures size alone. For each input: peak RSS and time per stage
(from `eikomesh mesh --json`), cells produced; then log-log slopes of time against triangles per stage, and
figures (PNG + SVG) of time and memory against triangles.

usage: benchmarks/scale.py [--eikomesh build/eikomesh] [--model homer.off] [--levels 2,3,4,5]
                           [--out bench-scale] [--layers 3] [--threads 2]
Needs Debian's python3 (numpy, matplotlib): run it as /usr/bin/python3 or ./benchmarks/scale.py.
"""
import argparse, csv, json, math, os, subprocess, sys, time

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(here)


def run(cmd, **kw):
    t0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True, **kw)
    return p, time.time() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--eikomesh', default=os.path.join(root, 'build', 'eikomesh'))
    ap.add_argument('--shared', default=os.path.join(root, '..', 'shared', 'data'))
    ap.add_argument('--model', default='homer.off')
    ap.add_argument('--levels', default='2,3,4,5')
    ap.add_argument('--out', default='bench-scale')
    ap.add_argument('--layers', type=int, default=3)
    ap.add_argument('--threads', type=int, default=0)
    ap.add_argument('--extra', default='', help='extra options for eikomesh mesh')
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    src = os.path.join(a.shared, a.model)
    if not os.path.exists(src):
        sys.exit(f'scale.py: {src} not found (the public sample set lives in ../shared/data)')
    base = os.path.splitext(a.model)[0]
    rows = []
    for lv in [int(x) for x in a.levels.split(',')]:
        surf = os.path.join(a.out, f'{base}_L{lv}.stl')
        if not os.path.exists(surf):
            if lv == 0:
                surf = src
            else:
                p, _ = run(['/usr/bin/python3', os.path.join(a.shared, 'tools', 'subdivide.py'), src, surf,
                            '--levels', str(lv), '--scheme', 'loop'])
                if p.returncode:
                    sys.exit(p.stderr)
        out = os.path.join(a.out, f'{base}_L{lv}.vtu')
        cmd = [a.eikomesh, 'mesh', surf, '-o', out, '--json', '-q', '--layers', str(a.layers),
               '--no-self-intersections'] + (['--threads', str(a.threads)] if a.threads else []) + a.extra.split()
        print('running', ' '.join(cmd), file=sys.stderr, flush=True)
        p, wall = run(cmd)
        if p.returncode:
            print(f'level {lv}: eikomesh exit {p.returncode}: {p.stderr.strip()[-600:]}', file=sys.stderr)
            rows.append({'level': lv, 'triangles': None, 'status': f'exit {p.returncode}', 'wall': wall,
                         'error': p.stderr.strip().splitlines()[-1] if p.stderr.strip() else ''})
            continue
        j = json.loads(p.stdout)
        r = {'level': lv, 'status': 'ok', 'wall': wall, 'peak_rss_mib': j['peak_rss_bytes'] / 2**20,
             'cells': j['cells']['total'], 'prisms': j['cells']['prism'], 'tets': j['cells']['tet'],
             'active_voxels': j['field']['active_voxels'], 'field_mib': j['field']['memory_bytes'] / 2**20}
        r.update({f't_{k}': v for k, v in j['timings'].items()})
        r['triangles'] = j['surface']['triangles']
        rows.append(r)
        try:
            os.remove(out)
        except OSError:
            pass
    keys = sorted({k for r in rows for k in r})
    with open(os.path.join(a.out, 'scale.csv'), 'w', newline='') as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    stages = ['surface', 'field', 'layers', 'core', 'quality', 'write', 'total']
    ok = [r for r in rows if r['status'] == 'ok' and r['triangles']]
    print('| triangles | cells | peak RSS MiB | ' + ' | '.join(f'{s} s' for s in stages) + ' |')
    print('|' + '---:|' * (3 + len(stages)))
    for r in ok:
        print(f"| {r['triangles']:,} | {r['cells']:,} | {r['peak_rss_mib']:.0f} | " +
              ' | '.join(f"{r.get('t_' + s, 0):.2f}" for s in stages) + ' |')
    for r in rows:
        if r['status'] != 'ok':
            print(f"level {r['level']}: {r['status']} {r.get('error', '')}")
    if len(ok) >= 2:
        import numpy as np
        x = np.log([r['triangles'] for r in ok])
        print('\nlog-log slope of time against triangles (<= 1.1 is linear enough):')
        for s in stages + ['peak_rss_mib']:
            y = [r.get('t_' + s, r.get(s)) for r in ok]
            if all(v and v > 0 for v in y):
                print(f'  {s}: {np.polyfit(x, np.log(y), 1)[0]:.2f}')
        try:
            import matplotlib
            matplotlib.use('Agg')
            import matplotlib.pyplot as plt
            fig, ax = plt.subplots(1, 2, figsize=(10, 4))
            tri = [r['triangles'] for r in ok]
            for s in stages:
                ax[0].loglog(tri, [max(r.get('t_' + s, 0), 1e-3) for r in ok], 'o-', label=s)
            ax[0].set_xlabel('surface triangles'); ax[0].set_ylabel('time (s)'); ax[0].legend(fontsize=7)
            ax[1].loglog(tri, [r['peak_rss_mib'] for r in ok], 'o-', label='peak RSS')
            ax[1].loglog(tri, [r['field_mib'] for r in ok], 's-', label='distance field')
            ax[1].set_xlabel('surface triangles'); ax[1].set_ylabel('MiB'); ax[1].legend(fontsize=7)
            fig.tight_layout()
            for ext in ('png', 'svg'):
                fig.savefig(os.path.join(a.out, f'scale.{ext}'))
        except ImportError:
            print('matplotlib missing: no figure', file=sys.stderr)


if __name__ == '__main__':
    main()
