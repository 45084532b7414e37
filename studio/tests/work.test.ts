// The core's slow work in the worker: the page stays live while a slow model (the flamingo,
// 12.9 k triangles, 33 closed parts) is read and rigged, shows what is under way, can cancel
// it, and a reload with it autosaved shows the page first.
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { beforeEach, describe, expect, it } from 'vitest';
import type { Page } from 'playwright-core';
import { asset, ready, useStudio } from './browser';

const box = useStudio();
let page: Page;

beforeEach(() => {
  page = box.page;
});

const fileName = () => page.textContent('#file-name');

/**
 * From now on, the longest script the page ran at one go (the Long Animation Frames API: each
 * script of every frame over 50 ms — event handlers, timers, messages, animation callbacks).
 * Painting is left out: headless Chromium without a GPU rasterises in software, which says
 * nothing about the studio's own work.
 */
async function watchMainThread(): Promise<void> {
  await page.evaluate(() => {
    const w = window as any;
    w.watch?.disconnect();
    w.longest = 0;
    w.watch = new PerformanceObserver((l) =>
      l.getEntries().forEach((f: any) => f.scripts.forEach((s: any) => (w.longest = Math.max(w.longest, s.duration)))),
    );
    w.watch.observe({ type: 'long-animation-frame' });
  });
}
const longestScript = () => page.evaluate(() => (window as any).longest as number);

/** How long after the user's click its handler ran (the click's own time stamp to then), in
 * ms, and whether the studio was busy at that moment. */
async function clickLatency(selector: string): Promise<{ ms: number; busy: boolean }> {
  await page.evaluate((sel) => {
    const on = (e: Event) => ((window as any).clicked = { ms: performance.now() - e.timeStamp, busy: !!document.body.dataset.busy });
    document.querySelector(sel)!.addEventListener('click', on, { once: true, capture: true });
  }, selector);
  await page.click(selector);
  return page.evaluate(() => (window as any).clicked);
}

/** When the progress box shows, note its text and press its Cancel (as a user would, at once). */
async function cancelWhenShown(): Promise<void> {
  await page.evaluate(() => {
    const box = document.getElementById('work')!;
    const seen = new MutationObserver(() => {
      if (box.hidden) return;
      (window as any).shown = document.getElementById('work-text')!.textContent;
      seen.disconnect();
      document.getElementById('work-cancel')!.click();
    });
    seen.observe(box, { attributes: true, attributeFilter: ['hidden'] });
  });
}

describe('slow work in the worker', () => {
  it('shows the rig’s steps while a slow model opens, and Cancel leaves the session as it was', async () => {
    const flamingo = asset('corpus/flamingo_vtk.3ds');
    if (!flamingo) return;
    expect(await fileName()).toBe('mannequin.3ds');
    await cancelWhenShown();
    await page.setInputFiles('[data-testid="model-input"]', flamingo);
    await ready(page);
    expect(await page.evaluate(() => (window as any).shown)).toMatch(/^Rigging flamingo_vtk\.3ds: (reading|loops|contacts|facing|anatomy)…$/);
    expect(await page.isHidden('#work')).toBe(true);
    expect(await page.textContent('#toast')).toBe('Rigging flamingo_vtk.3ds: cancelled: nothing changed');
    expect(await fileName()).toBe('mannequin.3ds');
    // The fresh worker takes the next job.
    await page.selectOption('[data-testid="gait"]', 'walk');
    await page.click('[data-testid="generate"]');
    await ready(page);
    expect(await page.textContent('#clip option:checked')).toContain('walk');
  });

  it('answers a click within 100 ms while the slow model rigs, and no script of the page runs 100 ms', async () => {
    const flamingo = asset('corpus/flamingo_vtk.3ds');
    if (!flamingo) return;
    await watchMainThread();
    const started = Date.now();
    await page.setInputFiles('[data-testid="model-input"]', flamingo);
    // The help button answers at once while the worker reads and rigs.
    const click = await clickLatency('#help');
    expect(click.busy).toBe(true);
    expect(click.ms).toBeLessThan(100);
    expect(await page.isVisible('#help-overlay')).toBe(true);
    await page.click('#help-close');
    await ready(page);
    expect(await fileName()).toBe('flamingo_vtk.3ds');
    expect(Number(await page.textContent('#joint-count'))).toBe(20);
    // The rig took long enough to matter, and no script of the page's ran 100 ms meanwhile.
    expect(Date.now() - started).toBeGreaterThan(300);
    console.log(`longest script ${(await longestScript()).toFixed(0)} ms`);
    expect(await longestScript()).toBeLessThan(100);
  });

  it('after a reload with the slow model autosaved, shows the page first and rigs it in the background', async () => {
    if (!asset('corpus/flamingo_vtk.3ds')) return;
    await page.waitForSelector('body[data-saved]');
    await page.waitForTimeout(300);
    await page.reload();
    // The page is up (the mannequin drawn) while the autosaved model rigs in the worker.
    await page.waitForSelector('body[data-ready="1"][data-busy]', { timeout: 30_000 });
    expect(await fileName()).toBe('mannequin.3ds');
    await watchMainThread();
    await ready(page);
    expect(await fileName()).toBe('flamingo_vtk.3ds');
    console.log(`longest script ${(await longestScript()).toFixed(0)} ms`);
    expect(await longestScript()).toBeLessThan(100);
  });

  it('opens a scene of eight actors walking 40 s each with no script of the page running 100 ms', async () => {
    const actors = Array.from({ length: 8 }, (_, a) => ({
      name: `W${a}`,
      model: 'mannequin.3ds',
      path: [{ at: [a * 2, 0] }, { at: [a * 2, 20], action: 'walk', speed: 1.2 }, { at: [a * 2 + 5, 20], action: 'run', speed: 3 }, { at: [a * 2 + 5, 0], action: 'walk', speed: 1.0 }],
    }));
    const file = join(mkdtempSync(join(tmpdir(), 'actorkit-crowd-')), 'crowd.json');
    writeFileSync(file, JSON.stringify({ version: 1, fps: 30, actors }));
    await page.reload();
    await ready(page);
    await watchMainThread();
    await page.setInputFiles('[data-testid="model-input"]', file);
    await ready(page);
    expect(await page.inputValue('[data-testid="mode"]')).toBe('scene');
    expect(await page.evaluate(() => (window as any).studio.scenes.scene.actors.length), (await page.textContent('#toast')) ?? '').toBe(8);
    // Every actor is drawn along its path: the last one at its start.
    const p = await page.evaluate(() => JSON.parse((window as any).studio.scenes.stage.state(7, 0)));
    expect([p.x, p.z]).toEqual([14, 0]);
    console.log(`longest script ${(await longestScript()).toFixed(0)} ms`);
    expect(await longestScript()).toBeLessThan(100);
  });
});
