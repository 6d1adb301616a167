#!/usr/bin/python3
# SPDX-License-Identifier: AGPL-3.0-or-later
"""The core's quality refinement: eikomesh's -q test (TetGen's tetunsuitable callback, which never splits a
tetrahedron with a face on a kept facet or all four corners on the PLC; core/TetgenRun.h) against TetGen's own
-q test (EIKO_TETGEN_Q=tetgen), same input, same machine, one run after the other.

For each surface: `core_fill SURFACE --json` (TetGen core only, checked by eikomesh check's library) in
both modes, then `eikomesh quality --json` on each mesh; prints core and TetGen seconds, tets, check
verdict, mean/max NES and bad cells (NES > 0.9), and the time ratio TetGen-own / ours.

The slow case is a surface of thin triangles cut into pieces (homer Loop-subdivided: its regions of long
thin triangles keep their shape). Default inputs: homer at Loop level 3 (631 k triangles, generated from
../shared/data into --out with its tools/subdivide.py) with --subdomain-faces 50000.

usage: benchmarks/tetgen_quality.py [--build build] [--shared ../shared/data] [--out /tmp/tetgen_quality]
                                    [--level 3] [--max-size 0.0596] [--subdomain-faces 50000] [SURFACE ...]
"""
import argparse, json, os, subprocess, sys, tempfile

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(here)
sys.path.insert(0, here)
from scale import make_input, run_measured  # noqa: E402


def run(a, surf, mode):
    os.environ.pop('EIKO_TETGEN_Q', None)  # run_measured's child inherits the environment
    if mode == 'tetgen':
        os.environ['EIKO_TETGEN_Q'] = 'tetgen'
    out = os.path.join(a.out, os.path.splitext(os.path.basename(surf))[0] + f'_{mode}.vtu')
    cmd = [os.path.join(a.build, 'core_fill'), surf, out, '--json', '--max-size', str(a.max_size),
           '--subdomain-faces', str(a.subdomain_faces)]
    rc, so, se, wall, cpu, rss = run_measured(cmd)
    os.environ.pop('EIKO_TETGEN_Q', None)
    if rc not in (0, 3) or not so.strip():
        sys.exit(f'{" ".join(cmd)} failed ({rc}):\n{se[-2000:]}')
    j = json.loads(so)
    q = subprocess.run([os.path.join(a.build, 'eikomesh'), 'quality', out, '--json', '-q'], capture_output=True,
                       text=True)
    qj = json.loads(q.stdout) if q.returncode == 0 else {}
    os.remove(out)
    return {'mode': mode, 'core': j['timings']['core'], 'tetgen': j['timings']['tetgen'], 'tets': j['tets'],
            'check': 'ok' if j['check_ok'] else 'FAILED', 'nes_mean': qj.get('nes', {}).get('mean', float('nan')),
            'nes_max': qj.get('nes', {}).get('max', float('nan')), 'bad': qj.get('badCells', -1), 'cpu': cpu}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('surfaces', nargs='*')
    ap.add_argument('--build', default=os.path.join(root, 'build'))
    ap.add_argument('--shared', default=os.path.join(root, '..', 'shared', 'data'))
    ap.add_argument('--out', default=os.path.join(tempfile.gettempdir(), 'tetgen_quality'))
    ap.add_argument('--level', type=int, default=3)
    ap.add_argument('--max-size', type=float, default=0.0596)
    ap.add_argument('--subdomain-faces', type=int, default=50000)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    surfaces = a.surfaces or [make_input(a.shared, 'homer.off', a.level, a.out)]
    print(f'| surface | -q test | core s | TetGen s | CPU s | tets | check | NES mean | NES max | NES > 0.9 |')
    print('|---|---|---:|---:|---:|---:|---|---:|---:|---:|')
    for s in surfaces:
        rows = [run(a, s, 'eikomesh'), run(a, s, 'tetgen')]
        for r in rows:
            print(f"| {os.path.basename(s)} | {r['mode']} | {r['core']:.1f} | {r['tetgen']:.1f} | {r['cpu']:.1f} | "
                  f"{r['tets']:,} | {r['check']} | {r['nes_mean']:.3f} | {r['nes_max']:.3f} | {r['bad']:,} |", flush=True)
        print(f"| {os.path.basename(s)} | TetGen's / ours | {rows[1]['core'] / rows[0]['core']:.2f}x | "
              f"{rows[1]['tetgen'] / rows[0]['tetgen']:.2f}x | {rows[1]['cpu'] / rows[0]['cpu']:.2f}x | | | | | |",
              flush=True)


if __name__ == '__main__':
    main()
