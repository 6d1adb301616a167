// Random CSG solids from the Manifold library (npm manifold-3d), for benchmarks/cad_sweep.py --manifold:
// the raw boolean output a CAD or 3D-printing tool exports, unremeshed: long slivers where faces cut,
// n-gon cylinders (8 to 96 sides), thin slabs and slots, near-coplanar steps (a box face 1e-4..1e-2 off
// another), the whole solid turned at random. Biggest connected piece only, written as OBJ (shared points).
//
// With `neighbour` also a second body a thin gap (1e-3..3e-2) past the first's x = 1 end, both kept: two
// shells (its own random stream: the first body is the same as without).
//
// With `lattice` instead a triply periodic sheet (gyroid, Schwarz P or D: genus 5-40) or metaballs, by
// Manifold's marching tetrahedra (Manifold.levelSet), cut by a ball or a box: slivers where the cut meets
// the sheet, thin walls and passages everywhere.
//
// usage: node benchmarks/manifold_shapes.mjs SEED OUT.obj MODULES_DIR [neighbour|lattice]   (MODULES_DIR/node_modules/manifold-3d)
import fs from 'fs';
import path from 'path';
import { pathToFileURL } from 'url';

const [seed, out, modules, neighbour, lattice] = [parseInt(process.argv[2]), process.argv[3], process.argv[4] || '.',
                                                  process.argv[5] === 'neighbour', process.argv[5] === 'lattice'];
const Module = (await import(pathToFileURL(path.join(modules, 'node_modules', 'manifold-3d', 'manifold.js')))).default;
let state = (seed * 2654435761) % 4294967296 || 1; // xorshift32: the same solid for a seed on any machine
const rnd = () => { state ^= state << 13; state >>>= 0; state ^= state >>> 17; state ^= state << 5; state >>>= 0; return state / 4294967296; };
const U = (a, b) => a + (b - a) * rnd();
const pick = a => a[Math.floor(rnd() * a.length)];
const wasm = await Module();
wasm.setup();
const { Manifold } = wasm;
if (lattice) {
  const kind = pick(['gyroid', 'schwarzP', 'schwarzD', 'metaballs']);
  const period = U(0.6, 1.2), k = 2 * Math.PI / period, wall = U(0.3, 0.9), h = U(0.04, 0.08);
  const tpms = {
    gyroid: (x, y, z) => Math.sin(x) * Math.cos(y) + Math.sin(y) * Math.cos(z) + Math.sin(z) * Math.cos(x),
    schwarzP: (x, y, z) => Math.cos(x) + Math.cos(y) + Math.cos(z),
    schwarzD: (x, y, z) => Math.sin(x) * Math.sin(y) * Math.sin(z) + Math.sin(x) * Math.cos(y) * Math.cos(z) +
                           Math.cos(x) * Math.sin(y) * Math.cos(z) + Math.cos(x) * Math.cos(y) * Math.sin(z)};
  const balls = Array.from({length: 3 + Math.floor(rnd() * 4)}, () => [U(-0.5, 0.5), U(-0.5, 0.5), U(-0.5, 0.5), U(0.2, 0.45)]);
  const sdf = kind === 'metaballs'
    ? p => balls.reduce((s, [a, b, c, r]) => s + r * r / ((p[0] - a) ** 2 + (p[1] - b) ** 2 + (p[2] - c) ** 2 + 1e-9), 0) - 1
    : p => wall - Math.abs(tpms[kind](k * p[0], k * p[1], k * p[2]));
  let m = Manifold.levelSet(sdf, {min: [-1.1, -1.1, -1.1], max: [1.1, 1.1, 1.1]}, h);
  const cut = kind === 'metaballs' ? '' : pick(['ball', 'box']);
  if (cut === 'ball') m = m.intersect(Manifold.sphere(U(0.6, 0.9), 64));
  if (cut === 'box') m = m.intersect(Manifold.cube([U(1, 1.8), U(1, 1.8), U(1, 1.8)], true).rotate([U(0, 90), U(0, 90), 0]));
  let big = null;
  for (const c of m.decompose()) if (!big || c.volume() > big.volume()) big = c;
  const mesh = big.getMesh();
  const what = `${kind} period ${period.toPrecision(2)} wall ${wall.toPrecision(2)} h ${h.toPrecision(2)}${cut ? ' cut by a ' + cut : ''}, genus ${big.genus()}`;
  const lines = [`# manifold-3d seed ${seed} lattice: ${what}`];
  for (let i = 0; i < mesh.numVert; ++i) lines.push('v ' + mesh.position(i).join(' '));
  for (let t = 0; t < mesh.numTri; ++t) lines.push('f ' + Array.from(mesh.verts(t), v => v + 1).join(' '));
  fs.writeFileSync(out + '.tmp', lines.join('\n') + '\n');
  fs.renameSync(out + '.tmp', out);
  console.log(what);
  process.exit(0);
}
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
