// Scene and Control modes' controls: exports of the scene (CSV, video, scene JSON), a new scene,
// actors, path points, holds, measuring, labels, witness cameras, props, recording, playback,
// the scrub bar, line of sight and the views, and live control's key releases. Each edits the
// scene through `SceneMode.edit` (undoable) or asks the core's Stage.
import type { App } from '../main';
import { $, msg } from '../dom';
import { isModel } from '../core';
import { EMPTY_SCENE } from './mode';

export function wireScene(app: App): void {
  const click = (id: string, f: () => void) => ($(id).onclick = f);
  click('export-csv', () => {
    try {
      app.download(app.scenes.stage.report(0.05), 'scene.csv', 'text/csv');
    } catch (e) {
      app.toast(msg(e));
    }
  });
  click('export-video', () => {
    if (!app.scenes.scene.actors.length) return app.toast('add an actor first');
    app.scenes.recordVideo((b, name) => app.download(b, name, 'video/webm'));
  });
  click('save-scene', () => app.download(JSON.stringify(app.scenes.scene, null, 2), 'scene.json', 'application/json'));
  click('new-scene', () => {
    app.scenes.stopLive();
    app.scenes.set(structuredClone(EMPTY_SCENE));
    app.scenes.frame();
    app.renderHistory();
  });
  const sc = app.scenes;
  click('add-actor', () => sc.setTool('place-actor'));
  click('remove-actor', () => {
    if (!sc.scene.actors.length) return;
    sc.edit((s) => s.actors.splice(sc.actor, 1));
    app.renderHistory();
  });
  $<HTMLInputElement>('actor-name').onchange = (e) => {
    const name = (e.target as HTMLInputElement).value.trim();
    if (name) sc.edit((s) => (s.actors[sc.actor].name = name));
  };
  $<HTMLInputElement>('actor-heading').onchange = (e) => sc.edit((s) => (s.actors[sc.actor].heading = Number((e.target as HTMLInputElement).value) || 0));
  click('add-point', () => sc.setTool(sc.tool === 'add-point' ? 'none' : 'add-point'));
  click('delete-point', () => sc.deletePoint());
  click('hold-point', () => sc.addHold());
  click('measure', () => sc.setTool(sc.tool === 'measure' ? 'none' : 'measure'));
  click('add-label', () => sc.setTool('label'));
  click('add-camera', () => {
    const p = app.view.camera.position;
    const t = app.view.controls.target;
    const r = (v: number) => Math.round(v * 100) / 100;
    sc.edit((s) => s.cameras.push({ name: `camera ${s.cameras.length + 1}`, position: [r(p.x), r(p.y), r(p.z)], look_at: [r(t.x), r(t.y), r(t.z)], fov: Math.round(app.view.camera.fov) }));
  });
  click('add-prop', () => {
    const t = app.view.controls.target;
    sc.edit((s) => s.props.push({ name: `box ${s.props.length + 1}`, box: [1, 1, 1], position: [Math.round(t.x * 10) / 10, 0.5, Math.round(t.z * 10) / 10] }));
    sc.prop = sc.scene.props.length - 1;
    sc.rebuild();
  });
  $<HTMLInputElement>('prop-input').onchange = async (e) => {
    const input = e.target as HTMLInputElement;
    const files = await Promise.all([...(input.files ?? [])].map(async (f) => ({ name: f.name, bytes: new Uint8Array(await f.arrayBuffer()) })));
    input.value = '';
    const main = files.find((f) => isModel(f.name));
    if (!main) return app.toast('no model file among them (3DS, OBJ, glTF, GLB)');
    files.forEach((f) => sc.addFile(f.name, f.bytes));
    const t = app.view.controls.target;
    sc.edit((s) => s.props.push({ name: main.name.replace(/\.[^.]+$/, ''), file: main.name, position: [Math.round(t.x * 10) / 10, 0, Math.round(t.z * 10) / 10] }));
  };
  click('remove-prop', () => {
    if (sc.prop < 0) return app.toast('select a prop first');
    sc.edit((s) => s.props.splice(sc.prop, 1));
    sc.prop = -1;
    sc.rebuild();
  });
  click('record', () => sc.toggleRecord());
  click('scene-play', () => sc.play());
  $<HTMLInputElement>('scene-scrub').oninput = (e) => {
    sc.t = Number((e.target as HTMLInputElement).value);
    sc.show();
  };
  ['los-from', 'los-to'].forEach((id) => ($(id).onchange = () => (sc.renderPanels(), sc.show())));
  $('view-select').onchange = () => sc.show();
  window.addEventListener('keyup', (e) => {
    if (app.mode === 'control' && sc.key(e, false)) e.preventDefault();
  });
}
