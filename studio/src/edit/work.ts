// Edit mode's slow work, done by the worker (work/worker.ts) while the page stays live: opening
// a model, re-rigging, making a motion, exporting. Each rig made is kept (by its options), so
// undo and redo across a re-rig swap rigs at once instead of rigging again.
import { Session, type ModelFiles } from '../core';
import { Cancelled } from '../work/jobs';
import { $, msg } from '../dom';
import type { App } from '../main';

/** Rigs kept per model: enough for a few re-rigs back and forth. */
const KEPT_RIGS = 8;

/** The current rig as snapshot bytes (kept, so a job or an undo can come back to it). */
export function currentRig(app: App): Uint8Array {
  const key = app.session.options();
  let bytes = app.rigs.get(key);
  if (!bytes) keepRig(app, key, (bytes = app.session.snapshot()));
  return bytes;
}

function keepRig(app: App, key: string, bytes: Uint8Array): void {
  app.rigs.delete(key);
  app.rigs.set(key, bytes);
  while (app.rigs.size > KEPT_RIGS) app.rigs.delete(app.rigs.keys().next().value!);
}

/**
 * Puts a project's clips on the session, on the rig its options name: this one, or one made
 * before (undo across a re-rig). Returns false when that rig is not made yet (see `loadProject`).
 */
export function applyProject(app: App, text: string): boolean {
  const key = Session.project_options(text);
  if (key !== app.session.options()) {
    const bytes = app.rigs.get(key);
    if (!bytes) return false;
    const next = Session.restore(bytes);
    app.session.free();
    app.session = next;
  }
  app.session.set_clips(text);
  return true;
}

/** [`applyProject`], rigging in the worker first when the project's options need a rig not made yet. */
export async function loadProject(app: App, text: string): Promise<void> {
  if (applyProject(app, text)) return;
  const options = Session.project_options(text);
  const bytes = await app.jobs.run<Uint8Array>(`Rigging ${app.session.file}`, { job: 'rerig', snapshot: currentRig(app), options });
  keepRig(app, options, bytes);
  if (!applyProject(app, text)) throw new Error('the project’s rig options did not give its rig');
}

/** Reads and rigs model files in the worker: a session for them (with a project's clips). */
export async function openModel(app: App, m: ModelFiles, project?: string): Promise<Session> {
  const bytes = await app.jobs.run<Uint8Array>(`Rigging ${m.name}`, { job: 'open', name: m.name, files: m.files, project });
  const s = Session.restore(bytes);
  if (project) s.set_clips(project);
  await nextTask(); // the page paints between taking the rig and drawing it
  return s;
}

/** Re-rigs with other options, as one undoable edit; clips whose joints are gone are dropped. */
export async function rerig(app: App, opts: object): Promise<void> {
  const session = app.session;
  const before = app.snapshot();
  const snapshot = currentRig(app);
  try {
    const bytes = await app.jobs.run<Uint8Array>(`Re-rigging ${session.file}`, { job: 'rerig', snapshot, options: JSON.stringify(opts) });
    if (app.session !== session) return; // another model was opened meanwhile
    const dropped: string[] = JSON.parse(session.adopt(bytes));
    keepRig(app, session.options(), bytes);
    app.history.push(before);
    app.afterRigChange();
    app.ensureClip();
    app.setFrame(app.frame);
    app.changed();
    app.toast(dropped.length ? `${dropped.join('; ')} (Undo brings them back)` : 're-rigged', !dropped.length);
  } catch (e) {
    say(app, e);
  }
}

/** A clip made in the worker (project JSON) added as one undoable edit and shown from its start. */
function takeClip(app: App, clip: string): boolean {
  let index = 0;
  if (!app.edit(() => (index = app.session.add_clip_json(clip)))) return false;
  app.clip = index;
  app.end = app.current().last_frame;
  app.setFrame(0);
  app.changed();
  return true;
}

