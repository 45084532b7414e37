// Animated exports: the glb passes the Khronos validator with no errors or warnings and plays in
// three.js AnimationMixer; the BVH reads in three.js BVHLoader with the rig's joint names.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import validator from 'gltf-validator';
import { AnimationMixer, LoopOnce, Vector3 } from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { BVHLoader } from 'three/examples/jsm/loaders/BVHLoader.js';

const root = resolve(dirname(fileURLToPath(import.meta.url)), '../..');
const bin = join(root, 'target/release/actorkit');
const mannequin = join(root, 'examples/mannequin.3ds');
const robot = resolve(root, '../shared/assets/gltf/RobotExpressive.glb');
const out = mkdtempSync(join(tmpdir(), 'actorkit-motion-'));

function animate(motion, file, model = mannequin) {
  const path = join(out, file);
  const report = JSON.parse(execFileSync(bin, ['animate', model, '--motion', motion, '--out', path, '--json', '--seconds', '4'], { encoding: 'utf8' }));
  return { bytes: readFileSync(path), report };
}

async function validate(bytes) {
  const v = await validator.validateBytes(new Uint8Array(bytes));
  const issues = v.issues.messages.filter((x) => x.severity <= 1).map((x) => `${x.code} ${x.pointer ?? ''}: ${x.message}`);
  assert.equal(v.issues.numErrors, 0, issues.join('\n'));
  assert.equal(v.issues.numWarnings, 0, issues.join('\n'));
}

for (const motion of ['walk', 'run', 'walk,run,walk', 'walk:60+run:40', 'jump']) {
  test(`animated glb of ${motion} is valid and plays in three.js`, async () => {
    const { bytes, report } = animate(motion, `${motion.replace(/[^a-z]/g, '_')}.glb`);
    await validate(bytes);
    const ab = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
    const gltf = await new Promise((ok, fail) => new GLTFLoader().parse(ab, '', ok, fail));
    assert.equal(gltf.animations.length, 1);
    const clip = gltf.animations[0];
    assert.ok(Math.abs(clip.duration - report.seconds) < 1e-3, `${clip.duration} vs ${report.seconds}`);
    const { mixer, skinned } = playOnce(gltf, clip);
    const bone = (n) => skinned.skeleton.bones.find((b) => b.name === n);
    const chest = bone('chest');
    const knee = bone('knee_l');
    gltf.scene.updateMatrixWorld(true);
    const p0 = chest.getWorldPosition(new Vector3());
    const seen = new Set();
    for (let t = 0; t <= clip.duration; t += 0.25) {
      mixer.setTime(t);
      gltf.scene.updateMatrixWorld(true);
      const k = knee.quaternion;
      assert.ok([k.x, k.y, k.z, k.w].every(Number.isFinite));
      seen.add(k.x.toFixed(3));
    }
    assert.ok(seen.size > 3, 'the knee moves');
    const p1 = chest.getWorldPosition(new Vector3());
    if (motion !== 'jump') assert.ok(p1.z - p0.z > 1.0, `the actor travels forward (+Z): ${p0.z} → ${p1.z}`);
  });
}

/** An asset from ../shared/assets is there; missing, it fails under CI and skips elsewhere. */
function present(file, t) {
  if (existsSync(file)) return true;
  if (process.env.CI === 'true') assert.fail(`asset ${file} is missing under CI`);
  t.skip(`asset ${file} is missing; see shared/assets/README.md`);
  return false;
}

/** A model's walk as a glb that passes the validator, with no limit violation and no foot
 * slipping a centimetre; returns the report and the glb as three.js reads it. */
async function cleanWalk(out, model) {
  const { bytes, report } = animate('walk', out, model);
  await validate(bytes);
  assert.equal(report.measurements.limit_violations, 0);
  assert.ok(report.measurements.slip_cm.max <= 1.0, `slip ${report.measurements.slip_cm.max} cm`);
  return { report, gltf: await loadGlb(bytes) };
}

/** Plays `clip` once on a loaded glb (held at its end) and finds its first skinned mesh. */
function playOnce(gltf, clip) {
  const mixer = new AnimationMixer(gltf.scene);
  const action = mixer.clipAction(clip);
  action.setLoop(LoopOnce, 1);
  action.clampWhenFinished = true;
  action.play();
  let skinned;
  gltf.scene.traverse((o) => { if (o.isSkinnedMesh && !skinned) skinned = o; });
  return { mixer, skinned };
}

/** A glb's bytes as three.js GLTFLoader reads them. */
function loadGlb(bytes) {
  const ab = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
  return new Promise((ok, fail) => new GLTFLoader().parse(ab, '', ok, fail));
}

test('BVH reads in three.js BVHLoader with the rig joint names', () => {
  const { bytes, report } = animate('walk', 'walk.bvh');
  const result = new BVHLoader().parse(bytes.toString('utf8'));
  const names = result.skeleton.bones.map((b) => b.name);
  for (const n of ['chest', 'hip_l', 'knee_l', 'ankle_l', 'shoulder_r', 'elbow_r', 'neck']) assert.ok(names.includes(n), n);
  assert.ok(Math.abs(result.clip.duration - report.seconds) < 0.05, `${result.clip.duration} vs ${report.seconds}`);
  // And our own checker measures the same walk it made.
  const check = JSON.parse(execFileSync(bin, ['check', join(out, 'walk.bvh'), '--rig', mannequin, '--json'], { encoding: 'utf8' }));
  assert.equal(check.measurements.limit_violations, 0);
  assert.ok(Math.abs(check.measurements.speed_mps - report.measurements.speed_mps) < 0.05);
});

