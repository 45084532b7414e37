// The page's controls: opening models (picker and drop), undo and redo, exports, the mode menu,
// Edit mode's buttons, fields and toggles, and the keyboard; Scene and Control modes' controls
// are wired by `scene/controls`. Each calls the App, which calls the core.
import type { App } from '../main';
import { $, msg } from '../dom';
import { wireScene } from '../scene/controls';
import * as work from './work';
import type { View } from '../view';

/** Wires every control of the page to the app: files, pose, clips, motion, rig and keyboard. */
export function wire(app: App): void {
  wireFiles(app);
  wireScene(app);
  wirePose(app);
  wireClips(app);
  wireMotion(app);
  wireRig(app);
  wireKeys(app);
}

const click = (id: string, f: () => void) => ($(id).onclick = f);

/** Opening and dropping files, undo, exports, the mode, help. */
function wireFiles(app: App): void {
  $<HTMLInputElement>('model-input').onchange = (e) => {
    const input = e.target as HTMLInputElement;
    if (input.files?.length) app.openFiles(input.files).finally(() => (input.value = ''));
  };
  const vp = $('viewport');
  vp.ondragover = (e) => e.preventDefault();
  vp.ondrop = (e) => {
    e.preventDefault();
    if (e.dataTransfer?.files.length) app.openFiles(e.dataTransfer.files);
  };
  click('new', () => app.newSession());
  click('undo', () => app.undo());
  click('redo', () => app.redo());
  click('export-glb', () => {
    if (app.mode === 'edit') return void work.exportClips(app, 'glb');
    try {
      app.download(app.scenes.stage.glb() as BlobPart, 'scene.glb', 'model/gltf-binary');
    } catch (e) {
      app.toast(msg(e));
    }
  });
  $<HTMLSelectElement>('mode').onchange = (e) => app.setMode((e.target as HTMLSelectElement).value as App['mode']);
  click('export-bvh', () => work.exportClips(app, 'bvh'));
  click('work-cancel', () => app.jobs.cancel());
  click('retarget-again', () => work.retargetAgain(app));
  click('export-project', () => app.download(JSON.stringify(JSON.parse(app.session.project()), null, 1), `${app.base()}.actorkit.json`, 'application/json'));
  click('help', () => ($('help-overlay').hidden = !$('help-overlay').hidden));
  click('help-close', () => ($('help-overlay').hidden = true));
  click('frame-all', () => app.view.frameAll());
}

/** Keys, stepping, and the pose's copy, paste, mirror and root. */
function wirePose(app: App): void {
  click('insert-key', () => app.insertKey());
  click('delete-key', () => app.deleteKey());
  click('play', () => app.play());
  click('step', () => app.setFrame(app.frame + 1));
  click('step-back', () => app.setFrame(app.frame - 1));
  click('first', () => app.setFrame(0));
  click('copy-pose', () => (app.clipboard = structuredClone(app.editPose)));
  click('paste-pose', () => {
    if (!app.clipboard) return app.toast('nothing copied yet');
    app.editPose = structuredClone(app.clipboard);
    app.poseDirty = true;
    app.showPose();
    app.renderPose();
    $('pose-note').textContent = 'pose pasted: press I to key it';
  });
  click('mirror-pose', () => {
    app.editPose = JSON.parse(app.session.mirror_pose(JSON.stringify(app.editPose)));
    app.poseDirty = true;
    app.showPose();
    app.renderPose();
    $('pose-note').textContent = 'pose mirrored: press I to key it';
  });
  ['root-x', 'root-y', 'root-z'].forEach((id, k) => ($<HTMLInputElement>(id).onchange = (e) => app.setRoot(k, Number((e.target as HTMLInputElement).value))));
  $<HTMLInputElement>('scrub').oninput = (e) => app.setFrame(Number((e.target as HTMLInputElement).value));
  $<HTMLInputElement>('frame-input').onchange = (e) => app.setFrame(Number((e.target as HTMLInputElement).value));
}

/** The clip menu, its length, rate and interpolation. */
function wireClips(app: App): void {
  $<HTMLInputElement>('end-frame').onchange = (e) => {
    app.end = Math.max(1, app.current().last_frame, Math.round(Number((e.target as HTMLInputElement).value)) || 60);
    app.renderTimeline();
    app.autosave();
  };
  $<HTMLSelectElement>('clip').onchange = (e) => {
    app.clip = Number((e.target as HTMLSelectElement).value);
    app.end = Math.max(60, app.current().last_frame);
    app.setFrame(0);
    app.changed();
  };
  click('new-clip', () => {
    if (app.edit(() => (app.clip = app.session.add_clip(`clip ${app.clips().length + 1}`, app.current().fps)))) app.setFrame(0);
  });
  click('delete-clip', () => {
    if (app.clips().length === 1) return app.toast('the last clip stays (make a new one first)');
    if (app.edit(() => (app.session.remove_clip(app.clip), (app.clip = Math.max(0, app.clip - 1))))) app.setFrame(0);
  });
  $<HTMLSelectElement>('interp').onchange = (e) => {
    if (app.edit(() => app.session.set_interp(app.clip, (e.target as HTMLSelectElement).value))) app.setFrame(app.frame);
  };
  $<HTMLInputElement>('fps').onchange = (e) => app.edit(() => app.session.set_fps(app.clip, Number((e.target as HTMLInputElement).value)));
}

