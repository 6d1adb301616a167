#!/usr/bin/python3
# SPDX-License-Identifier: AGPL-3.0-or-later
"""Scaling benchmark (issue #7): the whole `eikomesh mesh` pipeline on 0.15M-10M-triangle surfaces.

Inputs are generated (not committed) from ../shared/data models by its tools/subdivide.py (Loop), one model
family at several levels so the slope measures size alone (homer.off, 9856 triangles: levels 2..5 give
158k, 631k, 2.5M, 10.1M). For each input: peak RSS and wall time per stage (from `eikomesh mesh --json`),
CPU time and the peak RSS of the whole process tree (wait4: includes TetGen's forked child, which the
CLI's own VmHWM does not see), cells produced, field bytes per active voxel and per triangle; then
log-log slopes against triangles per stage (<= 1.1 is the target) and figures (PNG + SVG) of time and
memory against triangles. Each run's log (eikomesh's stderr) is kept in --out as <input>_<tag>.log.
Optional: --threads-sweep 1,2 repeats one level with each thread count
(speed-up of the parallel stages), --read-bench runs benchmarks/scale_read (read/weld/check phases,
RSS after read against file size).

usage: benchmarks/scale.py [--eikomesh build/eikomesh] [--model homer.off] [--levels 2,3,4]
                           [--out /tmp/scale] [--layers 3] [--max-size-frac 0.05] [--as-limit 20e9]
                           [--threads-sweep 1,2 --sweep-level 3] [--read-bench build/scale_read]
                           [--input extra.stl ...]
Needs Debian's python3 (numpy, matplotlib): run it as /usr/bin/python3 or ./benchmarks/scale.py.
Timings are wall-clock: on a loaded machine compare CPU seconds too (column cpu).
"""
import argparse, csv, json, os, struct, subprocess, sys, time

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(here)
STAGES = ['surface', 'field', 'layers', 'core', 'quality', 'write', 'total']
REPAIRS = 'earlier attempts (surface repair)'  # in the total: the attempts before the one the stages are of


def run_measured(cmd, as_limit=0):
    """Runs cmd; returns (returncode, stdout, stderr, wall s, cpu s, peak RSS bytes of the process tree)."""
    if as_limit:
        cmd = ['prlimit', f'--as={int(as_limit)}', '--'] + cmd
    import tempfile
    with tempfile.TemporaryFile('w+') as fo, tempfile.TemporaryFile('w+') as fe:
        t0 = time.time()
        p = subprocess.Popen(cmd, stdout=fo, stderr=fe, text=True)
        _, status, ru = os.wait4(p.pid, 0)  # rusage of the child and its reaped children (TetGen's fork)
        p.returncode = rc = os.waitstatus_to_exitcode(status)
        wall = time.time() - t0
        fo.seek(0); fe.seek(0)
        out, err = fo.read(), fe.read()
    cpu = ru.ru_utime + ru.ru_stime
    rss = ru.ru_maxrss * 1024
    return rc, out, err, wall, cpu, rss


def stl_diagonal(path):
    """Bounding-box diagonal of a binary STL (numpy, no welding)."""
    import numpy as np
    with open(path, 'rb') as f:
        f.seek(80)
        n = struct.unpack('<I', f.read(4))[0]
    rec = np.memmap(path, dtype=np.dtype([('n', '<f4', 3), ('v', '<f4', (3, 3)), ('a', '<u2')]), mode='r',
                    offset=84, shape=(n,))
    P = rec['v'].reshape(-1, 3)
    return float(np.linalg.norm(P.max(0).astype(float) - P.min(0)))


def make_input(shared, model, level, out):
    """homer_L<level>.stl in out (Loop subdivision), from the previous level when it exists (cheaper)."""
    base = os.path.splitext(model)[0]
    surf = os.path.join(out, f'{base}_L{level}.stl')
    if os.path.exists(surf):
        return surf
    src, lv = os.path.join(shared, model), level
    for k in range(level - 1, 0, -1):
        prev = os.path.join(out, f'{base}_L{k}.stl')
        if os.path.exists(prev):
            src, lv = prev, level - k
            break
    print(f'generating {surf} from {src} ({lv} Loop levels)', file=sys.stderr, flush=True)
    p = subprocess.run(['/usr/bin/python3', os.path.join(shared, 'tools', 'subdivide.py'), src, surf, '--levels',
                        str(lv), '--scheme', 'loop'], capture_output=True, text=True)
    if p.returncode:
        sys.exit(p.stderr)
    return surf


