// Studio part 2 in headless Chromium: live control, the example reconstruction against the CLI,
// path points placed by clicking, line of sight. Fails on any console error.
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { beforeEach, describe, expect, it } from 'vitest';
import validator from 'gltf-validator';
import type { Page } from 'playwright-core';
import { ROOT, asset, cli, ready, shot, useStudio } from './browser';

const box = useStudio();
let page: Page;
const EXAMPLE = join(ROOT, 'examples/reconstruction.json');

beforeEach(() => {
  page = box.page;
});

const position = async (): Promise<number[]> => JSON.parse((await page.getAttribute('[data-testid="actor-position"]', 'data-xyz')) || 'null');
const heading = async () => Number(await page.getAttribute('[data-testid="actor-position"]', 'data-heading'));

/** Switches mode and waits while the studio readies the scene (its actors rigged in the worker). */
async function setMode(m: string): Promise<void> {
  await page.selectOption('[data-testid="mode"]', m);
  await ready(page);
}

async function hold(keys: string[], ms: number): Promise<void> {
  for (const k of keys) await page.keyboard.down(k);
  await page.waitForTimeout(ms);
  for (const k of [...keys].reverse()) await page.keyboard.up(k);
}

async function scrubTo(t: number): Promise<void> {
  await page.fill('#scene-scrub', String(t));
  await page.dispatchEvent('#scene-scrub', 'input');
  await expect.poll(async () => Number(await page.textContent('[data-testid="clock"]'))).toBeCloseTo(t, 1);
}

async function download(testid: string): Promise<Buffer> {
  const [d] = await Promise.all([page.waitForEvent('download', { timeout: 60_000 }), page.click(`[data-testid="${testid}"]`)]);
  return readFileSync((await d.path())!);
}

describe('live control', () => {
  it('walks with W at the walk speed, turns with A, runs with Shift, and a recording replays exactly', async () => {
    await setMode('control');
    await page.click('#viewport canvas', { position: { x: 5, y: 5 } }); // focus the page, not a control
    const walk = Number(await page.getAttribute('#live-speeds', 'data-walk'));
    expect(walk).toBeGreaterThan(1);
    const p0 = await position();
    expect(p0).toEqual([0, 0, 0]);
    const t0 = Date.now();
    await hold(['w'], 2000);
    const held = (Date.now() - t0) / 1000;
    await page.waitForTimeout(700); // the stop step
    const p1 = await position();
    const walked = Math.hypot(p1[0] - p0[0], p1[2] - p0[2]);
    // Speed ramps up and down at the same rate, so the distance is the speed times the time held.
    expect(walked).toBeGreaterThan(0.9 * walk * held);
    expect(walked).toBeLessThan(1.1 * walk * held);
    expect(Math.abs(p1[0])).toBeLessThan(0.01); // straight ahead: +Z
    // The counter follows the live clock past the scene's end.
    expect(Number(await page.textContent('#scene-frame'))).toBeGreaterThan(0);
    expect(Number(await page.textContent('#scene-frame'))).toBeLessThanOrEqual(Number(await page.textContent('#scene-end')));
    await shot(page, 'scene-01-walked');

    const h0 = await heading();
    await hold(['a'], 1000);
    await page.waitForTimeout(200);
    expect((await heading()) - h0).toBeGreaterThan(70); // 90°/s on the spot, to the left
    expect((await heading()) - h0).toBeLessThan(110);
    // Shown within −180…180°, as Scene mode shows it.
    const shown = Number((await page.textContent('#actor-state'))!.match(/heading (-?[\d.]+)°/)![1]);
    expect(shown).toBeGreaterThan(-180);
    expect(shown).toBeLessThanOrEqual(180);
    const apart = (((((await heading()) - shown) % 360) + 540) % 360) - 180;
    expect(Math.abs(apart)).toBeLessThan(0.1);

    const p2 = await position();
    await hold(['Shift', 'w'], 2000);
    await page.waitForTimeout(1300);
    const p3 = await position();
    const ran = Math.hypot(p3[0] - p2[0], p3[2] - p2[2]);
    expect(ran).toBeGreaterThan(1.5 * walked);
    await shot(page, 'scene-02-ran');

    await page.click('[data-testid="record"]');
    await page.click('#viewport canvas', { position: { x: 5, y: 5 } });
    await hold(['w'], 1200);
    await hold(['w', 'd'], 600);
    await page.waitForTimeout(1200);
    await page.click('[data-testid="record"]');
    const end = JSON.parse((await page.getAttribute('#live-note', 'data-end'))!);
    expect(Math.hypot(end[0], end[2])).toBeGreaterThan(1);
    await setMode('scene');
    await scrubTo(Number(await page.getAttribute('#scene-scrub', 'max')));
    const replay = await position();
    expect(Math.hypot(replay[0] - end[0], replay[1] - end[1], replay[2] - end[2])).toBeLessThanOrEqual(1e-6);
    await shot(page, 'scene-03-replayed');
  });
});

