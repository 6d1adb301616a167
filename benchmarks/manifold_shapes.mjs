// Random CSG solids from the Manifold library (npm manifold-3d), for benchmarks/cad_sweep.py --manifold:
// the raw boolean output a CAD or 3D-printing tool exports, unremeshed: long slivers where faces cut,
// n-gon cylinders (8 to 96 sides), thin slabs and slots, near-coplanar steps (a box face 1e-4..1e-2 off
// another), the whole solid turned at random. Biggest connected piece only, written as OBJ (shared points).
//
// With `neighbour` also a second body a thin gap (1e-3..3e-2) past the first's x = 1 end, both kept: two
// shells (its own random stream: the first body is the same as without).
//
// usage: node benchmarks/manifold_shapes.mjs SEED OUT.obj MODULES_DIR [neighbour]   (MODULES_DIR/node_modules/manifold-3d)
import fs from 'fs';
import path from 'path';
import { pathToFileURL } from 'url';

const [seed, out, modules, neighbour] = [parseInt(process.argv[2]), process.argv[3], process.argv[4] || '.',
                                         process.argv[5] === 'neighbour'];
const Module = (await import(pathToFileURL(path.join(modules, 'node_modules', 'manifold-3d', 'manifold.js')))).default;
let state = (seed * 2654435761) % 4294967296 || 1; // xorshift32: the same solid for a seed on any machine
const rnd = () => { state ^= state << 13; state >>>= 0; state ^= state >>> 17; state ^= state << 5; state >>>= 0; return state / 4294967296; };
const U = (a, b) => a + (b - a) * rnd();
const pick = a => a[Math.floor(rnd() * a.length)];
const wasm = await Module();
wasm.setup();
const { Manifold } = wasm;
const segs = pick([8, 12, 24, 48, 96]);
const turned = m => m.rotate([rnd() < 0.5 ? U(0, 90) : 0, rnd() < 0.5 ? U(0, 90) : 0, U(0, 90)])
                     .translate([U(-0.8, 0.8), U(-0.4, 0.4), U(-0.3, 0.3)]);
function primitive() {
  const k = pick(['cube', 'cube', 'cylinder', 'cone', 'sphere', 'slab', 'step']);
  if (k === 'step') { // a box whose top is a hair above or below the base's top face (z = 0.5)
    const h = U(0.2, 0.6), eps = Math.pow(10, U(-4, -2)) * (rnd() < 0.5 ? 1 : -1);
    return [k, Manifold.cube([U(0.3, 1), U(0.3, 1), h], true).translate([U(-0.6, 0.6), U(-0.3, 0.3), 0.5 + eps - h / 2])];
  }
  if (k === 'cube') return [k, turned(Manifold.cube([U(0.3, 1.2), U(0.3, 1.2), U(0.3, 1.2)], true))];
  if (k === 'slab') return [k, turned(Manifold.cube([U(0.8, 1.6), U(0.02, 0.08), U(0.5, 1.0)], true))];
  if (k === 'cylinder') return [k, turned(Manifold.cylinder(U(0.6, 2), U(0.08, 0.4), -1, segs, true))];
  if (k === 'cone') return [k, turned(Manifold.cylinder(U(0.6, 2), U(0.2, 0.5), U(0, 0.2), segs, true))];
  return [k, turned(Manifold.sphere(U(0.2, 0.6), segs))];
}
let cur = rnd() < 0.6 ? Manifold.cube([2, 1.2, 1], true) : Manifold.cylinder(2, 0.6, -1, segs, true).rotate([0, 90, 0]);
const ops = [];
for (let i = 0, n = 2 + Math.floor(rnd() * 3); i < n; ++i) {
  const [kind, p] = primitive();
  const op = pick(['add', 'subtract', 'subtract']);
  const next = cur[op](p);
  if (next.isEmpty() || next.volume() < 0.05) continue; // cut away: draw the next
  cur = next;
  ops.push(op + ' ' + kind);
}
const turn = [U(0, 360), U(0, 360), U(0, 360)];
let big = null;
for (const c of cur.decompose()) if (!big || c.volume() > big.volume()) big = c;
if (neighbour) {
  state = (seed * 2246822519 + 1) % 4294967296 || 1;
  const gap = Math.pow(10, U(-3, -1.5)), w = U(0.2, 0.8);
  big = big.add(Manifold.cube([w, U(0.3, 1), U(0.3, 0.9)], true).translate([1 + gap + w / 2, U(-0.3, 0.3), U(-0.2, 0.2)]));
  ops.push(`neighbour ${gap.toPrecision(2)} away`);
}
const mesh = big.rotate(turn).getMesh();
const lines = [`# manifold-3d seed ${seed}: ${segs}-gon, ${ops.join(', ')}`];
for (let i = 0; i < mesh.numVert; ++i) lines.push('v ' + mesh.position(i).join(' '));
for (let t = 0; t < mesh.numTri; ++t) lines.push('f ' + Array.from(mesh.verts(t), v => v + 1).join(' '));
fs.writeFileSync(out + '.tmp', lines.join('\n') + '\n');
fs.renameSync(out + '.tmp', out);
console.log(`${segs}-gon, ${ops.join(', ')}`);