def mesh_row(a, surf, threads, tag):
    out = os.path.join(a.out, os.path.splitext(os.path.basename(surf))[0] + f'_{tag}.vtu')
    ms = a.max_size if a.max_size > 0 else a.max_size_frac * stl_diagonal(surf)
    cmd = [a.eikomesh, 'mesh', surf, '-o', out, '--json', '-q', '--layers', str(a.layers), '--max-size', f'{ms:.6g}']
    if not a.self_intersections:
        cmd.append('--no-self-intersections')
    if threads:
        cmd += ['--threads', str(threads)]
    cmd += a.extra.split()
    print('running', ' '.join(cmd), file=sys.stderr, flush=True)
    rc, so, se, wall, cpu, tree_rss = run_measured(cmd, a.as_limit)
    with open(out[:-4] + '.log', 'w') as f:  # the whole log of a run that can take an hour
        f.write(se)
    r = {'input': os.path.basename(surf), 'tag': tag, 'threads': threads, 'wall': wall, 'cpu': cpu,
         'tree_peak_rss_mib': tree_rss / 2**20, 'max_size': ms}
    if rc:
        lines = [l for l in se.strip().splitlines() if l.strip()]
        r.update({'status': f'exit {rc}', 'error': lines[-1] if lines else ''})
        print(f'{surf}: eikomesh exit {rc}: {se.strip()[-800:]}', file=sys.stderr)
        return r
    mesh_json_row(json.loads(so), r)
    # A repair (the pipeline run again on a mended surface) shows in the timings as 'earlier attempts';
    # its reason is only in the warnings, kept with the row.
    r['warnings'] = [l for l in se.splitlines() if 'warning:' in l]
    for l in r['warnings']:
        print(f'{os.path.basename(surf)}: {l}', file=sys.stderr)
    r['out_mib'] = os.path.getsize(out) / 2**20 if os.path.exists(out) else 0
    if not a.keep:
        try:
            os.remove(out)
        except OSError:
            pass
    return r


def mesh_json_row(j, r):
    """Fills the row r from the `eikomesh mesh --json` output j."""
    r.update({'status': 'ok', 'peak_rss_mib': j['peak_rss_bytes'] / 2**20, 'triangles': j['surface']['triangles'],
              'cells': j['cells']['total'], 'prisms': j['cells']['prism'], 'tets': j['cells']['tet'],
              'points': j['points'], 'active_voxels': j['field']['active_voxels'],
              'field_mib': j['field']['memory_bytes'] / 2**20, 'voxel': j['field']['voxel']})
    r['field_B_per_voxel'] = j['field']['memory_bytes'] / max(1, j['field']['active_voxels'])
    r['field_B_per_tri'] = j['field']['memory_bytes'] / max(1, r['triangles'])
    r.update({f't_{k}': v for k, v in j['timings'].items()})
    return r


def merged_rows(paths):
    """Whole-pipeline rows of earlier runs: a scale.json (its 'scale' rows), or one `eikomesh mesh --json`
    output (a run made outside this driver, e.g. under a memory tracer), to which the run's process-tree
    figures measured outside may be added as keys 'cpu', 'wall' and 'tree_peak_rss_mib'."""
    rows = []
    for p in paths:
        with open(p) as f:
            j = json.load(f)
        if 'scale' in j:
            rows += [r for r in j['scale'] if r.get('status') == 'ok']
            continue
        r = {'input': os.path.basename(j['surface']['file']), 'tag': 'merged', 'threads': 0,
             'wall': j.get('wall', j['timings']['total']), 'cpu': j.get('cpu')}
        mesh_json_row(j, r)
        r['tree_peak_rss_mib'] = j.get('tree_peak_rss_mib', r['peak_rss_mib'])
        rows.append(r)
    return rows