describe('the example reconstruction', () => {
  it('exports the CLI’s CSV byte for byte, and each actor reaches each point on schedule', async () => {
    await page.setInputFiles('[data-testid="model-input"]', EXAMPLE);
    await ready(page);
    expect(await page.inputValue('[data-testid="mode"]')).toBe('scene');
    const dir = mkdtempSync(join(tmpdir(), 'actorkit-studio-'));
    await cli('scene', 'play', EXAMPLE, '--report', join(dir, 'r.csv'), '--los', 'A:B');
    expect((await download('export-csv')).toString('utf8')).toBe(readFileSync(join(dir, 'r.csv'), 'utf8'));
    const scene = JSON.parse(readFileSync(EXAMPLE, 'utf8'));
    for (const [i, actor] of scene.actors.entries()) {
      await page.click(`[data-testid="actor-${actor.name}"]`);
      for (let k = 1; k < actor.path.length; k++) {
        const t = Number(await page.textContent(`[data-testid="time-${k}"]`));
        await scrubTo(t);
        const p = await position();
        const want = actor.path[k].at;
        expect(Math.hypot(p[0] - want[0], p[2] - want[1]), `${actor.name} point ${k} at ${t} s`).toBeLessThan(0.01);
      }
      if (i === 0) await shot(page, 'scene-04-reconstruction');
    }
    // The scene glb passes the validator.
    const glb = await download('export-glb');
    const v = await validator.validateBytes(new Uint8Array(glb));
    expect(v.issues.numErrors).toBe(0);
    expect(v.issues.numWarnings).toBe(0);

    // Line of sight A → B changes when the CLI says it does.
    const los = readFileSync(join(dir, 'r.los.csv'), 'utf8').trim().split('\n').slice(1).map((r) => r.split(','));
    const change = los.findIndex((r, i) => i > 0 && r[3] !== los[i - 1][3]);
    expect(change).toBeGreaterThan(0);
    await page.selectOption('#los-from', '0');
    await page.selectOption('#los-to', 'B');
    const first = `${los[change][3] === 'true' ? 'visible' : 'occluded'} at ${los[change][0]} s`;
    expect((await page.textContent('[data-testid="los-changes"]'))!.split(' · ')[0]).toBe(first);
    await scrubTo(Number(los[change - 1][0]));
    expect(await page.getAttribute('[data-testid="los-state"]', 'data-visible')).toBe(los[change - 1][3]);
    await scrubTo(Number(los[change][0]));
    expect(await page.getAttribute('[data-testid="los-state"]', 'data-visible')).toBe(los[change][3]);
    await page.selectOption('[data-testid="view"]', 'camera:0');
    await shot(page, 'scene-05-line-of-sight-witness-1');
    await page.selectOption('[data-testid="view"]', 'orbit');
  });
});

