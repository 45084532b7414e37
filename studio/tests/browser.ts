// Test harness: the real `actorkit studio` server over the built studio, and Debian Chromium
// driven by playwright-core. Any console error or page error fails the test that caused it.
import { spawn, type ChildProcess } from 'node:child_process';
import { existsSync, mkdirSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium, type Browser, type BrowserContext, type Page } from 'playwright-core';
import { afterAll, afterEach, beforeAll, expect } from 'vitest';

export const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), '../..');
export const BIN = join(ROOT, 'target/release/actorkit');
export const SHOTS = join(ROOT, 'test-output/studio');
export const ASSETS = resolve(ROOT, '../shared/assets');

/** An asset from ../shared/assets: required under CI, a printed skip elsewhere. */
export function asset(rel: string): string | null {
  const p = join(ASSETS, rel);
  if (existsSync(p)) return p;
  if (process.env.CI === 'true') throw new Error(`asset ${p} is missing under CI`);
  console.log(`skipping: asset ${p} is missing (see shared/assets/README.md)`);
  return null;
}

export interface Studio {
  url: string;
  browser: Browser;
  context: BrowserContext;
  page: Page;
  errors: string[];
  stop(): Promise<void>;
}

function serve(): Promise<{ url: string; proc: ChildProcess }> {
  const proc = spawn(BIN, ['studio', '--port', '0', '--dir', join(ROOT, 'studio/dist')], { stdio: ['ignore', 'pipe', 'inherit'] });
  return new Promise((ok, fail) => {
    let out = '';
    proc.stdout!.on('data', (d) => {
      out += d;
      const m = out.match(/http:\/\/[\d.]+:\d+\//);
      if (m) ok({ url: m[0], proc });
    });
    proc.on('exit', (code) => fail(new Error(`actorkit studio exited with ${code}: ${out}`)));
  });
}

export async function openStudio(): Promise<Studio> {
  mkdirSync(SHOTS, { recursive: true });
  const { url, proc } = await serve();
  const browser = await chromium.launch({
    executablePath: '/usr/bin/chromium',
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update', '--no-first-run'],
  });
  const context = await browser.newContext({ viewport: { width: 1400, height: 900 }, acceptDownloads: true });
  const page = await context.newPage();
  const errors: string[] = [];
  page.on('console', (m) => m.type() === 'error' && errors.push(m.text()));
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(url);
  await ready(page);
  return {
    url,
    browser,
    context,
    page,
    errors,
    async stop() {
      await browser.close();
      proc.kill();
    },
  };
}

/** Waits until the studio has booted and is not busy with a file or a motion. */
export async function ready(page: Page): Promise<void> {
  await page.waitForSelector('body[data-ready="1"]:not([data-busy])', { timeout: 60_000 });
}

export async function shot(page: Page, name: string): Promise<Buffer> {
  return page.screenshot({ path: join(SHOTS, `${name}.png`) });
}

/** Runs the CLI and returns its stdout. */
export async function cli(...args: string[]): Promise<string> {
  const p = spawn(BIN, args, { stdio: ['ignore', 'pipe', 'pipe'] });
  let out = '';
  let err = '';
  p.stdout.on('data', (d) => (out += d));
  p.stderr.on('data', (d) => (err += d));
  const code: number = await new Promise((ok) => p.on('exit', ok));
  if (code !== 0) throw new Error(`actorkit ${args.join(' ')}: ${err}`);
  return out;
}

/** One studio for a test file: opened before its tests, closed after, and every test fails on a
 * console error it caused. Read `.page` inside the tests. */
export function useStudio(): { page: Page; studio: Studio } {
  const box = {} as { page: Page; studio: Studio };
  beforeAll(async () => {
    box.studio = await openStudio();
    box.page = box.studio.page;
  });
  afterAll(async () => box.studio?.stop());
  afterEach(() => {
    const errors = box.studio.errors.splice(0);
    expect(errors, 'console errors').toEqual([]);
  });
  return box;
}