def read_row(a, surf):
    rc, so, se, wall, cpu, rss = run_measured([a.read_bench, surf] + ([] if a.self_intersections else
                                                                     ['--no-self-intersections']), a.as_limit)
    if rc:
        return {'input': os.path.basename(surf), 'error': se.strip()[-300:] or so[-300:]}
    j = json.loads(so)
    r = {'input': os.path.basename(surf), 'faces': j['faces'], 'file_mib': j['file_bytes'] / 2**20,
         'raw_surface_mib': j['raw_surface_bytes'] / 2**20, 'surface_mib': j['surface_bytes'] / 2**20}
    for k, v in j['phases'].items():
        r[f'{k}_s'] = v['seconds']
        r[f'{k}_rss_after_mib'] = (v['rss_after'] - j['rss_start']) / 2**20
        r[f'{k}_peak_mib'] = (v['peak'] - j['rss_start']) / 2**20
    return r


def stages_row(a, surf, threads, tag):
    """benchmarks/scale_stages: surface -> field -> layers (-> core with --stages-core) with CPU seconds and
    the own peak RSS per stage; CPU is what scales on a loaded machine, where wall time is mostly waiting."""
    cmd = [a.stages_bench, surf, '--layers', str(a.layers)] + ([] if a.self_intersections else
                                                               ['--no-self-intersections'])
    if threads:
        cmd += ['--threads', str(threads)]
    if a.stages_core:
        cmd += ['--core', f'{a.max_size if a.max_size > 0 else a.max_size_frac * stl_diagonal(surf):.6g}']
    print('running', ' '.join(cmd), file=sys.stderr, flush=True)
    rc, so, se, wall, cpu, rss = run_measured(cmd, a.as_limit)
    r = {'input': os.path.basename(surf), 'tag': tag, 'threads': threads, 'wall': wall, 'cpu': cpu,
         'tree_peak_rss_mib': rss / 2**20}
    try:
        j = json.loads(so)
    except ValueError:
        r.update({'status': f'exit {rc}', 'error': (se.strip().splitlines() or [''])[-1]})
        return r
    r['status'] = 'ok' if rc == 0 else f"exit {rc}: {j.get('error', '')}"
    r['triangles'] = j.get('triangles')
    for k, v in j.get('stages', {}).items():
        r[f't_{k}'] = v['seconds']
        r[f'cpu_{k}'] = v['cpu'] + v.get('child_cpu', 0)
        r[f'peak_{k}_mib'] = max(v['peak'], v.get('child_peak', 0)) / 2**20
    f = j.get('field', {})
    if f:
        r.update({'active_voxels': f['active_voxels'], 'field_mib': f['memory_bytes'] / 2**20, 'voxel': f['voxel'],
                  'field_B_per_voxel': f['memory_bytes'] / max(1, f['active_voxels']),
                  'field_B_per_tri': f['memory_bytes'] / max(1, j['triangles'])})
    r['layer_cells'] = j.get('layer_cells')
    r['tets'] = j.get('tets')
    return r


def stages_table(rs):
    st = ['surface', 'field', 'layers', 'core']
    print('| input | threads | triangles | ' + ' | '.join(f'{s} wall / cpu s' for s in st) + ' | ' +
          ' | '.join(f'{s} peak MiB' for s in st) + ' | field MiB | B/voxel | B/tri | prisms | tets |')
    print('|---|' + '---:|' * (2 + 2 * len(st) + 5))
    for r in rs:
        if r.get('status') != 'ok':
            print(f"| {r['input']} | {r['threads']} | {r.get('triangles')} | {r['status']} {r.get('error', '')} "
                  f"(peak {r['tree_peak_rss_mib']:.0f} MiB, {r['wall']:.0f} s) |")
            continue
        cell = lambda s: (f"{r['t_' + s]:.1f} / {r['cpu_' + s]:.1f}" if 't_' + s in r else '-')
        peak = lambda s: (f"{r['peak_' + s + '_mib']:.0f}" if 'peak_' + s + '_mib' in r else '-')
        print(f"| {r['input']} | {r['threads'] or 'all'} | {r['triangles']:,} | " + ' | '.join(cell(s) for s in st) +
              ' | ' + ' | '.join(peak(s) for s in st) + f" | {r['field_mib']:.1f} | {r['field_B_per_voxel']:.1f} | "
              f"{r['field_B_per_tri']:.1f} | {r['layer_cells'] or 0:,} | {r['tets'] or 0:,} |")


