// The studio in real Debian Chromium (headless), served by `actorkit studio`, driven through its
// data-testid controls. Every test also fails on any console error.
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { beforeEach, describe, expect, it } from 'vitest';
import validator from 'gltf-validator';
import type { Page } from 'playwright-core';
import { ASSETS, ROOT, asset, cli, ready, shot, useStudio } from './browser';

const box = useStudio();
let page: Page;

beforeEach(() => {
  page = box.page;
});

async function cliJoints(file: string): Promise<number> {
  return JSON.parse(await cli('rig', file, '--json')).joints.length;
}

/** Makes a motion from the Motion panel and returns its measurements, as the panel holds them. */
async function generate(gait: string): Promise<any> {
  await page.selectOption('[data-testid="gait"]', gait);
  await page.click('[data-testid="generate"]');
  await ready(page);
  await expect.poll(() => page.textContent('#clip option:checked')).toContain(gait);
  return JSON.parse((await page.getAttribute('#measurements', 'data-measured', { timeout: 10_000 })) ?? 'null');
}

const motionsOffered = () => page.$$eval('[data-testid="gait"] option', (os) => os.map((o) => (o as HTMLOptionElement).value));

const text = (id: string) => page.textContent(`[data-testid="${id}"]`).then((t) => (t ?? '').trim());

async function selectJoint(name: string): Promise<void> {
  await page.click(`[data-testid="joint-${name}"]`);
}

async function setFrame(f: number): Promise<void> {
  await page.fill('[data-testid="current-frame-input"]', String(f));
  await page.press('[data-testid="current-frame-input"]', 'Enter');
  await expect.poll(() => text('current-frame')).toBe(String(f));
}

async function setValue(axis: string, v: number): Promise<void> {
  await page.fill(`[data-testid="value-${axis}"]`, String(v));
  await page.press(`[data-testid="value-${axis}"]`, 'Enter');
}

/** Opens a model file through the picker and waits until the studio shows it. */
async function openModel(file: string): Promise<void> {
  await page.setInputFiles('[data-testid="model-input"]', file);
  await ready(page);
  await expect.poll(() => page.textContent('#file-name')).toBe(file.split('/').pop());
}

const keyFrames = () => page.$$eval('.dsrow:first-child .key', (ks) => ks.map((k) => Number((k as HTMLElement).dataset.frame)));

async function validate(bytes: Buffer): Promise<void> {
  const v = await validator.validateBytes(new Uint8Array(bytes));
  const issues = v.issues.messages.filter((x: { severity: number }) => x.severity <= 1).map((x: { code: string; message: string }) => `${x.code}: ${x.message}`);
  expect(v.issues.numErrors, issues.join('\n')).toBe(0);
  expect(v.issues.numWarnings, issues.join('\n')).toBe(0);
}