describe('path points', () => {
  it('places three points by clicking, a run segment is faster, the actor arrives on schedule', async () => {
    await setMode('scene');
    await page.click('#new-scene');
    // A greyed Undo says why.
    expect(await page.getAttribute('[data-testid="redo"]', 'title')).toBe('Nothing undone to redo');
    await page.click('[data-testid="add-actor"]');
    // The edit can be undone from the button as well as with Ctrl+Z.
    expect(await page.isDisabled('[data-testid="undo"]')).toBe(false);
    const at: [number, number][] = [
      [-2, -3],
      [-2, 1],
      [2, 4],
    ];
    for (const [x, z] of at) {
      const [sx, sy] = await page.evaluate(([x, z]) => (window as any).studio.scenes.screenOf(x, z), [x, z]);
      await page.mouse.click(sx, sy);
    }
    await page.keyboard.press('Escape');
    const rows = await page.$$('[data-testid="point-table"] tr[data-entry]');
    expect(rows.length).toBe(3);
    await page.selectOption('[data-testid="action-2"]', 'run');
    const walkSpeed = Number(await page.textContent('[data-testid="speed-1"]'));
    const runSpeed = Number(await page.textContent('[data-testid="speed-2"]'));
    expect(runSpeed).toBeGreaterThan(1.5 * walkSpeed);
    // The points land where they were clicked (to a few pixels of the view), and the actor is on
    // each placed point at its scheduled time.
    const placed: [number, number][] = await page.evaluate(() => (window as any).studio.scenes.scene.actors.at(-1).path.map((e: any) => e.at));
    // A new scene's first actor is A, as the example's are A and B.
    expect(await page.evaluate(() => (window as any).studio.scenes.scene.actors.map((a: any) => a.name))).toEqual(['A']);
    for (const k of [0, 1, 2]) expect(Math.hypot(placed[k][0] - at[k][0], placed[k][1] - at[k][1]), `click ${k}`).toBeLessThan(0.15);
    for (const k of [1, 2]) {
      await scrubTo(Number(await page.textContent(`[data-testid="time-${k}"]`)));
      const p = await position();
      expect(Math.hypot(p[0] - placed[k][0], p[2] - placed[k][1]), `point ${k} at ${p}`).toBeLessThan(0.02);
    }
    await shot(page, 'scene-06-three-points');
    // Undo takes the run back.
    await page.click('[data-testid="undo"]');
    expect(await page.inputValue('[data-testid="action-2"]')).toBe('walk');
    await page.click('[data-testid="redo"]');
    expect(await page.inputValue('[data-testid="action-2"]')).toBe('run');
    // A video of the view over the timeline, with the clock burned in.
    const webm = await download('export-video');
    expect(webm.length).toBeGreaterThan(1000);
    expect(webm.subarray(0, 4).toString('hex')).toBe('1a45dfa3'); // EBML (WebM) header
  });
});

describe('scene edits', () => {
  it('adds a box prop, moves it, and the scene comes back after a reload', async () => {
    await setMode('scene');
    const props = () => page.$$eval('#prop-list li', (ls) => ls.length);
    const before = await props();
    await page.click('[data-testid="add-prop"]');
    expect(await props()).toBe(before + 1);
    const x = page.locator('#prop-edit input').first();
    await x.fill('2.5');
    await x.press('Enter');
    await expect.poll(() => page.evaluate(() => (window as any).studio.scenes.scene.props.at(-1).position[0])).toBe(2.5);
    await page.fill('#label-text', 'gate');
    await page.click('[data-testid="add-label"]');
    const [sx, sy] = await page.evaluate(() => (window as any).studio.scenes.screenOf(1, 1));
    await page.mouse.click(sx, sy);
    await expect.poll(() => page.evaluate(() => (window as any).studio.scenes.scene.labels.map((l: any) => l.text))).toContain('gate');
    const scene = await page.evaluate(() => JSON.stringify((window as any).studio.scenes.scene));
    await page.waitForTimeout(400); // the autosave
    await page.reload();
    await ready(page);
    expect(await page.inputValue('[data-testid="mode"]')).toBe('scene');
    expect(await page.evaluate(() => JSON.stringify((window as any).studio.scenes.scene))).toBe(scene);
    expect(await page.inputValue('[data-testid="action-2"]')).toBe('run');
    await shot(page, 'scene-07-reloaded');
  });
});