/** Makes a motion (a gait, a sequence, a blend) as a new clip, one undoable edit. */
export async function generate(app: App, spec: string): Promise<void> {
  const session = app.session;
  const request = JSON.stringify({ spec, seconds: Number($<HTMLInputElement>('gait-seconds').value) || 6, fps: app.current().fps });
  try {
    const made = await app.jobs.run<{ clip: string; transitions: unknown[]; clamps: unknown[] }>(`Making ${spec}`, { job: 'generate', snapshot: currentRig(app), request, project: app.session.project() });
    if (app.session !== session || !takeClip(app, made.clip)) return;
    $('motion-note').textContent = `${spec}: ${app.current().keys.length} keys, ${made.transitions.length} transitions, ${made.clamps.length} clamps`;
  } catch (e) {
    say(app, e);
  }
}

/** What a retarget matched and measured (the core's answer). */
interface Retargeted {
  clip: string;
  frames: [number, number];
  skipped_t_pose: boolean;
  matched: [string, string][];
  left_out: string[];
  clamps: number;
}

/** A motion capture (BVH) put on this rig as a new clip, one undoable edit; the note says what
 * was matched with what. */
export async function retarget(app: App, file: { name: string; bytes: Uint8Array }, map: Record<string, string> = {}): Promise<void> {
  const session = app.session;
  try {
    const job = { job: 'retarget' as const, snapshot: currentRig(app), name: file.name, bytes: file.bytes, map: JSON.stringify(map) };
    const r = await app.jobs.run<Retargeted>(`Retargeting ${file.name}`, job);
    if (app.session !== session || !takeClip(app, r.clip)) return;
    const pairs = r.matched.map(([rig, cap]) => `${rig} ← ${cap}`).join(', ');
    const tpose = r.skipped_t_pose ? ' (its T-pose frame 0 left out)' : '';
    $('motion-note').textContent = `${file.name}: frames ${r.frames[0]}…${r.frames[1]}${tpose}; matched ${pairs}; ${r.left_out.length} of its joints left out; ${r.clamps} values clamped into the limits`;
    app.toast(`${file.name}: retargeted onto ${session.file} (${r.matched.length} joints matched)`, true);
    // The mapping, to change and retarget again.
    app.capture = file;
    $('capture-box').hidden = false;
    $<HTMLTextAreaElement>('capture-map').value = JSON.stringify(Object.fromEntries(r.matched), null, 1);
  } catch (e) {
    say(app, e);
  }
}

/** The last capture again, with the mapping as the user has edited it. */
export function retargetAgain(app: App): Promise<void> | void {
  if (!app.capture) return app.toast('open a capture (.bvh) first');
  let map: Record<string, string>;
  try {
    map = JSON.parse($<HTMLTextAreaElement>('capture-map').value);
  } catch (e) {
    return app.toast(`the mapping is not JSON: ${msg(e)}`);
  }
  return retarget(app, app.capture, map);
}

/** The actor with every clip as a glb, or the current clip as BVH, written in the worker. */
export async function exportClips(app: App, as: 'glb' | 'bvh'): Promise<void> {
  const job = { snapshot: currentRig(app), project: app.session.project() };
  try {
    if (as === 'glb') {
      const bytes = await app.jobs.run<Uint8Array>('Writing the glb', { job: 'glb', ...job });
      app.download(bytes as BlobPart, `${app.base()}.glb`, 'model/gltf-binary');
    } else {
      const text = await app.jobs.run<string>('Writing the BVH', { job: 'bvh', clip: app.clip, ...job });
      app.download(text, `${app.base()}-${app.current().name}.bvh`, 'text/plain');
    }
  } catch (e) {
    say(app, e);
  }
}

const nextTask = () => new Promise((ok) => setTimeout(ok, 0));

/** A job's failure as a toast; a cancelled job says so quietly (nothing changed). */
export function say(app: App, e: unknown): void {
  app.toast(e instanceof Cancelled ? `${msg(e)}: nothing changed` : msg(e), e instanceof Cancelled);
}