def plot_stages(a, stage_rows):
    """scale_stages.png/.svg: CPU seconds and own peak RSS per stage against triangles (log-log)."""
    base = os.path.splitext(a.model)[0]
    ok = [r for r in stage_rows if r.get('triangles') and r['input'].startswith(base) and 'cpu_surface' in r]
    if len(ok) < 2:
        return
    try:
        import matplotlib
        matplotlib.use('Agg')
        import matplotlib.pyplot as plt
    except ImportError:
        return
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    for s in ('surface', 'field', 'layers', 'core'):
        pts = [(r['triangles'], r['cpu_' + s], r['peak_' + s + '_mib']) for r in ok if 'cpu_' + s in r]
        if len(pts) < 1:
            continue
        x = [p[0] for p in pts]
        ax[0].loglog(x, [max(p[1], 1e-3) for p in pts], 'o-', label=s)
        ax[1].loglog(x, [p[2] for p in pts], 'o-', label=s)
    x = [r['triangles'] for r in ok]
    for k in range(2):
        y0 = ok[0]['cpu_layers'] if k == 0 else ok[0]['peak_layers_mib']
        ax[k].loglog(x, [y0 * t / x[0] for t in x], ':', color='gray', label='slope 1')
        ax[k].set_xlabel('surface triangles')
        ax[k].legend(fontsize=7)
    ax[0].set_ylabel('CPU s (all threads, + TetGen child)'); ax[0].set_title('CPU time per stage')
    ax[1].set_ylabel('MiB'); ax[1].set_title('peak RSS per stage')
    fig.tight_layout()
    for ext in ('png', 'svg'):
        fig.savefig(os.path.join(a.out, f'scale_stages.{ext}'))


def slopes(rows, keys):
    import numpy as np
    ok = [r for r in rows if r.get('status') == 'ok']
    if len(ok) < 2:
        return {}
    x = np.log([r['triangles'] for r in ok])
    res = {}
    for k in keys:
        y = [r.get(k) for r in ok]
        if all(v is not None and v > 0 for v in y):
            res[k] = float(np.polyfit(x, np.log(y), 1)[0])
    return res


