// A scene's actors rigged in the worker before the scene is staged: a model's rig and a biped's
// gaits take a third of a second and more, too long for the page; and when many actors' bodies
// are to be made at once (a scene opened), they are animated there too. The Stage then stages
// at once.
import type { SceneFile, SceneMode } from './mode';
import { Cancelled } from '../work/jobs';
import { nextTask } from '../dom';

/** Scenes whose models (bodies) went to the worker once: if still missing after, the Stage makes them. */
const tried = new WeakMap<SceneMode, string>();
const triedBodies = new WeakMap<SceneMode, string>();

/** Actor-frames the page animates itself (about 30 ms); more go to the worker. */
const BODIES_ON_PAGE = 2400;

/**
 * When the scene names models the Stage has not rigged yet, has the worker rig them, then calls
 * `then` (which stages the scene); returns whether it did. A failure says why; nothing changes.
 */
export function castFirst(mode: SceneMode, next: SceneFile, then: () => void): boolean {
  const text = JSON.stringify(next);
  let missing: [string, number | null][];
  try {
    missing = next.actors.length ? JSON.parse(mode.stage.missing(text)) : [];
  } catch {
    return false; // a scene the core cannot read: staging says why
  }
  if (!missing.length || tried.get(mode) === text) return false;
  tried.set(mode, text);
  const files = mode.files;
  mode.staging = Promise.all(
    missing.map(async ([model, height]) => {
      const bytes = await mode.jobs.run<Uint8Array>(`Rigging ${model} for the scene`, { job: 'cast', files, model, height });
      mode.stage.add_member(bytes);
      mode.members.set(`${model}@${height}`, bytes); // for the worker's bodies
    }),
  )
    .then(async () => {
      tried.delete(mode);
      await busyTask();
      return staged(mode, then);
    })
    .catch((e) => failed(mode, e));
  return true;
}

/** Runs `then` (it stages the scene, and may hand more work to the worker: the bodies) and
 * settles when that is done too, so whoever waits for `mode.staging` waits for the scene. The
 * page stays busy until then. */
function staged(mode: SceneMode, then: () => void): Promise<void> {
  const before = mode.staging;
  try {
    then();
  } finally {
    if (!mode.jobs.busy) delete document.body.dataset.busy;
  }
  return mode.staging !== before ? mode.staging : Promise.resolve();
}

/** Lets the page draw and answer input between taking the worker's results and staging with
 * them (each is tens of milliseconds), busy meanwhile. */
function busyTask(): Promise<void> {
  document.body.dataset.busy = '1';
  return nextTask();
}

function failed(mode: SceneMode, e: unknown): void {
  mode.onToast(e instanceof Cancelled ? `${e.message}: the scene is as it was` : e instanceof Error ? e.message : String(e), e instanceof Cancelled);
}

/**
 * When staging the scene would animate many actor-frames (a scene opened, many actors changed),
 * has the worker animate them, then calls `then`; returns whether it did.
 */
export function bodiesFirst(mode: SceneMode, next: SceneFile, then: () => void): boolean {
  const text = JSON.stringify(next);
  if (!next.actors.length || triedBodies.get(mode) === text || mode.stage.unmade(text) <= BODIES_ON_PAGE) return false;
  triedBodies.set(mode, text);
  const job = { job: 'bodies' as const, members: [...mode.members.values()], files: mode.files, scene: text };
  mode.staging = mode.jobs
    .run<Uint8Array>(`Animating ${next.actors.length} actors`, job)
    .then(async (bytes) => {
      mode.stage.add_bodies(bytes);
      triedBodies.delete(mode);
      await busyTask();
      return staged(mode, then);
    })
    .catch((e) => failed(mode, e));
  return true;
}