test('RobotExpressive rigged from geometry walks: valid glb, three.js plays it, BVHLoader reads it', async (t) => {
  if (!present(robot, t)) return;
  const { report, gltf } = await cleanWalk('robot_walk.glb', robot);
  assert.equal(gltf.animations.length, 1);
  const { mixer, skinned } = playOnce(gltf, gltf.animations[0]);
  assert.ok(skinned, 'a skinned mesh');
  const top = skinned.skeleton.bones.find((b) => !b.parent?.isBone);
  mixer.setTime(0);
  gltf.scene.updateMatrixWorld(true);
  const root0 = top.getWorldPosition(new Vector3());
  mixer.setTime(gltf.animations[0].duration);
  gltf.scene.updateMatrixWorld(true);
  const root1 = top.getWorldPosition(new Vector3());
  assert.ok(root1.z - root0.z > 1.0, `the robot travels forward (+Z): ${root0.z} → ${root1.z}`);
  const bvh = animate('walk', 'robot_walk.bvh', robot).bytes.toString('utf8');
  const parsed = new BVHLoader().parse(bvh);
  assert.equal(parsed.skeleton.bones.length >= 12, true, `${parsed.skeleton.bones.length} bones`);
  assert.ok(Math.abs(parsed.clip.duration - report.seconds) < 0.05);
});

test('a character with whole-limb chunks walks with smooth knees: valid glb, two joints blend at the knee', async (t) => {
  const model = resolve(root, '../shared/assets/corpus/kenney_platformer_character.glb');
  if (!present(model, t)) return;
  const { report, gltf } = await cleanWalk('kenney_walk.glb', model);
  let blended = 0;
  let knee;
  gltf.scene.traverse((o) => {
    if (!o.isSkinnedMesh) return;
    knee ??= o.skeleton.bones.findIndex((b) => b.name === 'knee_l');
    const w = o.geometry.getAttribute('skinWeight');
    const j = o.geometry.getAttribute('skinIndex');
    for (let i = 0; i < w.count; i++) {
      if (w.getY(i) > 0.2 && (j.getX(i) === knee || j.getY(i) === knee)) blended++;
    }
  });
  assert.ok(knee >= 0, 'an inferred knee_l bone');
  assert.ok(blended > 0, 'vertices weighted on the knee and its neighbour');
});

/** A many-legged model's gait: a glb the validator passes that three.js plays, every foot of the
 * rig moving, and the body travelling forward (a stepping gait). */
const animals = [
  ['corpus/kenney_cubepet_dog.glb', ['walk', 'trot', 'gallop']],
  ['3ds/ant.3ds', ['walk', 'wave']],
  ['obj/spider.obj', ['walk', 'wave']],
];
for (const [rel, gaits] of animals) {
  for (const gait of gaits) {
    test(`${rel} ${gait}: valid glb that three.js plays, feet planted`, async (t) => {
      const model = resolve(root, '../shared/assets', rel);
      if (!present(model, t)) return;
      const { bytes, report } = animate(gait, `${rel.replace(/[^a-z]/g, '_')}_${gait}.glb`, model);
      await validate(bytes);
      const m = report.measurements;
      assert.equal(m.limit_violations, 0);
      assert.ok(m.max_slip_cm <= 1.0, `slip ${m.max_slip_cm} cm`);
      assert.ok(m.feet.length >= 4, `${m.feet.length} feet`);
      const gltf = await loadGlb(bytes);
      const clip = gltf.animations[0];
      assert.ok(Math.abs(clip.duration - report.seconds) < 1e-3, `${clip.duration} vs ${report.seconds}`);
      const { mixer, skinned } = playOnce(gltf, clip);
      const top = skinned.skeleton.bones.find((b) => !b.parent?.isBone);
      const knees = skinned.skeleton.bones.filter((b) => /^(knee|elbow)_/.test(b.name));
      assert.equal(knees.length, m.feet.length, knees.map((b) => b.name).join(' '));
      const turns = knees.map(() => new Set());
      mixer.setTime(0);
      gltf.scene.updateMatrixWorld(true);
      const p0 = top.getWorldPosition(new Vector3());
      for (let s = 0; s <= clip.duration; s += 0.05) {
        mixer.setTime(s);
        knees.forEach((k, i) => turns[i].add([k.quaternion.x, k.quaternion.y, k.quaternion.z].map((v) => v.toFixed(3)).join()));
      }
      gltf.scene.updateMatrixWorld(true);
      const p1 = top.getWorldPosition(new Vector3());
      assert.ok(turns.every((s) => s.size > 3), 'every knee moves');
      assert.ok(p1.z - p0.z > 0.1, `it travels forward (+Z): ${p0.z} → ${p1.z}`);
    });
  }
}