describe('a many-legged actor', () => {
  it('trots a dog along path points: its actions on offer, each point reached on schedule', async () => {
    const dog = asset('corpus/kenney_cubepet_dog.glb');
    if (!dog) return;
    const dir = mkdtempSync(join(tmpdir(), 'actorkit-dog-'));
    const file = join(dir, 'dog.json');
    const path = [
      { at: [0, 0] },
      { at: [0, 3], action: 'walk', speed: 0.7 },
      { at: [3, 6], action: 'trot', speed: 1.5 },
      { at: [8, 6], action: 'gallop', speed: 2.8 },
    ];
    const actors = [{ name: 'dog', model: 'kenney_cubepet_dog.glb', path }];
    // (No props, cameras or labels: the format leaves them optional.)
    writeFileSync(file, JSON.stringify({ version: 1, fps: 30, actors }));
    await page.setInputFiles('[data-testid="model-input"]', [file, dog]);
    await ready(page);
    expect(await page.inputValue('[data-testid="mode"]')).toBe('scene');
    const offered = await page.$$eval('[data-testid="action-2"] option', (os) => os.map((o) => (o as HTMLOptionElement).value));
    expect(offered).toEqual(['walk', 'trot', 'gallop', 'mark-time', 'stand']);
    expect(await page.inputValue('[data-testid="action-2"]')).toBe('trot');
    for (let k = 1; k < path.length; k++) {
      await scrubTo(Number(await page.textContent(`[data-testid="time-${k}"]`)));
      const p = await position();
      expect(Math.hypot(p[0] - path[k].at[0], p[2] - path[k].at[1]), `point ${k}`).toBeLessThan(0.01);
    }
    await shot(page, 'scene-06-dog');
    // Under live keys the dog walks at its own walking speed.
    await setMode('control');
    await page.click('#viewport canvas', { position: { x: 5, y: 5 } });
    const walk = Number(await page.getAttribute('#live-speeds', 'data-walk'));
    expect(walk).toBeGreaterThan(0.3);
    expect(walk).toBeLessThan(1.0); // a small dog's walk, by its leg length
    const p0 = await position();
    const t0 = Date.now();
    await hold(['w'], 1500);
    const held = (Date.now() - t0) / 1000;
    await page.waitForTimeout(700);
    const p1 = await position();
    const walked = Math.hypot(p1[0] - p0[0], p1[2] - p0[2]);
    expect(walked).toBeGreaterThan(0.8 * walk * held);
    expect(walked).toBeLessThan(1.2 * walk * held);
    await shot(page, 'scene-07-dog-live');
    await setMode('scene');
  });

  it('places an actor of a model new to the scene: rigged in the worker, drawn and selected at once', async () => {
    const elephant = asset('corpus/kenney_cubepet_elephant.glb');
    if (!elephant) return;
    await page.setInputFiles('[data-testid="model-input"]', elephant);
    await ready(page);
    await page.selectOption('#actor-model', 'kenney_cubepet_elephant.glb');
    await page.click('[data-testid="add-actor"]');
    const [sx, sy] = await page.evaluate(() => (window as any).studio.scenes.screenOf(2, -2));
    await page.mouse.click(sx, sy);
    await ready(page);
    await page.keyboard.press('Escape');
    const actors = await page.evaluate(() => (window as any).studio.scenes.scene.actors.map((a: any) => [a.name, a.model]));
    expect(actors).toEqual([
      ['dog', 'kenney_cubepet_dog.glb'],
      ['A', 'kenney_cubepet_elephant.glb'],
    ]);
    // The status line follows the new actor (selected), standing where it was placed ...
    const p = await position();
    expect(Math.hypot(p[0] - 2, p[2] + 2)).toBeLessThan(0.15);
    // ... and its body is drawn there (not a dot): its parts' centre is over the point.
    const centre = await page.evaluate(() => {
      let [n, x, z] = [0, 0, 0];
      for (const g of (window as any).studio.scenes.groups[1] as any[]) {
        g.updateMatrixWorld(true);
        g.traverse((o: any) => {
          if (!o.isMesh) return;
          o.geometry.computeBoundingBox();
          const c = o.geometry.boundingBox.getCenter(o.position.clone()).applyMatrix4(o.matrixWorld);
          [n, x, z] = [n + 1, x + c.x, z + c.z];
        });
      }
      return [n, x / n, z / n];
    });
    expect(centre[0]).toBeGreaterThan(5);
    expect(Math.hypot(centre[1] - 2, centre[2] + 2)).toBeLessThan(0.5);
  });
});

describe('a captured clip', () => {
  it('plays a captured clip on a path segment: opened with the scene, offered as an action, reached on schedule', async () => {
    const bvh = asset('motion/cmu_07_02_walk.bvh');
    if (!bvh) return;
    const dir = mkdtempSync(join(tmpdir(), 'actorkit-clip-'));
    const file = join(dir, 'clip.json');
    const path = [
      { at: [0, 0] },
      { at: [0, 3], action: 'walk', frames: 90 },
      { at: [0, 6], action: 'clip:cmu' },
      { at: [0, 6], action: 'stand', frames: 30 },
    ];
    const actors = [{ name: 'P', model: 'mannequin.3ds', path }];
    writeFileSync(file, JSON.stringify({ version: 1, fps: 30, actors, clips: { cmu: 'cmu_07_02_walk.bvh' } }));
    await page.setInputFiles('[data-testid="model-input"]', [file, bvh]);
    await ready(page);
    expect(await page.inputValue('[data-testid="mode"]')).toBe('scene');
    const offered = await page.$$eval('[data-testid="action-2"] option', (os) => os.map((o) => (o as HTMLOptionElement).value));
    expect(offered).toContain('clip:cmu');
    expect(await page.inputValue('[data-testid="action-2"]')).toBe('clip:cmu');
    // The clip lasts as long as the capture (2.73 s after its T-pose), from 3 s on.
    const t2 = Number(await page.textContent('[data-testid="time-2"]'));
    expect(t2).toBeCloseTo(5.73, 1);
    await scrubTo(t2);
    const p = await position();
    expect(Math.hypot(p[0], p[2] - 6)).toBeLessThan(0.01);
    await shot(page, 'scene-08-clip');
  });
});
