// The page's side of the worker (work/worker.ts): jobs go out as messages and come back as
// promises; their steps are shown after a moment, and Cancel replaces the worker.
import type { ModelFiles } from '../core';

export type Job =
  | { job: 'open'; name: string; files: ModelFiles['files']; project?: string }
  | { job: 'rerig'; snapshot: Uint8Array; options: string }
  | { job: 'generate'; snapshot: Uint8Array; request: string; project: string }
  | { job: 'glb'; snapshot: Uint8Array; project: string }
  | { job: 'bvh'; snapshot: Uint8Array; project: string; clip: number }
  | { job: 'cast'; files: ModelFiles['files']; model: string; height: number | null }
  | { job: 'retarget'; snapshot: Uint8Array; name: string; bytes: Uint8Array; map: string }
  | { job: 'bodies'; members: Uint8Array[]; files: ModelFiles['files']; scene: string };

export type Reply = { id: number; progress: string } | { id: number; ok: unknown } | { id: number; error: string };

/** A job given up by Cancel: nothing it would have changed is changed. */
export class Cancelled extends Error {
  constructor(what: string) {
    super(`${what}: cancelled`);
  }
}

/** Work shorter than this shows no progress (it would only flicker). */
export const SHOW_AFTER_MS = 300;

interface Pending {
  label: string;
  step: string;
  ok: (v: unknown) => void;
  fail: (e: Error) => void;
}

export class Jobs {
  private worker = Jobs.spawn();
  private next = 1;
  private pending = new Map<number, Pending>();
  private showTimer = 0;
  /** How long a job runs before its progress shows (ms). */
  showAfterMs = SHOW_AFTER_MS;
  /** Called with what is under way ("Rigging x.3ds: contacts"), or null when nothing is. */
  onProgress: (text: string | null) => void = () => {};

  private static spawn(): Worker {
    return new Worker(new URL('./worker.ts', import.meta.url), { type: 'module' });
  }

  get busy(): boolean {
    return this.pending.size > 0;
  }

  /** Runs a job; `label` says what it is to the user. Rejects with the core's message, or Cancelled. */
  run<T>(label: string, job: Job, transfer: Transferable[] = []): Promise<T> {
    const id = this.next++;
    this.listen();
    const done = new Promise<T>((ok, fail) => this.pending.set(id, { label, step: '', ok: ok as (v: unknown) => void, fail }));
    this.worker.postMessage({ ...job, id }, transfer);
    document.body.dataset.busy = '1';
    window.clearTimeout(this.showTimer);
    this.showTimer = window.setTimeout(() => this.show(), this.showAfterMs);
    return done;
  }

  /** Gives up every job under way: the worker is stopped and a fresh one started. */
  cancel(): void {
    this.worker.terminate();
    this.worker = Jobs.spawn();
    const gone = [...this.pending.values()];
    this.pending.clear();
    this.settle();
    gone.forEach((p) => p.fail(new Cancelled(p.label)));
  }

  private listen(): void {
    this.worker.onmessage = (e: MessageEvent<Reply>) => {
      const r = e.data;
      const p = this.pending.get(r.id);
      if (!p) return;
      if ('progress' in r) {
        p.step = r.progress;
        if (document.body.dataset.working) this.show();
        return;
      }
      this.pending.delete(r.id);
      this.settle();
      if ('error' in r) p.fail(new Error(r.error));
      else p.ok(r.ok);
    };
  }

  private show(): void {
    const p = [...this.pending.values()][0];
    if (!p) return;
    document.body.dataset.working = '1';
    this.onProgress(p.step ? `${p.label}: ${p.step}…` : `${p.label}…`);
  }

  private settle(): void {
    if (this.pending.size) {
      if (document.body.dataset.working) this.show();
      return;
    }
    window.clearTimeout(this.showTimer);
    delete document.body.dataset.busy;
    delete document.body.dataset.working;
    this.onProgress(null);
  }
}