def print_slopes(title, sl):
    """Prints log-log slopes (from slopes()), flagging the superlinear ones."""
    if not sl:
        return
    print(title)
    for k, v in sl.items():
        print(f'  {k}: {v:.2f}' + ('   <-- superlinear' if v > 1.1 else ''))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('--eikomesh', default=os.path.join(root, 'build', 'eikomesh'))
    ap.add_argument('--read-bench', default='', help='path of the scale_read benchmark binary (optional)')
    ap.add_argument('--stages-bench', default='', help='path of the scale_stages benchmark binary (optional)')
    ap.add_argument('--stages-core', action='store_true', help='scale_stages also runs the TetGen core')
    ap.add_argument('--stages-levels', default='', help='levels for scale_stages (default: --levels)')
    ap.add_argument('--no-mesh', action='store_true', help='skip the full `eikomesh mesh` runs')
    ap.add_argument('--shared', default=os.path.join(root, '..', 'shared', 'data'))
    ap.add_argument('--model', default='homer.off')
    ap.add_argument('--levels', default='2,3,4')
    ap.add_argument('--input', action='append', default=[], help='extra surface(s), e.g. bunny00_L2.stl')
    ap.add_argument('--out', default='/tmp/scale')
    ap.add_argument('--layers', type=int, default=3)
    ap.add_argument('--threads', type=int, default=0)
    ap.add_argument('--threads-sweep', default='', help='e.g. 1,2: rerun --sweep-level with each')
    ap.add_argument('--sweep-level', type=int, default=3)
    ap.add_argument('--max-size', type=float, default=0, help='core --max-size (default: frac x diagonal)')
    ap.add_argument('--max-size-frac', type=float, default=0.05)
    ap.add_argument('--as-limit', type=float, default=0, help='address-space cap in bytes (prlimit --as)')
    ap.add_argument('--self-intersections', action='store_true', help='keep the self-intersection check')
    ap.add_argument('--keep', action='store_true', help='keep the output meshes')
    ap.add_argument('--extra', default='', help='extra options for eikomesh mesh')
    ap.add_argument('--merge', action='append', default=[],
                    help='earlier results in the tables, slopes and figure: a scale.json or an eikomesh --json output')
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    if not os.path.exists(os.path.join(a.shared, a.model)):
        sys.exit(f'scale.py: {a.model} not found in {a.shared} (the public sample set lives in ../shared/data)')
    levels = [int(x) for x in a.levels.split(',') if x]
    surfs = [make_input(a.shared, a.model, lv, a.out) for lv in levels]
    rows, extra_rows, sweep, reads, stage_rows, stage_sweep = [], [], [], [], [], []
    if not a.no_mesh:
        for s in surfs:
            rows.append(mesh_row(a, s, a.threads, 'scale'))
        for s in a.input:
            extra_rows.append(mesh_row(a, s, a.threads, 'extra'))
    if a.stages_bench:
        slv = [int(x) for x in (a.stages_levels or a.levels).split(',') if x]
        for s in [make_input(a.shared, a.model, lv, a.out) for lv in slv] + a.input:
            stage_rows.append(stages_row(a, s, a.threads, 'stages'))
    if a.threads_sweep:
        s = make_input(a.shared, a.model, a.sweep_level, a.out)
        for t in [int(x) for x in a.threads_sweep.split(',')]:
            if not a.no_mesh:
                sweep.append(mesh_row(a, s, t, f't{t}'))
            if a.stages_bench:
                stage_sweep.append(stages_row(a, s, t, f'stages_t{t}'))
    if a.read_bench:
        for s in surfs + a.input:
            reads.append(read_row(a, s))

    if a.merge:
        # Earlier rows for inputs not run now, in triangle order (the slopes and the figure need them sorted).
        ran = {r['input'] for r in rows}
        rows = sorted([r for r in merged_rows(a.merge) if r['input'] not in ran] + rows,
                      key=lambda r: r.get('triangles') or 0)
    allrows = rows + extra_rows + sweep + stage_rows + stage_sweep
    keys = sorted({k for r in allrows for k in r})
    with open(os.path.join(a.out, 'scale.csv'), 'w', newline='') as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(allrows)
    with open(os.path.join(a.out, 'scale.json'), 'w') as f:
        json.dump({'scale': rows, 'extra': extra_rows, 'threads': sweep, 'read': reads, 'stages': stage_rows,
                   'stages_threads': stage_sweep}, f, indent=1)

    def table(rs):
        print('| input | triangles | cells | peak RSS MiB (CLI / +TetGen child) | peak B/cell | field MiB | B/voxel | '
              'B/tri | ' + ' | '.join(f'{s} s' for s in STAGES) + ' | of which repairs s | cpu s |')
        print('|---|' + '---:|' * (9 + len(STAGES)))
        for r in rs:
            if r.get('status') != 'ok':
                print(f"| {r['input']} | {r['status']}: {r.get('error', '')} (after {r['wall']:.0f} s, "
                      f"peak {r['tree_peak_rss_mib']:.0f} MiB) |")
                continue
            cpu = f"{r['cpu']:.1f}" if r.get('cpu') else '-'
            print(f"| {r['input']} | {r['triangles']:,} | {r['cells']:,} | {r['peak_rss_mib']:.0f} / "
                  f"{r['tree_peak_rss_mib']:.0f} | {r['tree_peak_rss_mib'] * 2**20 / max(1, r['cells']):.0f} | "
                  f"{r['field_mib']:.0f} | {r['field_B_per_voxel']:.1f} | "
                  f"{r['field_B_per_tri']:.0f} | " + ' | '.join(f"{r.get('t_' + s, 0):.2f}" for s in STAGES) +
                  f" | {r.get('t_' + REPAIRS, 0):.2f} | {cpu} |")

    if rows or extra_rows:
        table(rows + extra_rows)
    sl = slopes(rows, [f't_{s}' for s in STAGES] + ['cpu', 'peak_rss_mib', 'tree_peak_rss_mib', 'field_mib',
                                                      'active_voxels', 'cells'])
    print_slopes('\nlog-log slope against triangles (<= 1.1 is linear enough):', sl)
    if sweep:
        print('\nthread sweep:')
        table(sweep)
        base = sweep[0]
        if base.get('status') == 'ok':
            for r in sweep[1:]:
                if r.get('status') == 'ok':
                    print(f"  speed-up {base['threads']} -> {r['threads']} threads: " + ', '.join(
                        f"{s} {base['t_' + s] / r['t_' + s]:.2f}x" for s in STAGES if r.get('t_' + s)))
    if stage_rows:
        print('\nstages (scale_stages: wall / CPU seconds of all threads and TetGen child, own peak RSS):')
        stages_table(stage_rows)
        hom = [r for r in stage_rows if r.get('status') == 'ok' and r['input'].startswith(os.path.splitext(a.model)[0])]
        ssl = slopes(hom, [f'{m}_{s}' for s in ('surface', 'field', 'layers', 'core') for m in ('cpu', 't')] +
                     [f'peak_{s}_mib' for s in ('surface', 'field', 'layers', 'core')] + ['active_voxels', 'field_mib'])
        print_slopes('log-log slope against triangles (scale_stages, one model family):', ssl)
    if stage_sweep:
        print('\nthread sweep (scale_stages):')
        stages_table(stage_sweep)
        b = stage_sweep[0]
        for r in stage_sweep[1:]:
            if b.get('status') == 'ok' and r.get('status') == 'ok':
                print(f"  wall speed-up {b['threads']} -> {r['threads']} threads: " + ', '.join(
                    f"{s} {b['t_' + s] / r['t_' + s]:.2f}x" for s in ('surface', 'field', 'layers', 'core')
                    if r.get('t_' + s)))
    if reads:
        print('\nsurface stage phases (scale_read; MiB above the starting RSS):')
        print('| input | faces | file MiB | raw Surface MiB | read: peak / after | weld: peak / after | '
              'welded Surface MiB | read s | weld s | check s | self-int. check s |')
        print('|---|' + '---:|' * 10)
        for r in reads:
            if 'error' in r:
                print(f"| {r['input']} | error: {r['error']} |")
                continue
            print(f"| {r['input']} | {r['faces']:,} | {r['file_mib']:.0f} | {r['raw_surface_mib']:.0f} | "
                  f"{r['read_peak_mib']:.0f} / {r['read_rss_after_mib']:.0f} | {r['weld_peak_mib']:.0f} / "
                  f"{r['weld_rss_after_mib']:.0f} | {r['surface_mib']:.0f} | {r['read_s']:.2f} | {r['weld_s']:.2f} | "
                  f"{r['check_s']:.2f} | {r.get('check_self_intersections_s', float('nan')):.2f} |")

    plot_stages(a, stage_rows)
    ok = [r for r in rows if r.get('status') == 'ok']
    if len(ok) >= 2:
        try:
            import matplotlib
            matplotlib.use('Agg')
            import matplotlib.pyplot as plt
        except ImportError:
            print('matplotlib missing: no figure', file=sys.stderr)
            return
        fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
        tri = [r['triangles'] for r in ok]
        for s in STAGES:
            ax[0].loglog(tri, [max(r.get('t_' + s, 0), 1e-3) for r in ok], 'o-', label=f"{s} ({sl.get('t_' + s, 0):.2f})")
        if all(r.get('cpu') for r in ok):
            ax[0].loglog(tri, [r['cpu'] for r in ok], 'k--', label=f"cpu total ({sl.get('cpu', 0):.2f})")
        ax[0].loglog(tri, [ok[0]['t_total'] * t / tri[0] for t in tri], ':', color='gray', label='slope 1')
        ax[0].set_xlabel('surface triangles'); ax[0].set_ylabel('wall time (s)')
        ax[0].set_title('time per stage (log-log slope)'); ax[0].legend(fontsize=7)
        ax[1].loglog(tri, [r['tree_peak_rss_mib'] for r in ok], 'o-', label='peak RSS incl. TetGen child')
        ax[1].loglog(tri, [r['peak_rss_mib'] for r in ok], 'o-', label='peak RSS, CLI process')
        ax[1].loglog(tri, [r['field_mib'] for r in ok], 's-', label='distance field')
        ax[1].loglog(tri, [ok[0]['tree_peak_rss_mib'] * t / tri[0] for t in tri], ':', color='gray', label='slope 1')
        ax[1].set_xlabel('surface triangles'); ax[1].set_ylabel('MiB'); ax[1].set_title('memory')
        ax[1].legend(fontsize=7)
        fig.tight_layout()
        for ext in ('png', 'svg'):
            fig.savefig(os.path.join(a.out, f'scale.{ext}'))
        print(f"\nfigures: {os.path.join(a.out, 'scale.png')} (.svg)", file=sys.stderr)


if __name__ == '__main__':
    main()
