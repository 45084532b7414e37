// The animated scene (`actorkit scene play --out`): the glb passes the Khronos validator with no
// errors or warnings, loads in three.js with one skeleton per actor and the box props, and each
// actor's chest follows the time–position report of the same scene.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import validator from 'gltf-validator';
import { AnimationMixer, Vector3 } from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';

const root = resolve(dirname(fileURLToPath(import.meta.url)), '../..');
const bin = join(root, 'target/release/actorkit');
const scene = join(root, 'examples/reconstruction.json');
const out = mkdtempSync(join(tmpdir(), 'actorkit-scene-'));

test('the example scene plays as one valid glb that follows its report', async () => {
  const glbPath = join(out, 'scene.glb');
  const csvPath = join(out, 'scene.csv');
  execFileSync(bin, ['scene', 'play', scene, '--out', glbPath, '--report', csvPath, '--report-step', '0.5']);
  const bytes = readFileSync(glbPath);
  const v = await validator.validateBytes(new Uint8Array(bytes));
  const issues = v.issues.messages.filter((x) => x.severity <= 1).map((x) => `${x.code} ${x.pointer ?? ''}: ${x.message}`);
  assert.equal(v.issues.numErrors, 0, issues.join('\n'));
  assert.equal(v.issues.numWarnings, 0, issues.join('\n'));

  const ab = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
  const gltf = await new Promise((ok, fail) => new GLTFLoader().parse(ab, '', ok, fail));
  assert.deepEqual(gltf.animations.map((a) => a.name), ['scene']);
  for (const prop of ['car', 'wall', 'bin']) assert.ok(gltf.scene.getObjectByName(prop), prop);
  const chest = { A: gltf.scene.getObjectByName('A_chest'), B: gltf.scene.getObjectByName('B_chest') };
  assert.ok(chest.A && chest.B && chest.A !== chest.B);

  // Report rows: t,actor,x,y,z,heading_deg,speed_mps,action
  const rows = readFileSync(csvPath, 'utf8').trim().split('\n').slice(1).map((l) => l.split(','));
  const mixer = new AnimationMixer(gltf.scene);
  mixer.clipAction(gltf.animations[0]).play();
  let checked = 0;
  for (const [t, actor, x, , z] of rows) {
    if (Number(t) > gltf.animations[0].duration) continue;
    mixer.setTime(Number(t));
    gltf.scene.updateMatrixWorld(true);
    const p = chest[actor].getWorldPosition(new Vector3());
    const off = Math.hypot(p.x - Number(x), p.z - Number(z));
    assert.ok(off < 0.12, `${actor} at ${t} s: chest (${p.x.toFixed(2)}, ${p.z.toFixed(2)}) vs (${x}, ${z})`);
    checked++;
  }
  assert.ok(checked > 30, `${checked} rows checked`);
});
