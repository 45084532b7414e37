// Control mode and recording: live control from the keyboard (the core's controller, stepped
// as the clock runs), key presses as commands, and recording the commands into the scene.
import type { SceneMode } from './mode';
import { $ } from '../dom';
import { fmt, place } from './draw';
import { locomotionNumbers } from '../core';

export function startLive(sm: SceneMode): void {
  if (!sm.scene.actors.length) return void (sm.live = null);
  sm.live = { actor: sm.actor, commands: [], t0: performance.now(), recording: false, last: null, held: new Set() };
  $('record').textContent = 'Record';
  cancelAnimationFrame(sm.frameReq);
  const tick = () => {
    if (!sm.live || sm.mode !== 'control') return;
    sm.stepLive();
    sm.frameReq = requestAnimationFrame(tick);
  };
  sm.frameReq = requestAnimationFrame(tick);
}

export function stopLive(sm: SceneMode): void {
  cancelAnimationFrame(sm.frameReq);
  sm.live = null;
}

export function liveStep(sm: SceneMode): number {
  return Math.floor(((performance.now() - sm.live!.t0) / 1000) * locomotionNumbers().live_hz);
}

export function stepLive(sm: SceneMode): void {
  const l = sm.live!;
  const seconds = (performance.now() - l.t0) / 1000;
  const r = JSON.parse(sm.stage.live(l.actor, JSON.stringify(l.commands), seconds));
  l.last = r;
  place(sm.groups[l.actor], new Float32Array(r.matrices));
  // The others play their schedules on the same clock.
  sm.t = Math.min(seconds, sm.stage.end);
  sm.scene.actors.forEach((_, a) => a !== l.actor && place(sm.groups[a], sm.stage.matrices(a, sm.t)));
  sm.renderClock();
  // The live clock runs past the scene's end: the counter and the bar follow it.
  $('scene-clock').textContent = seconds.toFixed(2);
  $('scene-frame').textContent = String(Math.round(seconds * sm.scene.fps));
  $('scene-end').textContent = String(Math.round(Math.max(seconds, sm.stage.end) * sm.scene.fps));
  const scrub = $<HTMLInputElement>('scene-scrub');
  scrub.max = String(Math.max(seconds, sm.stage.end) || 1);
  scrub.value = String(seconds);
  sm.view.invalidate();
}

export function command(sm: SceneMode, c: string): void {
  const l = sm.live;
  if (!l) return;
  const step = sm.liveStep();
  const last = l.commands[l.commands.length - 1];
  // Two commands in one step: the later one wins, as the controller reads them in order.
  if (last && last.step > step) return;
  l.commands.push({ step, command: c });
}

export function key(sm: SceneMode, e: KeyboardEvent, down: boolean): boolean {
  if (sm.mode !== 'control' || !sm.live) return false;
  const k = e.key.length === 1 ? e.key.toLowerCase() : e.key;
  const held = sm.live.held;
  const was = held.has(k);
  if (down) held.add(k);
  else held.delete(k);
  if (down && was && k !== 'Shift') return ['w', 'a', 'd', 's', 'ArrowUp', 'ArrowLeft', 'ArrowRight', 'ArrowDown', ' ', 'm'].includes(k);
  const forward = held.has('w') || held.has('ArrowUp');
  const go = () => sm.command(held.has('Shift') ? 'run' : 'walk');
  switch (k) {
    case 'w':
    case 'ArrowUp':
      if (down) go();
      else if (!forward) sm.command('stop');
      return true;
    case 'Shift':
      if (forward) go();
      return true;
    case 'a':
    case 'ArrowLeft':
      sm.command(down ? 'turn-left' : held.has('d') || held.has('ArrowRight') ? 'turn-right' : 'straight');
      return true;
    case 'd':
    case 'ArrowRight':
      sm.command(down ? 'turn-right' : held.has('a') || held.has('ArrowLeft') ? 'turn-left' : 'straight');
      return true;
    case 's':
    case 'ArrowDown':
      if (down) sm.command('stop');
      return true;
    case ' ':
      if (down) sm.command('jump');
      return true;
    case 'm':
      if (down) sm.command('mark-time');
      return true;
    case 'Tab':
      if (down) sm.selectActor((sm.actor + 1) % sm.scene.actors.length);
      return true;
  }
  return false;
}

export function toggleRecord(sm: SceneMode): void {
  if (!sm.live) return;
  if (!sm.live.recording) {
    sm.startLive();
    sm.live!.recording = true;
    $('record').textContent = 'Stop recording';
    $('live-note').textContent = 'recording: drive with the keys';
    return;
  }
  const { actor, commands } = sm.live;
  const end = sm.live.last;
  const start = [...sm.stage.live_start(actor)] as [number, number];
  const ok = sm.edit((s) => {
    const a = s.actors[actor];
    delete a.path;
    a.input = commands.length ? commands : [{ step: 0, command: 'stop' }];
    a.start = start;
  });
  $('record').textContent = 'Record';
  $('live-note').textContent = ok ? `recorded ${commands.length} commands; they replay in Scene mode${end ? ` (ended at ${fmt(end)})` : ''}` : '';
  $('live-note').dataset.end = end ? JSON.stringify([end.x, end.y, end.z]) : '';
  sm.startLive();
}

export async function recordVideo(sm: SceneMode, download: (b: Blob, name: string) => void): Promise<void> {
  const gl = sm.view.renderer.domElement;
  const c = Object.assign(document.createElement('canvas'), { width: gl.width, height: gl.height });
  const g = c.getContext('2d')!;
  const stream = c.captureStream(30);
  const type = MediaRecorder.isTypeSupported('video/webm;codecs=vp9') ? 'video/webm;codecs=vp9' : 'video/webm';
  const rec = new MediaRecorder(stream, { mimeType: type });
  const chunks: Blob[] = [];
  rec.ondataavailable = (e) => e.data.size && chunks.push(e.data);
  const done = new Promise<void>((ok) => (rec.onstop = () => ok()));
  rec.start(250);
  document.body.dataset.busy = '1';
  const t0 = performance.now();
  const end = sm.stage.end;
  await new Promise<void>((finish) => {
    const frame = () => {
      sm.t = Math.min(end, (performance.now() - t0) / 1000);
      sm.show();
      sm.view.renderer.render(sm.view.scene, sm.view.camera);
      g.drawImage(gl, 0, 0);
      const fps = sm.scene.fps;
      const text = `t = ${sm.t.toFixed(2)} s   frame ${Math.round(sm.t * fps)}`;
      g.font = `${Math.round(c.height / 24)}px monospace`;
      g.fillStyle = 'rgba(0,0,0,0.6)';
      g.fillRect(10, 10, g.measureText(text).width + 20, c.height / 24 + 16);
      g.fillStyle = '#ffffff';
      g.fillText(text, 20, 10 + c.height / 24 + 2);
      if (sm.t >= end) return finish();
      requestAnimationFrame(frame);
    };
    requestAnimationFrame(frame);
  });
  rec.stop();
  await done;
  delete document.body.dataset.busy;
  download(new Blob(chunks, { type: 'video/webm' }), 'scene.webm');
}
