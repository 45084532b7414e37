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
 * script of every frame over 50 ms — event handlers, timers, messages, promise continuations),
 * the studio's own apart from the view's drawing: its animation frame and the canvas resize go
 * through WebGL, which headless Chromium without a GPU runs in software (SwiftShader: a first
 * frame of a scene's shaders and meshes there takes tens of milliseconds that a GPU does in a few),
 * so the drawing gets a looser bound of its own. Painting is left out too.
 */
async function watchMainThread(): Promise<void> {
  await page.evaluate(() => {
    const w = window as any;
    w.watch?.disconnect();
    w.longest = { studio: [0, ''], drawing: [0, ''] };
    w.watch = new PerformanceObserver((l) =>
      l.getEntries().forEach((f: any) =>
        f.scripts.forEach((s: any) => {
          const drawing = s.invoker.startsWith('FrameRequestCallback') || s.invoker.startsWith('ResizeObserverCallback');
          const kind = drawing ? 'drawing' : 'studio';
          if (s.duration > w.longest[kind][0]) w.longest[kind] = [s.duration, `${s.invoker} ${s.sourceFunctionName}`.trim()];
        }),
      ),
    );
    w.watch.observe({ type: 'long-animation-frame' });
  });
}

/** The longest scripts since [`watchMainThread`], printed: the studio's and the drawing's (ms). */
async function longestScripts(): Promise<{ studio: number; drawing: number }> {
  const l = await page.evaluate(() => (window as any).longest);
  console.log(`longest script: the studio's ${l.studio[0].toFixed(0)} ms (${l.studio[1]}), the drawing's ${l.drawing[0].toFixed(0)} ms (${l.drawing[1]})`);
  return { studio: l.studio[0], drawing: l.drawing[0] };
}

/** The studio's scripts within 100 ms, the drawing's within 500 ms. */
async function expectPageLive(): Promise<void> {
  const l = await longestScripts();
  expect(l.studio).toBeLessThan(100);
  expect(l.drawing).toBeLessThan(500);
}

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

/** When the progress box shows a step of the work, note its text and press its Cancel (as a
 * user would, at once). */
async function cancelWhenShown(): Promise<void> {
  await page.evaluate(() => {
    const box = document.getElementById('work')!;
    const text = document.getElementById('work-text')!;
    const seen = new MutationObserver(() => {
      if (box.hidden || !/: \w+…$/.test(text.textContent ?? '')) return;
      (window as any).shown = text.textContent;
      seen.disconnect();
      document.getElementById('work-cancel')!.click();
    });
    seen.observe(box, { attributes: true, attributeFilter: ['hidden'], childList: true, subtree: true, characterData: true });
  });
}

describe('slow work in the worker', () => {
  it('shows the rig’s steps while a slow model opens, and Cancel leaves the session as it was', async () => {
    const flamingo = asset('corpus/flamingo_vtk.3ds');
    if (!flamingo) return;
    expect(await fileName()).toBe('mannequin.3ds');
    // The progress shows at once (the rig may take less than the 300 ms it waits for a user).
    await page.evaluate(() => ((window as any).studio.jobs.showAfterMs = 0));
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

  it('answers a click within 100 ms while the slow model rigs, and no script of the studio’s runs 100 ms', async () => {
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
    // The rig took long enough to matter, and no script of the studio's ran 100 ms meanwhile.
    console.log(`opening and rigging the flamingo took ${Date.now() - started} ms`);
    expect(Date.now() - started).toBeGreaterThan(300);
    await expectPageLive();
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
    await expectPageLive();
  });

  it('opens a scene of eight actors walking 40 s each with no script of the studio’s running 100 ms', async () => {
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
    await expectPageLive();
  });
});
