// Scene mode's panels: the actor and prop editors, the point table with the core's schedule and
// warnings, the timeline tracks and the choice lists, drawn from the SceneMode's state.
import type { PathPoint, SceneMode, SceneProp } from './mode';
import { $, round } from '../dom';
import { locomotionNumbers } from '../core';
import * as THREE from 'three';
import { fmt } from './draw';

/** Each action's colour on the timeline tracks. */
const ACTION_COLOR: Record<string, string> = { walk: '#5b9bd5', run: '#e07040', trot: '#d09040', gallop: '#e05050', wave: '#60b0a0', 'mark-time': '#c0b040', stand: '#808890', jump: '#b060c0', clip: '#40a060' };

export function renderPanels(sm: SceneMode): void {
  const list = $('actor-list');
  list.replaceChildren(
    ...sm.scene.actors.map((a, i) => {
      const li = document.createElement('li');
      const span = Object.assign(document.createElement('span'), { textContent: `${a.name} · ${a.model}${a.input ? ' · recorded input' : ''}` });
      span.className = i === sm.actor ? 'selected' : '';
      span.setAttribute('data-testid', `actor-${a.name}`);
      span.onclick = () => sm.selectActor(i);
      li.appendChild(span);
      return li;
    }),
  );
  const a = sm.scene.actors[sm.actor];
  $<HTMLInputElement>('actor-name').value = a?.name ?? '';
  $<HTMLInputElement>('actor-heading').value = String(a?.heading ?? 0);
  $('path-actor').textContent = a ? a.name : '';
  const props = $('prop-list');
  props.replaceChildren(
    ...sm.scene.props.map((p, i) => {
      const li = document.createElement('li');
      const span = Object.assign(document.createElement('span'), { textContent: `${p.name} · ${p.box ? `box ${p.box.join('×')} m` : p.file}` });
      span.className = i === sm.prop ? 'selected' : '';
      span.onclick = () => ((sm.prop = sm.prop === i ? -1 : i), sm.rebuild());
      li.appendChild(span);
      return li;
    }),
  );
  sm.renderPropEdit();
  $('extras-list').replaceChildren(
    ...sm.scene.labels.map((l) => Object.assign(document.createElement('li'), { textContent: `label “${l.text}” at ${l.at.map((v) => round(v)).join(', ')}` })),
    ...sm.scene.cameras.map((c) => Object.assign(document.createElement('li'), { textContent: `camera “${c.name}”${c.actor ? ` (${c.actor}'s eyes)` : ''}` })),
  );
  sm.renderPointTable();
  sm.renderTracks();
  sm.renderChoices();
  sm.renderSightChanges();
  const speeds = sm.scene.actors.length ? sm.stage.live_speeds(sm.actor) : null;
  $('live-speeds').textContent = speeds ? `walks at ${speeds[0].toFixed(2)} m/s, runs at ${speeds[1].toFixed(2)} m/s` : '';
  $('live-speeds').dataset.walk = speeds ? String(speeds[0]) : '';
  $('live-speeds').dataset.run = speeds ? String(speeds[1]) : '';
}

export function renderPropEdit(sm: SceneMode): void {
  const host = $('prop-edit');
  const p = sm.scene.props[sm.prop];
  if (!p) return void host.replaceChildren();
  const field = (label: string, value: number, step: number, set: (s: SceneProp, v: number) => void) => {
    const l = document.createElement('label');
    const input = Object.assign(document.createElement('input'), { type: 'number', step: String(step), value: String(round(value, 3)) });
    input.onchange = () => sm.edit((s) => set(s.props[sm.prop], Number(input.value)));
    l.append(`${label} `, input);
    return l;
  };
  host.replaceChildren(
    field('x', p.position[0], 0.1, (s, v) => (s.position[0] = v)),
    field('y', p.position[1], 0.1, (s, v) => (s.position[1] = v)),
    field('z', p.position[2], 0.1, (s, v) => (s.position[2] = v)),
    field('rotation °', p.rotation ?? 0, 5, (s, v) => (s.rotation = v)),
    ...(p.box
      ? [field('width', p.box[0], 0.1, (s, v) => (s.box![0] = Math.max(0.01, v))), field('height', p.box[1], 0.1, (s, v) => ((s.box![1] = Math.max(0.01, v)), (s.position[1] = s.box![1] / 2))), field('depth', p.box[2], 0.1, (s, v) => (s.box![2] = Math.max(0.01, v)))]
      : [field('scale', p.scale ?? 1, 0.1, (s, v) => (s.scale = Math.max(0.001, v)))]),
  );
}

export function renderPointTable(sm: SceneMode): void {
  const table = $('point-table');
  const a = sm.scene.actors[sm.actor];
  const sched = sm.schedule?.actors[sm.actor];
  if (!a?.path) {
    table.innerHTML = a?.input ? `<tr><td class="muted">${a.name} replays ${a.input.length} recorded commands (ends at ${sched?.ends?.time ?? 0} s)</td></tr>` : '';
    return;
  }
  // The actions this actor's body can take (a dog trots and gallops; a biped runs).
  let actions = ['walk', 'run', 'mark-time', 'stand'];
  try {
    actions = JSON.parse(sm.stage.actions(sm.actor));
  } catch {
    // Not staged (a bad scene): the biped's actions.
  }
  // And the scene's captured clips, played along the segment or in place.
  actions = actions.concat(Object.keys(sm.scene.clips ?? {}).map((n) => `clip:${n}`));
  const head = document.createElement('tr');
  head.innerHTML = '<th>#</th><th>at (x, z)</th><th>action</th><th>timing</th><th>time s</th><th title="average speed of the segment">avg m/s</th><th>gait</th>';
  const rows = a.path.map((p, k) => {
    const tr = document.createElement('tr');
    tr.dataset.entry = String(k);
    tr.className = k === sm.point ? 'selected' : '';
    tr.onclick = (e) => {
      if ((e.target as HTMLElement).tagName === 'TD') ((sm.point = k), sm.rebuild());
    };
    const s = sched?.points?.find((x) => x.entry === k);
    const td = (content: string | HTMLElement) => {
      const c = document.createElement('td');
      c.append(content);
      return c;
    };
    if (k === 0) {
      tr.append(td('0'), td(`${round(p.at[0])}, ${round(p.at[1])}`), td('start'), td(''), td('0.000'), td(''), td(''));
      return tr;
    }
    const action = actionMenu(sm, k, p, actions);
    const timing = timingEditor(sm, k, p, s);
    const gait = td(s?.gait ?? '');
    tr.append(td(String(k)), td(`${round(p.at[0])}, ${round(p.at[1])}`), td(action), td(timing), td(s ? s.time.toFixed(3) : ''), td(s ? s.speed_mps.toFixed(2) : ''), gait);
    tr.children[4].setAttribute('data-testid', `time-${k}`);
    tr.children[5].setAttribute('data-testid', `speed-${k}`);
    for (const w of (sched?.warnings ?? []).filter((w) => w.includes(`path[${k}]`))) {
      tr.children[1].appendChild(Object.assign(document.createElement('div'), { className: 'warn', textContent: w.replace(/^scene: actors\[\d+\]\.path\[\d+\][.\w]*: /, '') }));
    }
    return tr;
  });
  const warn = (sched?.warnings ?? []).filter((w) => !/path\[\d+\]/.test(w)).map((w) => {
    const tr = document.createElement('tr');
    tr.innerHTML = `<td colspan="7" class="warn"></td>`;
    tr.firstElementChild!.textContent = w;
    return tr;
  });
  table.replaceChildren(head, ...rows, ...warn);
}

/** A path point's action menu. */
function actionMenu(sm: SceneMode, k: number, p: PathPoint, actions: string[]): HTMLSelectElement {
  const action = document.createElement('select');
  action.setAttribute('data-testid', `action-${k}`);
  for (const o of actions) action.add(new Option(o, o));
  action.value = p.action ?? 'walk';
  action.onchange = () => sm.setAction(k, action.value as PathPoint['action']);
  return action;
}

/** A path point's timing: its kind (frames, arrive, speed) and value. */
function timingEditor(sm: SceneMode, k: number, p: PathPoint, s: { time: number; speed_mps: number } | undefined): HTMLSpanElement {
  const kind = document.createElement('select');
  kind.setAttribute('data-testid', `timing-${k}`);
  for (const o of ['frames', 'arrive', 'speed']) kind.add(new Option(o, o));
  kind.value = p.frames !== undefined ? 'frames' : p.arrive !== undefined ? 'arrive' : 'speed';
  const value = Object.assign(document.createElement('input'), { type: 'number', step: 'any', value: String(p.frames ?? p.arrive ?? p.speed ?? '') });
  value.setAttribute('data-testid', `timing-value-${k}`);
  const setTiming = () =>
    sm.edit((sc) => {
      const q = sc.actors[sm.actor].path![k];
      delete q.frames;
      delete q.arrive;
      delete q.speed;
      const v = Number(value.value);
      if (kind.value === 'frames') q.frames = Math.max(1, Math.round(v));
      else if (kind.value === 'arrive') q.arrive = v;
      else q.speed = v;
    });
  kind.onchange = () => {
    // Switching kind keeps the schedule: the computed value becomes the new one.
    if (s) value.value = String(kind.value === 'frames' ? Math.max(1, Math.round((s.time - (sm.prevTime(k) ?? 0)) * sm.scene.fps)) : kind.value === 'arrive' ? s.time : round(s.speed_mps, 3) || 1);
    setTiming();
  };
  value.onchange = setTiming;
  const timing = document.createElement('span');
  timing.append(kind, value);
  return timing;
}

export function prevTime(sm: SceneMode, k: number): number | undefined {
  const pts = sm.schedule?.actors[sm.actor]?.points ?? [];
  return pts.filter((p) => p.entry < k).pop()?.time;
}

export function setAction(sm: SceneMode, k: number, action: PathPoint['action']): void {
  sm.edit((sc) => {
    const path = sc.actors[sm.actor].path!;
    const q = path[k];
    const wasInPlace = q.action === 'mark-time' || q.action === 'stand';
    q.action = action;
    const inPlace = action === 'mark-time' || action === 'stand';
    if (action?.startsWith('clip:')) {
      // A clip plays where the point is, for as long as it lasts.
      delete q.frames;
      delete q.arrive;
      delete q.speed;
    } else if (inPlace) {
      q.at = [...path[k - 1].at];
      if (q.speed !== undefined) ((q.frames = 60), delete q.speed);
    } else if (q.speed !== undefined || wasInPlace) {
      // A segment timed by speed goes at the new gait's usual speed.
      delete q.frames;
      delete q.arrive;
      q.speed = sm.defaultSpeed(action!);
    }
  });
}

export function defaultSpeed(sm: SceneMode, action: string): number {
  const [walk, run] = sm.scene.actors.length ? sm.stage.live_speeds(sm.actor) : locomotionNumbers().live_speeds_mps;
  return round(action === 'run' ? run : walk, 2);
}

export function renderTracks(sm: SceneMode): void {
  const host = $('tracks');
  const end = sm.stage.end || 1;
  const rows = sm.scene.actors.map((a, i) => {
    const trk = document.createElement('div');
    trk.className = 'trk';
    trk.append(Object.assign(document.createElement('span'), { className: 'label', textContent: a.name }));
    const bars = document.createElement('div');
    bars.style.cssText = 'position:absolute;left:96px;right:0;top:0;bottom:0';
    let t0 = 0;
    for (const p of sm.schedule?.actors[i]?.points ?? []) {
      const b = document.createElement('div');
      b.className = 'bar';
      b.style.left = `${(t0 / end) * 100}%`;
      b.style.width = `${((p.time - t0) / end) * 100}%`;
      b.style.background = ACTION_COLOR[p.action.startsWith('clip:') ? 'clip' : p.action] ?? '#888';
      b.title = `${p.action} to point ${p.entry}: ${t0.toFixed(2)}–${p.time.toFixed(2)} s, ${p.speed_mps.toFixed(2)} m/s`;
      bars.appendChild(b);
      t0 = p.time;
    }
    if (a.input) {
      const b = Object.assign(document.createElement('div'), { className: 'bar', title: 'recorded input' });
      b.style.cssText = `left:0;width:${((sm.schedule?.actors[i]?.ends?.time ?? 0) / end) * 100}%;background:#70a070`;
      bars.appendChild(b);
    }
    trk.appendChild(bars);
    trk.onpointerdown = (e) => {
      const r = bars.getBoundingClientRect();
      sm.t = Math.max(0, ((e.clientX - r.left) / r.width) * end);
      sm.show();
    };
    return trk;
  });
  const cursor = Object.assign(document.createElement('div'), { className: 'cursor' });
  host.replaceChildren(...rows, cursor);
}

export function renderChoices(sm: SceneMode): void {
  const keep = (sel: HTMLSelectElement, opts: [string, string][]) => {
    const v = sel.value;
    sel.replaceChildren(...opts.map(([label, value]) => new Option(label, value)));
    if (opts.some((o) => o[1] === v)) sel.value = v;
  };
  keep($<HTMLSelectElement>('view-select'), [
    ['free orbit', 'orbit'],
    ...sm.scene.cameras.flatMap((c, i): [string, string][] => (c.position ? [[c.name, `camera:${i}`]] : [])),
    ...sm.scene.actors.map((a, i): [string, string] => [`${a.name}'s eyes`, `eyes:${i}`]),
  ]);
  keep($<HTMLSelectElement>('los-from'), [['—', ''], ...sm.scene.actors.map((a, i): [string, string] => [a.name, String(i)])]);
  keep($<HTMLSelectElement>('los-to'), [
    ['—', ''],
    ...sm.scene.actors.map((a): [string, string] => [a.name, a.name]),
    ...sm.scene.props.map((p): [string, string] => [`${p.name} (centre)`, p.position.join(',')]),
    ...sm.scene.labels.map((l): [string, string] => [`“${l.text}”`, l.at.join(',')]),
  ]);
}

export function renderClock(sm: SceneMode): void {
  const fps = sm.scene.fps;
  $('scene-clock').textContent = sm.t.toFixed(2);
  $('scene-frame').textContent = String(Math.round(sm.t * fps));
  const end = sm.stage.end;
  $('scene-end').textContent = String(Math.round(end * fps));
  const scrub = $<HTMLInputElement>('scene-scrub');
  scrub.max = String(end || 1);
  scrub.value = String(sm.t);
  const cur = document.querySelector<HTMLElement>('#tracks .cursor');
  if (cur) cur.style.left = `calc(96px + (100% - 96px) * ${end ? sm.t / end : 0})`;
  const s = sm.selectedState();
  const pos = $('actor-position');
  pos.textContent = s ? fmt(s) : '–';
  // Full precision for automation (the text rounds to millimetres).
  pos.dataset.xyz = s ? JSON.stringify([s.x, s.y, s.z]) : '';
  pos.dataset.heading = s ? String(s.heading_deg) : '';
  // Headings read the same in every mode: −180…180° (live control counts whole turns).
  const heading = s ? ((((s.heading_deg + 180) % 360) + 360) % 360) - 180 : 0;
  $('actor-state').textContent = s ? `heading ${heading.toFixed(1)}° · ${s.speed_mps.toFixed(2)} m/s · ${s.action}` : '';
  sm.applyView();
}

export function renderSight(sm: SceneMode): void {
  if (sm.sightLine) sm.overlay.remove(sm.sightLine);
  sm.sightLine = null;
  const from = $<HTMLSelectElement>('los-from').value;
  const to = $<HTMLSelectElement>('los-to').value;
  const out = $('los-state');
  if (!from || !to || !sm.scene.actors.length) {
    out.textContent = '';
    return;
  }
  const s = JSON.parse(sm.stage.sight(Number(from), to, sm.t));
  const g = new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(...s.from), new THREE.Vector3(...s.to)]);
  sm.sightLine = new THREE.Line(g, new THREE.LineBasicMaterial({ color: s.visible ? 0x40ff60 : 0xff4040, depthTest: false }));
  sm.sightLine.renderOrder = 5;
  sm.overlay.add(sm.sightLine);
  out.textContent = s.visible ? `visible, ${s.distance_m.toFixed(2)} m` : `occluded by ${s.blocked_by ?? '?'}, ${s.distance_m.toFixed(2)} m`;
  out.dataset.visible = String(s.visible);
}

export function renderSightChanges(sm: SceneMode): void {
  const from = $<HTMLSelectElement>('los-from').value;
  const to = $<HTMLSelectElement>('los-to').value;
  const out = $('los-changes');
  if (!from || !to || !sm.scene.actors.length) return void (out.textContent = '');
  const name = sm.scene.actors[Number(from)].name;
  const rows = sm.stage.sight_csv([`${name}:${to}`], 0.05).trim().split('\n').slice(1).map((r) => r.split(','));
  const changes: string[] = [];
  rows.forEach((r, i) => {
    if (i > 0 && r[3] !== rows[i - 1][3]) changes.push(`${r[3] === 'true' ? 'visible' : 'occluded'} at ${r[0]} s`);
  });
  out.textContent = changes.length ? changes.join(' · ') : `always ${rows[0]?.[3] === 'true' ? 'visible' : 'occluded'}`;
}

export function renderMeasure(sm: SceneMode): void {
  const out = $('measure-out');
  if (sm.measure.length === 0) return void (out.textContent = sm.tool === 'measure' ? 'click the first point' : '');
  const [a, b] = sm.measure;
  if (!b) return void (out.textContent = 'click the second point');
  const s = sm.selectedState();
  const toB = s ? Math.hypot(s.x - b.x, s.z - b.z) : NaN;
  out.textContent = `${a.distanceTo(b).toFixed(3)} m between the points · ${sm.scene.actors[sm.actor]?.name ?? ''} to the second: ${toB.toFixed(3)} m now`;
}
