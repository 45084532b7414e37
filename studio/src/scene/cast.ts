// A scene's actors rigged in the worker before the scene is staged: a model's rig and a biped's
// gaits take a third of a second and more, too long for the page. The Stage then stages at once.
import type { SceneFile, SceneMode } from '../scene';
import { Cancelled } from '../work/jobs';

/** Scenes whose models went to the worker once: if they are still missing after, the Stage rigs them. */
const tried = new WeakMap<SceneMode, string>();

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
    }),
  )
    .then(() => {
      then();
      tried.delete(mode);
    })
    .catch((e) => void mode.onToast(e instanceof Cancelled ? `${e.message}: the scene is as it was` : e instanceof Error ? e.message : String(e), e instanceof Cancelled));
  return true;
}
