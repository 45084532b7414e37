// Compressed glTF in: files gltfpack (meshoptimizer's packer) writes with EXT_meshopt_compression,
// with and without KHR_mesh_quantization, rig as the same file uncompressed does.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import { join, resolve, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = resolve(dirname(fileURLToPath(import.meta.url)), '../..');
const bin = join(root, 'target/release/actorkit');
const assets = resolve(root, '../shared/assets');
const out = mkdtempSync(join(tmpdir(), 'actorkit-packed-'));
const gltfpack = createRequire(import.meta.url).resolve('gltfpack/cli.js');

// -kn -km keep named nodes and materials: the rig's part names and colours come from them.
const pack = (file, name, flags) => {
  const to = join(out, `${name}.glb`);
  execFileSync(process.execPath, [gltfpack, '-i', file, '-o', to, '-kn', '-km', ...flags], { stdio: 'pipe' });
  return to;
};
const rig = (file) => JSON.parse(execFileSync(bin, ['rig', file, '--json'], { encoding: 'utf8' }));
const apart = (a, b) => Math.hypot(...a.position.map((v, k) => v - b.position[k]));
const worst = (a, b) => Math.max(...a.joints.map((j, k) => apart(j, b.joints[k])));

function asset(t, model) {
  const file = join(assets, model);
  if (existsSync(file)) return file;
  if (process.env.CI === 'true') assert.fail(`asset ${file} is missing under CI`);
  t.skip(`asset ${file} is missing; see shared/assets/README.md`);
  return null;
}

// Meshopt compression is lossless: the same rig (gltfpack may order the vertices otherwise when
// it compresses, so sums differ in the last digit).
for (const model of ['gltf/RobotExpressive.glb', 'corpus/kenney_cubepet_dog.glb', 'corpus/kenney_graveyard_skeleton.glb']) {
  test(`${model} packed with meshopt compression rigs as it does unpacked`, (t) => {
    const file = asset(t, model);
    if (!file) return;
    const name = model.split('/').pop();
    const plain = rig(pack(file, `${name}-plain`, ['-noq']));
    const meshopt = rig(pack(file, `${name}-meshopt`, ['-noq', '-c']));
    assert.ok(plain.joints.length >= 12, `${plain.joints.length} joints`);
    assert.deepEqual(meshopt.joints.map((j) => j.name), plain.joints.map((j) => j.name));
    assert.ok(worst(meshopt, plain) <= 1e-4 * plain.height, `a joint moved ${worst(meshopt, plain)}`);
    assert.equal(meshopt.body_plan, plain.body_plan);
  });
}

// Quantized positions (14-bit, gltfpack's default) move joints by well under a millimetre per
// metre of height; unnamed meshes come out under other names, so joints are matched in order.
// (The graveyard skeleton is left out: quantizing, gltfpack also merges its head's meshes.)
for (const model of ['gltf/RobotExpressive.glb', 'corpus/kenney_cubepet_dog.glb']) {
  test(`${model} packed quantized and compressed rigs as it does unpacked`, (t) => {
    const file = asset(t, model);
    if (!file) return;
    const name = model.split('/').pop();
    const plain = rig(pack(file, `${name}-plain`, ['-noq']));
    const quantized = rig(pack(file, `${name}-quantized`, ['-c']));
    assert.equal(quantized.joints.length, plain.joints.length);
    assert.equal(quantized.body_plan, plain.body_plan);
    assert.ok(worst(quantized, plain) < 0.002 * plain.height, `a joint moved ${worst(quantized, plain)}`);
  });
}
