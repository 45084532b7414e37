// The core's slow work off the page (a Web Worker with its own copy of the core): reading and
// rigging a model, re-rigging, making a motion, exporting. It keeps nothing between jobs: each
// job brings the session it works on as snapshot bytes, so a cancelled worker is simply replaced.
import init, { Session, Stage } from '../../pkg/actorkit_wasm.js';
import type { Job, Reply } from './jobs';

const ready = init();
const post = (r: Reply, transfer: Transferable[] = []) => (self as unknown as Worker).postMessage(r, transfer);
const message = (e: unknown) => (e instanceof Error ? e.message : String(e));

/** Default rig options as the core writes them: a project with these needs no re-rig. */
const AS_IS = JSON.stringify({ root: null, height: null, limits: null, metric: false });

function open(job: Extract<Job, { job: 'open' }>, say: (step: string) => void): Session {
  const main = job.files.find((f) => f.name === job.name);
  if (!main) throw new Error(`${job.name}: not among the files given`);
  const rest = job.files.filter((f) => f !== main);
  const all = new Uint8Array(rest.reduce((n, f) => n + f.bytes.length, 0));
  let at = 0;
  for (const f of rest) {
    all.set(f.bytes, at);
    at += f.bytes.length;
  }
  const lengths = new Uint32Array(rest.map((f) => f.bytes.length));
  const s = Session.open_reporting(job.name, main.bytes, rest.map((f) => f.name), lengths, all, say);
  if (job.project) {
    const options = Session.project_options(job.project);
    if (options !== AS_IS) {
      say('re-rig with the project’s options');
      s.rerig(options);
    }
  }
  return s;
}

/** A scene actor's model rigged at its height, a biped's gaits made, as bytes for the page's Stage. */
function cast(job: Extract<Job, { job: 'cast' }>, say: (step: string) => void): Uint8Array {
  const stage = new Stage();
  try {
    for (const f of job.files) stage.add_file(f.name, f.bytes);
    say('rigging and making its gaits');
    return stage.member_snapshot(job.model, job.height ?? undefined);
  } finally {
    stage.free();
  }
}

/** A scene's actors animated along their schedules, as bytes for the page's Stage. */
function bodies(job: Extract<Job, { job: 'bodies' }>, say: (step: string) => void): Uint8Array {
  const stage = new Stage();
  try {
    for (const f of job.files) stage.add_file(f.name, f.bytes);
    for (const m of job.members) stage.add_member(m);
    say('animating the actors along their paths');
    stage.set_scene(job.scene);
    return stage.bodies_snapshot();
  } finally {
    stage.free();
  }
}

/** Runs one job on a session of its own; the answer and the buffers it hands over. */
function run(job: Job, say: (step: string) => void): { value: unknown; transfer: Transferable[] } {
  if (job.job === 'cast' || job.job === 'bodies') {
    const bytes = job.job === 'cast' ? cast(job, say) : bodies(job, say);
    return { value: bytes, transfer: [bytes.buffer] };
  }
  const s = job.job === 'open' ? open(job, say) : Session.restore(job.snapshot);
  try {
    switch (job.job) {
      case 'open':
      case 'rerig': {
        if (job.job === 'rerig') {
          say('rigging');
          s.rerig(job.options);
        }
        const bytes = s.snapshot();
        return { value: bytes, transfer: [bytes.buffer] };
      }
      case 'generate': {
        s.set_clips(job.project); // a spec may use them: @NAME
        say('making the motion');
        const made = JSON.parse(s.generate(job.request));
        return { value: { clip: s.clip_json(made.index), transitions: made.transitions, clamps: made.clamps }, transfer: [] };
      }
      case 'glb': {
        s.set_clips(job.project);
        say('baking and writing');
        const bytes = s.export_glb();
        return { value: bytes, transfer: [bytes.buffer] };
      }
      case 'retarget': {
        say('matching joints and posing every frame');
        const made = JSON.parse(s.retarget(job.name, job.bytes, job.map));
        return { value: { ...made, clip: s.clip_json(made.index) }, transfer: [] };
      }
      case 'bvh':
        s.set_clips(job.project);
        say('baking and writing');
        return { value: s.export_bvh(job.clip), transfer: [] };
    }
  } finally {
    s.free();
  }
}

self.onmessage = async (e: MessageEvent<Job & { id: number }>) => {
  const { id } = e.data;
  try {
    await ready;
    const { value, transfer } = run(e.data, (step) => post({ id, progress: step }));
    post({ id, ok: value }, transfer);
  } catch (err) {
    post({ id, error: message(err) });
  }
};
