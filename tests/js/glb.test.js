// Every glb actorkit writes must pass the Khronos glTF validator with no errors and no warnings,
// and load in three.js GLTFLoader with the skeleton intact.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import validator from 'gltf-validator';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';

const root = resolve(dirname(fileURLToPath(import.meta.url)), '../..');
const bin = join(root, 'target/release/actorkit');
const assets = resolve(root, '../shared/assets');
const out = mkdtempSync(join(tmpdir(), 'actorkit-glb-'));

const models = [
  { file: join(root, 'examples/mannequin.3ds'), joints: 16 },
  { file: join(assets, '3ds/knight.prj') },
  { file: join(assets, '3ds/knight.3ds') },
  { file: join(assets, '3ds/robot_arm.3ds') },
  { file: join(assets, '3ds/ant.3ds') },
  { file: join(assets, '3ds/spider.3ds') },
  { file: join(assets, 'obj/spider.obj') },
  { file: join(assets, 'gltf/RobotExpressive.glb') },
  ...['kenney_platformer_character.glb', 'kenney_graveyard_skeleton.glb', 'kenney_minidungeon_orc.obj',
    'kenney_cubepet_dog.glb', 'kenney_cubepet_elephant.glb', 'kenney_cubepet_parrot.glb', 'cow_viewpoint.obj',
    'flamingo_vtk.3ds'].map((f) => ({ file: join(assets, 'corpus', f) })),
];

function rig(file, name) {
  const glb = join(out, `${name}.glb`);
  const report = JSON.parse(execFileSync(bin, ['rig', file, '--out', glb, '--json'], { encoding: 'utf8' }));
  return { glb: readFileSync(glb), report };
}

function load(bytes) {
  const ab = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
  return new Promise((ok, fail) => new GLTFLoader().parse(ab, '', ok, fail));
}

for (const [i, m] of models.entries()) {
  const name = `${i}-${m.file.split('/').pop()}`;
  test(`glb of ${name} is valid glTF and loads in three.js`, async (t) => {
    if (!existsSync(m.file)) {
      if (process.env.CI === 'true') assert.fail(`asset ${m.file} is missing under CI`);
      t.skip(`asset ${m.file} is missing; see shared/assets/README.md`);
      return;
    }
    const { glb, report } = rig(m.file, name);
    const v = await validator.validateBytes(new Uint8Array(glb));
    const issues = v.issues.messages.filter((x) => x.severity <= 1).map((x) => `${x.code} ${x.pointer ?? ''}: ${x.message}`);
    assert.equal(v.issues.numErrors, 0, issues.join('\n'));
    assert.equal(v.issues.numWarnings, 0, issues.join('\n'));

    const gltf = await load(glb);
    const skinned = [];
    gltf.scene.traverse((o) => { if (o.isSkinnedMesh) skinned.push(o); });
    assert.ok(skinned.length > 0, 'has skinned meshes');
    const bones = skinned[0].skeleton.bones.map((b) => b.name);
    assert.equal(bones.length, report.joints.length);
    assert.deepEqual(bones, report.joints.map((j) => j.name.replace(/[\[\].:\/]/g, '_').replace(/\s/g, '_')));
    if (m.joints) assert.equal(bones.length, m.joints);
    // Bind pose: each bone's world position is the joint position in the report.
    gltf.scene.updateMatrixWorld(true);
    for (const [k, b] of skinned[0].skeleton.bones.entries()) {
      const p = b.getWorldPosition(b.position.clone());
      const want = report.joints[k].position;
      const d = Math.hypot(p.x - want[0], p.y - want[1], p.z - want[2]);
      assert.ok(d < 1e-3 * Math.max(1, report.height), `${b.name} at ${p.toArray()} vs ${want}`);
    }
  });
}