/** Generating gaits, blends and sequences; amplitude and in-betweens. */
function wireMotion(app: App): void {
  click('generate', () => app.generate($<HTMLSelectElement>('gait').value));
  // The blend menus are filled with the rig's motions when a rig loads (panels).
  const blendSpec = () => {
    const w = Number($<HTMLInputElement>('blend-w').value);
    return `${$<HTMLSelectElement>('blend-a').value}:${w}+${$<HTMLSelectElement>('blend-b').value}:${100 - w}`;
  };
  const showBlend = () => ($('blend-label').textContent = blendSpec().replace(/:(\d+)/g, ' $1%').replace('+', ' + '));
  ['blend-a', 'blend-b', 'blend-w'].forEach((id) => ($(id).oninput = showBlend));
  showBlend();
  click('blend', () => app.generate(blendSpec()));
  click('generate-sequence', () => app.generate($<HTMLInputElement>('sequence').value));
  click('amplitude', () => {
    let clamps: unknown[] = [];
    const what = $<HTMLSelectElement>('amp-what').value;
    const t = Number($<HTMLInputElement>('amp-t').value);
    if (app.edit(() => (clamps = JSON.parse(app.session.amplitude(app.clip, what, t))))) {
      $('motion-note').textContent = `amplitude ${what} × ${t}: ${clamps.length} values clamped into the limits`;
      app.setFrame(app.frame);
    }
  });
  click('set-inbetweens', () => {
    const n = Math.max(0, Math.round(Number($<HTMLInputElement>('inbetweens').value)));
    if (app.edit(() => app.session.set_inbetweens(app.clip, n))) app.setFrame(app.frame);
  });
}

/** Rigging again (root, height, limits, units) and what the view shows. */
function wireRig(app: App): void {
  let limits: unknown = null;
  $<HTMLInputElement>('rig-limits').onchange = async (e) => {
    const f = (e.target as HTMLInputElement).files?.[0];
    if (!f) return;
    try {
      limits = JSON.parse(await f.text());
      $('rig-limits-name').textContent = f.name;
    } catch (err) {
      app.toast(`${f.name}: ${msg(err)}`);
    }
  };
  click('unit-fix', () => rerig({ root: $<HTMLSelectElement>('rig-root').value || null, height: null, limits, metric: true }));
  click('rerig', () => {
    const height = Number($<HTMLInputElement>('rig-height').value) || null;
    rerig({ root: $<HTMLSelectElement>('rig-root').value || null, height, limits });
  });
  const rerig = (opts: object) => work.rerig(app, opts);
  const toggle = (id: string, key: keyof View['toggles']) =>
    ($<HTMLInputElement>(id).onchange = (e) => {
      app.view.toggles[key] = (e.target as HTMLInputElement).checked;
      app.view.applyToggles();
      app.showPose();
    });
  toggle('show-loops', 'loops');
  toggle('show-joints', 'joints');
  toggle('show-bones', 'bones');
  toggle('show-frames', 'frames');
  toggle('show-accessories', 'accessories');
  toggle('show-onion', 'onion');
  toggle('camera-follows', 'follow');
}

/** The keyboard: Control mode's keys first, then Scene mode's and Edit mode's shortcuts. */
function wireKeys(app: App): void {
  const sc = app.scenes;
  window.addEventListener('keydown', (e) => {
    // Typing into a field keeps its keys; a number box only needs digits, signs and arrows, so
    // letter shortcuts (I after typing an angle) still work from it.
    const t = e.target as HTMLInputElement;
    const typing = t.tagName === 'TEXTAREA' || (t.tagName === 'INPUT' && !['range', 'checkbox', 'number', 'file'].includes(t.type));
    const numberKey = t.type === 'number' && !/^[a-zA-Z?]$/.test(e.key);
    if (typing || numberKey || (t.tagName === 'SELECT' && !e.ctrlKey)) return;
    const k = e.key;
    const ctrl = e.ctrlKey || e.metaKey;
    if (app.mode === 'control' && !ctrl && sc.key(e, true)) return e.preventDefault();
    if (app.mode !== 'edit' && !ctrl) {
      if (k === ' ') sc.play();
      else if (k === 'Escape') sc.setTool('none');
      else if ((k === 'Delete' || k === 'Backspace') && app.mode === 'scene') sc.deletePoint();
      else if (k === '?') $('help').click();
      else return;
      return e.preventDefault();
    }
    if (ctrl && k.toLowerCase() === 'z') (e.shiftKey ? app.redo() : app.undo());
    else if (ctrl && k.toLowerCase() === 'y') app.redo();
    else if (ctrl && k.toLowerCase() === 'c') $('copy-pose').click();
    else if (ctrl && k.toLowerCase() === 'v') $('paste-pose').click();
    else if (ctrl) return;
    else if (k === ' ') app.play();
    else if (k === 'ArrowRight') app.setFrame(app.frame + 1);
    else if (k === 'ArrowLeft') app.setFrame(app.frame - 1);
    else if (k === 'Home') app.setFrame(0);
    else if (k === 'i' || k === 'I') app.insertKey();
    else if (k === 'Delete' || k === 'Backspace') app.deleteKey();
    else if (k === 'm' || k === 'M') $('mirror-pose').click();
    else if (k === 'f' || k === 'F') app.view.frameAll();
    else if (k === 'o' || k === 'O') $('show-onion').click();
    else if (k === '?') $('help').click();
    else if (k === 'Escape') $('help-overlay').hidden = true;
    else return;
    e.preventDefault();
  });
}