describe('studio', () => {
  it('loads with the mannequin drawn and the CLI’s joint count', async () => {
    expect(Number(await text('joint-count'))).toBe(await cliJoints(join(ROOT, 'examples/mannequin.3ds')));
    await shot(page, '01-mannequin');
    // Count pixels that differ from the background in the middle of the viewport.
    const drawn = await page.evaluate(() => {
      const c = document.querySelector('#viewport canvas') as HTMLCanvasElement;
      const t = Object.assign(document.createElement('canvas'), { width: c.width, height: c.height });
      const g = t.getContext('2d')!;
      g.drawImage(c, 0, 0);
      const { data } = g.getImageData(c.width * 0.3, c.height * 0.1, c.width * 0.4, c.height * 0.8);
      let n = 0;
      for (let i = 0; i < data.length; i += 4) {
        if (Math.abs(data[i] - 0x2b) + Math.abs(data[i + 1] - 0x30) + Math.abs(data[i + 2] - 0x38) > 40) n++;
      }
      return n / (data.length / 4);
    });
    expect(drawn).toBeGreaterThan(0.03);
  });

  it('says on first load what the clip and the timeline hold, and where to start', async () => {
    expect(await page.isVisible('#hint')).toBe(true);
    expect(await page.textContent('#hint')).toContain('open a model');
    expect(await page.textContent('#clip option:checked')).toContain('(one pose)');
    expect((await page.textContent('#last-frame'))?.trim()).toBe('0');
    expect(await page.inputValue('#end-frame')).toBe('60');
  });

  it('stops a knee at its limit', async () => {
    await selectJoint('knee_l');
    await setValue('bend', 200);
    expect(Number(await page.inputValue('[data-testid="value-bend"]'))).toBe(135);
    expect(await page.textContent('#pose-note')).toContain('stops at 135');
    // The slider itself cannot go past the limit either way.
    await setValue('bend', -30);
    expect(Number(await page.inputValue('[data-testid="value-bend"]'))).toBe(0);
    expect(await page.getAttribute('[data-testid="slider-bend"]', 'max')).toBe('135');
    expect(await page.isDisabled('[data-testid="slider-askew"]')).toBe(true);
    await shot(page, '02-knee-limit');
    // The changed values and their joint are marked as not keyed (orange, as Blender marks them).
    await setValue('bend', 40);
    expect(await page.getAttribute('[data-testid="value-bend"]', 'class')).toContain('unkeyed');
    expect(await page.getAttribute('[data-testid="joint-knee_l"]', 'class')).toContain('unkeyed');
    expect((await page.getAttribute('[data-testid="joint-knee_r"]', 'class')) ?? '').not.toContain('unkeyed');
    // Moving to another frame asks first: declined, the changes go (and it says so) ...
    await setFrame(0);
    const asked = new Promise<string>((ok) => page.once('dialog', (d) => (ok(d.message()), d.dismiss())));
    await setFrame(1);
    expect(await asked).toContain('not keyed');
    await expect.poll(() => page.textContent('#toast')).toContain('were not keyed and are gone');
    expect((await page.getAttribute('[data-testid="joint-knee_l"]', 'class')) ?? '').not.toContain('unkeyed');
    // ... accepted, they are keyed at their frame before the move.
    await setValue('bend', 30);
    page.once('dialog', (d) => d.accept());
    await setFrame(2);
    expect(await page.$$eval('.dsrow:first-child .key', (ks) => ks.map((k) => Number((k as HTMLElement).dataset.frame)))).toEqual([0, 1]);
    await page.click('[data-testid="undo"]'); // the next test starts from one key
    await setFrame(0);
  });

  it('interpolates between two keys by Eq. 2, and undo / redo the second key', async () => {
    await page.click('#new-clip');
    await selectJoint('knee_l');
    await setFrame(10);
    await setValue('bend', 40);
    await page.click('[data-testid="insert-key"]');
    await setFrame(20);
    await setValue('bend', 100);
    await page.keyboard.press('i'); // the shortcut does what the button does
    expect(await keyFrames()).toEqual([0, 10, 20]);
    await setFrame(0);
    await page.click('[data-testid="play"]');
    await page.waitForTimeout(400);
    await page.click('[data-testid="play"]');
    // Paused mid-clip: the pose shown is the clip's at the current frame.
    const f = Number(await text('current-frame'));
    const want = f <= 10 ? (40 * f) / 10 : 40 + ((100 - 40) * (Math.min(f, 20) - 10)) / 10;
    expect(Number(await page.inputValue('[data-testid="value-bend"]'))).toBeCloseTo(want, 1);
    await setFrame(15);
    expect(Number(await page.inputValue('[data-testid="value-bend"]'))).toBeCloseTo(70, 3);
    // And the drawn pose is the core's sample at 15 (not the keys'): the shin has turned.
    await shot(page, '03-keys-midpoint');
    await page.click('[data-testid="undo"]');
    expect(await keyFrames()).toEqual([0, 10]);
    await page.click('[data-testid="redo"]');
    expect(await keyFrames()).toEqual([0, 10, 20]);
    await page.keyboard.press('Control+z');
    expect(await keyFrames()).toEqual([0, 10]);
    await page.keyboard.press('Control+Shift+Z');
    expect(await keyFrames()).toEqual([0, 10, 20]);
  });

  it('generates a walk and exports a glb the Khronos validator passes, and a BVH', async () => {
    const m = await generate('walk');
    expect(m.limit_violations).toBe(0);
    expect(m.slip_cm.max).toBeLessThan(1);
    expect(m.speed_mps).toBeGreaterThan(0.9);
    // The camera follows the walk: late in it the actor is still in the middle of the view.
    await setFrame(150);
    const ndc = await page.evaluate(() => {
      const app = (window as any).studio;
      const [x, y, z] = app.editPose.root;
      const v = app.view.controls.target.clone().set(x, y, z).project(app.view.camera);
      return [v.x, v.y];
    });
    expect(Math.abs(ndc[0])).toBeLessThan(0.5);
    expect(Math.abs(ndc[1])).toBeLessThan(0.5);
    await setFrame(40);
    await shot(page, '04-walk');
    const [glb] = await Promise.all([page.waitForEvent('download'), page.click('[data-testid="export-glb"]')]);
    expect(glb.suggestedFilename()).toBe('mannequin.glb');
    await validate(readFileSync((await glb.path())!));
    const [bvh] = await Promise.all([page.waitForEvent('download'), page.click('[data-testid="export-bvh"]')]);
    const b = readFileSync((await bvh.path())!, 'utf8');
    expect(b.startsWith('HIERARCHY')).toBe(true);
    expect(b).toContain('Frames: 181');
  });

  it('comes back after a reload', async () => {
    const clips = await page.$$eval('#clip option', (os) => os.map((o) => o.textContent));
    await page.waitForSelector('body[data-saved]');
    await page.waitForTimeout(300);
    await page.reload();
    await ready(page);
    expect(await page.$$eval('#clip option', (os) => os.map((o) => o.textContent))).toEqual(clips);
    await page.selectOption('#clip', '1');
    expect(await keyFrames()).toEqual([0, 10, 20]);
    await setFrame(15);
    await selectJoint('knee_l');
    expect(Number(await page.inputValue('[data-testid="value-bend"]'))).toBeCloseTo(70, 3);
    await shot(page, '05-reloaded');
  });

  it('retargets a dropped motion capture onto the actor as a clip, feet planted, and exports it', async () => {
    const walk = asset('motion/cmu_07_12_walk.bvh');
    if (!walk) return;
    const before = (await page.$$('#clip option')).length;
    await page.setInputFiles('[data-testid="model-input"]', walk);
    await ready(page);
    expect((await page.$$('#clip option')).length).toBe(before + 1);
    expect(await page.textContent('#clip option:checked')).toContain('cmu_07_12_walk (131 frames)');
    const note = (await page.textContent('#motion-note')) ?? '';
    expect(note).toContain('knee_l ← CC_Base_L_Calf');
    expect(note).toContain('T-pose frame 0 left out');
    const m = JSON.parse((await page.getAttribute('#measurements', 'data-measured', { timeout: 10_000 })) ?? 'null');
    expect(m.limit_violations).toBe(0);
    expect(m.slip_cm.max).toBeLessThan(1);
    await setFrame(60);
    await shot(page, '04b-captured-walk');
    const [glb] = await Promise.all([page.waitForEvent('download'), page.click('[data-testid="export-glb"]')]);
    await validate(readFileSync((await glb.path())!));
    // The mapping is shown and can be changed: the left knee follows the right calf now.
    expect(await page.isVisible('#capture-box')).toBe(true);
    await page.click('summary:has-text("Capture mapping")');
    const map = JSON.parse(await page.inputValue('#capture-map'));
    expect(map.knee_l).toBe('CC_Base_L_Calf');
    await page.fill('#capture-map', JSON.stringify({ ...map, knee_l: 'CC_Base_R_Calf' }));
    await page.click('#retarget-again');
    await ready(page);
    expect((await page.$$('#clip option')).length).toBe(before + 2);
    expect(JSON.parse(await page.inputValue('#capture-map')).knee_l).toBe('CC_Base_R_Calf');
    await page.click('[data-testid="undo"]'); // back to the capture as matched by name
    expect((await page.$$('#clip option')).length).toBe(before + 1);
    // A captured clip blends with a synthesised walk (the paper's a% + b%).
    await page.click('summary:has-text("Blend and sequences")');
    await page.selectOption('#blend-a', '@cmu_07_12_walk');
    await page.selectOption('#blend-b', 'walk');
    await page.click('#blend');
    await ready(page);
    expect((await page.$$('#clip option')).length).toBe(before + 2);
    expect(await page.textContent('#motion-note')).toContain('@cmu_07_12_walk:60+walk:40');
    const blended = JSON.parse((await page.getAttribute('#measurements', 'data-measured', { timeout: 10_000 })) ?? 'null');
    expect(blended.limit_violations).toBe(0);
    expect(blended.slip_cm.max).toBeLessThan(1);
    // Each is one undoable edit.
    await page.click('[data-testid="undo"]');
    await page.click('[data-testid="undo"]');
    expect((await page.$$('#clip option')).length).toBe(before);
    await page.click('[data-testid="redo"]');
  });

  it('saves a project file and opening it restores the session', async () => {
    const [p] = await Promise.all([page.waitForEvent('download'), page.click('#export-project')]);
    const file = (await p.path())!;
    const project = JSON.parse(readFileSync(file, 'utf8'));
    expect(project.version).toBe(1);
    expect(project.model).toBe('mannequin.3ds');
    // New asks before it clears the work; declined, nothing changes.
    const clips = await page.$$eval('#clip option', (os) => os.length);
    const declined = new Promise<string>((ok) => page.once('dialog', (d) => (ok(d.message()), d.dismiss())));
    await page.click('#new');
    expect(await declined).toContain('Start over');
    expect(await page.$$eval('#clip option', (os) => os.length)).toBe(clips);
    page.once('dialog', (d) => d.accept());
    await page.click('#new');
    await ready(page);
    expect(await page.$$eval('#clip option', (os) => os.length)).toBe(1);
    await page.setInputFiles('[data-testid="model-input"]', { name: 'walk.actorkit.json', mimeType: 'application/json', buffer: readFileSync(file) });
    await ready(page);
    expect(await page.$$eval('#clip option', (os) => os.length)).toBe(project.clips.length);
  });

  it('re-rigs with another root as one undoable edit, and drags a key to move it', async () => {
    await page.click('#rerig-open');
    await page.selectOption('#rig-root', 'pelvis');
    await page.click('#rerig');
    await ready(page);
    await expect.poll(() => page.textContent('#joint-tree li span')).toContain('pelvis');
    await shot(page, '06-rerig-pelvis');
    await page.click('[data-testid="undo"]');
    await expect.poll(() => page.textContent('#joint-tree li span')).toContain('chest');
    // A key dragged along the summary row lands on the frame under the pointer.
    await page.click('#new-clip');
    await selectJoint('elbow_l');
    await setFrame(30);
    await setValue('bend', 90);
    await page.click('[data-testid="insert-key"]');
    const key = (await page.$('.dsrow:first-child .key[data-frame="30"]'))!;
    const track = (await page.$('.dsrow:first-child .track'))!.boundingBox();
    const k = (await key.boundingBox())!;
    const t = (await track)!;
    await page.mouse.move(k.x + k.width / 2, k.y + k.height / 2);
    await page.mouse.down();
    await page.mouse.move(t.x + (t.width * 45) / 60, k.y + k.height / 2, { steps: 5 });
    await page.mouse.up();
    expect(await keyFrames()).toEqual([0, 45]);
    expect(Number(await text('current-frame'))).toBe(45);
    expect(Number(await page.inputValue('[data-testid="value-bend"]'))).toBeCloseTo(90, 3);
  });

  it('says what is wrong with a bad file, in one message, and keeps the session', async () => {
    await page.setInputFiles('[data-testid="model-input"]', { name: 'broken.3ds', mimeType: 'application/octet-stream', buffer: Buffer.from([0x4d, 0x4d, 0xff, 0xff, 0, 0, 1]) });
    await ready(page);
    await expect.poll(() => page.textContent('#toast')).toContain('broken.3ds');
    expect(await page.textContent('#file-name')).toBe('mannequin.3ds');
    // An error stays until it is read and clicked away (news fades after 6 s).
    await page.waitForTimeout(6500);
    expect(await page.isVisible('#toast')).toBe(true);
    await page.click('#toast');
    expect(await page.isHidden('#toast')).toBe(true);
  });

  it('opens an OBJ with its .mtl and texture beside it', async () => {
    const obj = asset('obj/spider.obj');
    if (!obj) return;
    const files = ['spider.obj', 'spider.mtl', 'SpiderTex.jpg'].map((n) => join(ASSETS, 'obj', n));
    await page.setInputFiles('[data-testid="model-input"]', files);
    await ready(page);
    await expect.poll(() => page.textContent('#file-name')).toBe('spider.obj');
    expect(Number(await text('joint-count'))).toBe(await cliJoints(obj));
    // A spider has gaits of its own: the motion menu offers them.
    expect(await page.isDisabled('[data-testid="generate"]')).toBe(false);
    expect(await motionsOffered()).toEqual([
      'walk', 'tetrapod', 'wave', 'mark-time', 'jump', 'stand',
    ]);
  });

  it('trots a dog: the menu offers its gaits, the feet stay planted, the glb passes the validator', async () => {
    const file = asset('corpus/kenney_cubepet_dog.glb');
    if (!file) return;
    await openModel(file);
    expect(await page.textContent('#rig-summary')).toContain('quadruped, 4 legs');
    expect(await page.textContent('#rig-limits-name')).toBe('quadruped (dog-like)');
    expect(await motionsOffered()).toEqual([
      'walk', 'trot', 'gallop', 'mark-time', 'jump', 'stand',
    ]);
    const m = await generate('trot');
    expect(m.limit_violations).toBe(0);
    expect(m.max_slip_cm).toBeLessThan(1);
    expect(m.feet.length).toBe(4);
    for (const f of m.feet) expect(Math.abs(f.duty - 0.45)).toBeLessThan(0.05);
    await setFrame(30);
    await shot(page, '08-dog-trot');
    const [glb] = await Promise.all([page.waitForEvent('download'), page.click('[data-testid="export-glb"]')]);
    await validate(readFileSync((await glb.path())!));
  });

  it('imports the knight (3DS project) and RobotExpressive (glb) with the CLI’s joint counts', async () => {
    for (const rel of ['3ds/knight.prj', 'gltf/RobotExpressive.glb']) {
      const file = asset(rel);
      if (!file) continue;
      await openModel(file);
      expect(Number(await text('joint-count'))).toBe(await cliJoints(file));
      await shot(page, `06-${rel.split('/').pop()}`);
    }
  });

  it('rigs a whole-limb character with inferred knees, and its smooth leg bends without a crack', async () => {
    const file = asset('corpus/kenney_platformer_character.glb');
    if (!file) return;
    await openModel(file);
    expect(Number(await text('joint-count'))).toBe(await cliJoints(file));
    const summary = await page.textContent('#rig-summary');
    expect(summary).toContain('8 inferred');
    expect(summary).toContain('biped, 2 legs');
    expect(await page.getAttribute('[data-testid="joint-knee_l"]', 'class')).toContain('inferred');
    expect(await page.isDisabled('[data-testid="generate"]')).toBe(false);
    await selectJoint('knee_l');
    await setValue('bend', 90);
    // Every blended vertex of a leg piece lies where a vertex of the piece beside it lies: the
    // two copies of a cut vertex move together (world positions, as drawn).
    const worst = await page.evaluate(() => {
      const a = (window as any).studio.view.actor;
      const world = (sp: any) => {
        const g = a.groups[sp.part];
        g.updateMatrixWorld(true);
        const pos = sp.geometry.getAttribute('position');
        const out: number[][] = [];
        for (let k = 0; k < pos.count; k++) {
          const e = g.matrixWorld.elements;
          const [x, y, z] = [pos.getX(k), pos.getY(k), pos.getZ(k)];
          out.push([e[0] * x + e[4] * y + e[8] * z + e[12], e[1] * x + e[5] * y + e[9] * z + e[13], e[2] * x + e[6] * y + e[10] * z + e[14]]);
        }
        return out;
      };
      const pieces = a.smooth.map((sp: any) => ({ sp, w: world(sp) }));
      let worst = 0;
      let checked = 0;
      for (const p of pieces) {
        p.w.forEach((v: number[], k: number) => {
          if (p.sp.weights[k * 8 + 5] < 0.45) return; // only vertices on a cut (half and half)
          let best = Infinity;
          for (const q of pieces) {
            if (q === p) continue;
            for (const u of q.w) best = Math.min(best, Math.hypot(u[0] - v[0], u[1] - v[1], u[2] - v[2]));
          }
          worst = Math.max(worst, best);
          checked++;
        });
      }
      return { worst, checked, smooth: a.smooth.length };
    });
    expect(worst.smooth).toBe(12);
    expect(worst.checked).toBeGreaterThan(20);
    expect(worst.worst).toBeLessThan(1e-5);
    await shot(page, '07-kenney-knee-90');
  });

  it('says when a model is in another unit and reads it in metres with one click', async () => {
    const file = asset('3ds/knight.3ds');
    if (!file) return;
    await openModel(file);
    expect(await text('unit-note-text')).toContain('likely in mm (0.76 m tall)');
    expect(await page.isDisabled('[data-testid="generate"]')).toBe(false);
    const cell = () => page.evaluate(() => (window as any).studio.view.grid.userData.cell);
    expect(await cell()).toBe(100); // the floor scales to the 764-unit knight
    await page.click('[data-testid="unit-fix"]');
    await ready(page);
    await expect.poll(() => page.isHidden('#unit-note')).toBe(true);
    expect(await page.textContent('#rig-summary')).toContain('height 0.76 m');
    expect(await cell()).toBe(0.1);
    // One edit: undo reads it as the file's numbers again.
    await page.click('[data-testid="undo"]');
    await expect.poll(() => page.isHidden('#unit-note')).toBe(false);
  });
});
