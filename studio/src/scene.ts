// Scene and control modes (paper Fig. 6b–d): actors on path points, props, labels, witness
// cameras on one timeline, and actors driven live from the keyboard. The scene is the core's JSON
// (docs/scene.md); the core's Stage schedules, animates, reports and exports it; this file edits
// the JSON and draws what the Stage answers.
import * as THREE from 'three';
import { TransformControls } from 'three/addons/controls/TransformControls.js';
import { Stage } from './core';
import { History } from './history';
import * as store from './store';
import type { View } from './view';

export interface PathPoint {
  at: [number, number];
  action?: 'walk' | 'run' | 'mark-time' | 'stand';
  frames?: number;
  arrive?: number;
  speed?: number;
}
export interface SceneActor {
  name: string;
  model: string;
  height?: number;
  heading?: number;
  path?: PathPoint[];
  input?: { step: number; command: string }[];
  start?: [number, number];
}
export interface SceneProp {
  name: string;
  box?: [number, number, number];
  file?: string;
  position: [number, number, number];
  rotation?: number;
  scale?: number;
}
export interface SceneFile {
  version: 1;
  fps: number;
  ground?: { size: [number, number] };
  actors: SceneActor[];
  props: SceneProp[];
  cameras: { name: string; position?: [number, number, number]; look_at?: [number, number, number]; fov?: number; actor?: string }[];
  labels: { text: string; at: [number, number, number] }[];
}
interface Scheduled {
  fps: number;
  actors: {
    name: string;
    points?: { entry: number; at: [number, number]; action: string; frame: number; time: number; speed_mps: number; gait: string }[];
    warnings?: string[];
    ends?: { at: [number, number]; time: number };
  }[];
}
interface ActorState {
  x: number;
  y: number;
  z: number;
  heading_deg: number;
  speed_mps: number;
  action: string;
}

const LIVE_HZ = 120;
const ACTION_COLOR: Record<string, string> = { walk: '#5b9bd5', run: '#e07040', 'mark-time': '#c0b040', stand: '#808890', jump: '#b060c0' };
const ACTOR_COLORS = [0xe0a030, 0x40b0e0, 0x90d060, 0xe06090, 0xb090f0];

export const EMPTY_SCENE: SceneFile = { version: 1, fps: 30, ground: { size: [40, 40] }, actors: [], props: [], cameras: [], labels: [] };

const $ = <T extends HTMLElement = HTMLElement>(id: string) => document.getElementById(id) as T;
const round = (v: number, d = 2) => Math.round(v * 10 ** d) / 10 ** d;
const fmt = (s: ActorState) => `${s.x.toFixed(3)}, ${s.y.toFixed(3)}, ${s.z.toFixed(3)}`;

export class SceneMode {
  /** Made once the core has loaded ([`SceneMode.init`]). */
  stage!: Stage;
  scene: SceneFile = structuredClone(EMPTY_SCENE);
  schedule: Scheduled | null = null;
  /** Model files given to the stage, kept for the autosave. */
  files: { name: string; bytes: Uint8Array }[] = [];
  history = new History();
  mode: 'control' | 'scene' = 'scene';
  actor = 0;
  point = -1;
  prop = -1;
  t = 0;
  playing = false;
  tool: 'none' | 'place-actor' | 'add-point' | 'measure' | 'label' = 'none';
  /** The actor just placed still has its automatic one-second stand as the second entry. */
  private autoHold = new Set<number>();
  private measure: THREE.Vector3[] = [];
  live: { actor: number; commands: { step: number; command: string }[]; t0: number; recording: boolean; last: ActorState | null; held: Set<string> } | null = null;
  private groups: THREE.Group[][] = [];
  private overlay = new THREE.Group();
  private sightLine: THREE.Line | null = null;
  private saveTimer = 0;
  private frameReq = 0;
  /** The move gizmo of the selected prop, on a stand-in object at the prop's position. */
  private gizmo: TransformControls;
  private gizmoTarget = new THREE.Object3D();
  onToast: (text: string, info?: boolean) => void = () => {};

  constructor(private readonly view: View) {
    view.sceneRoot.add(this.overlay);
    this.gizmo = new TransformControls(view.camera, view.renderer.domElement);
    this.gizmo.showY = false;
    this.gizmo.addEventListener('change', () => view.invalidate());
    this.gizmo.addEventListener('dragging-changed', (e) => {
      view.controls.enabled = !e.value;
      if (!e.value && this.prop >= 0) {
        const p = this.gizmoTarget.position;
        this.edit((sc) => {
          const q = sc.props[this.prop];
          q.position = [round(p.x, 3), q.position[1], round(p.z, 3)];
        });
      }
    });
    this.listen();
  }

  init(): void {
    this.stage = new Stage();
  }

  // --- the scene ------------------------------------------------------------------------

  /** Sets the scene (staged by the core); on an error nothing changes and the message shows. */
  set(next: SceneFile, undoable = true): boolean {
    const before = JSON.stringify(this.scene);
    try {
      this.schedule = next.actors.length ? JSON.parse(this.stage.set_scene(JSON.stringify(next))) : null;
    } catch (e) {
      this.onToast(e instanceof Error ? e.message : String(e));
      if (this.scene.actors.length) this.stage.set_scene(before);
      return false;
    }
    if (undoable && before !== JSON.stringify(next)) this.history.push(before);
    this.scene = next;
    this.actor = Math.min(this.actor, Math.max(0, next.actors.length - 1));
    this.rebuild();
    this.autosave();
    return true;
  }

  /** An edit of a copy of the scene, as one undo step. */
  edit(f: (s: SceneFile) => void): boolean {
    const next = structuredClone(this.scene);
    f(next);
    return this.set(next);
  }

  undo(): void {
    const s = this.history.undo(JSON.stringify(this.scene));
    if (s) this.set(JSON.parse(s), false);
  }
  redo(): void {
    const s = this.history.redo(JSON.stringify(this.scene));
    if (s) this.set(JSON.parse(s), false);
  }

  addFile(name: string, bytes: Uint8Array): void {
    this.files = this.files.filter((f) => f.name !== name).concat({ name, bytes });
    this.stage.add_file(name, bytes);
  }

  async restore(): Promise<void> {
    const saved = await store.loadScene();
    if (!saved) return;
    for (const f of saved.files) this.addFile(f.name, f.bytes);
    this.set(JSON.parse(saved.text), false);
    this.t = Math.min(saved.t ?? 0, this.stage.end);
    this.show();
  }

  autosave(): void {
    window.clearTimeout(this.saveTimer);
    this.saveTimer = window.setTimeout(() => {
      store.saveScene({ text: JSON.stringify(this.scene), files: this.files, t: this.t }).catch((e) => this.onToast(`autosave failed: ${e}`));
    }, 150);
  }

  // --- drawing --------------------------------------------------------------------------

  /** Rebuilds everything drawn from the staged scene, then the panels. */
  rebuild(): void {
    const root = this.view.sceneRoot;
    root.clear();
    this.overlay = new THREE.Group();
    root.add(this.overlay);
    this.groups = [];
    this.scene.actors.forEach((_, a) => {
      const n = this.stage.part_count(a);
      const gs: THREE.Group[] = [];
      for (let i = 0; i < n; i++) {
        const g = new THREE.BufferGeometry();
        g.setAttribute('position', new THREE.BufferAttribute(this.stage.part_positions(a, i), 3));
        g.setIndex(new THREE.BufferAttribute(this.stage.part_triangles(a, i), 1));
        g.computeVertexNormals();
        const c = this.stage.part_color(a, i);
        const color = c.length === 3 ? new THREE.Color().setRGB(c[0], c[1], c[2], THREE.LinearSRGBColorSpace) : new THREE.Color(ACTOR_COLORS[a % ACTOR_COLORS.length]);
        const mesh = new THREE.Mesh(g, new THREE.MeshStandardMaterial({ color, roughness: 0.75, flatShading: true }));
        mesh.userData.actor = a;
        const group = new THREE.Group();
        group.matrixAutoUpdate = false;
        group.add(mesh);
        root.add(group);
        gs.push(group);
      }
      this.groups.push(gs);
    });
    for (let i = 0; i < this.stage.prop_count; i++) {
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.BufferAttribute(this.stage.prop_positions(i), 3));
      g.setIndex(new THREE.BufferAttribute(this.stage.prop_triangles(i), 1));
      g.computeVertexNormals();
      const name = this.stage.prop_name(i);
      const sel = this.scene.props[this.prop]?.name;
      const mesh = new THREE.Mesh(g, new THREE.MeshStandardMaterial({ color: name === sel || name.startsWith(`${sel}_`) ? 0xa08050 : 0x8a8f98, roughness: 0.9, transparent: true, opacity: 0.9 }));
      root.add(mesh);
    }
    const sel = this.scene.props[this.prop];
    if (sel && this.mode === 'scene') {
      this.gizmoTarget.position.set(...sel.position);
      root.add(this.gizmoTarget, this.gizmo.getHelper());
      this.gizmo.attach(this.gizmoTarget);
    } else this.gizmo.detach();
    // Paths, rounded as the core rounds them, and the points.
    this.scene.actors.forEach((actor, a) => {
      const line = this.stage.path_line(a);
      const pts: THREE.Vector3[] = [];
      for (let k = 0; k < line.length; k += 2) pts.push(new THREE.Vector3(line[k], 0.01, line[k + 1]));
      const color = ACTOR_COLORS[a % ACTOR_COLORS.length];
      if (pts.length > 1) root.add(new THREE.Line(new THREE.BufferGeometry().setFromPoints(pts), new THREE.LineBasicMaterial({ color })));
      (actor.path ?? []).forEach((p, k) => {
        const selected = a === this.actor && k === this.point;
        const m = new THREE.Mesh(new THREE.CylinderGeometry(0.12, 0.12, 0.04, 20), new THREE.MeshBasicMaterial({ color: selected ? 0xffffff : color }));
        m.position.set(p.at[0], 0.02, p.at[1]);
        m.userData.point = [a, k];
        root.add(m);
      });
    });
    for (const l of this.scene.labels) root.add(label(l.text, new THREE.Vector3(...l.at)));
    for (const c of this.scene.cameras) {
      if (!c.position) continue;
      const m = new THREE.Mesh(new THREE.ConeGeometry(0.15, 0.3, 4), new THREE.MeshBasicMaterial({ color: 0x60e0a0 }));
      m.position.set(...c.position);
      if (c.look_at) m.lookAt(new THREE.Vector3(...c.look_at));
      m.rotateX(Math.PI / 2);
      root.add(m, label(c.name, new THREE.Vector3(c.position[0], c.position[1] + 0.4, c.position[2])));
    }
    this.renderPanels();
    this.show();
  }

  /** Where a ground point (x, z) is on the screen, in client pixels (for automation). */
  screenOf(x: number, z: number): [number, number] {
    return this.view.toScreen(new THREE.Vector3(x, 0, z));
  }

  /** Looks at the whole scene from above and to the side. */
  frame(): void {
    const box = new THREE.Box3();
    for (const a of this.scene.actors) for (const p of a.path ?? [{ at: [0, 0] as [number, number] }]) box.expandByPoint(new THREE.Vector3(p.at[0], 0, p.at[1]));
    for (const p of this.scene.props) box.expandByPoint(new THREE.Vector3(...p.position));
    box.expandByScalar(1.5);
    // At least the ten metres square round the origin: room to place the first points.
    box.union(new THREE.Box3(new THREE.Vector3(-5, 0, -5), new THREE.Vector3(5, 0, 5)));
    const c = box.getCenter(new THREE.Vector3());
    const r = Math.max(3, box.getSize(new THREE.Vector3()).length() / 2);
    const cam = this.view.camera;
    const dist = r / Math.sin(THREE.MathUtils.degToRad(cam.fov / 2));
    cam.position.copy(c).add(new THREE.Vector3(0.35, 0.75, 0.56).normalize().multiplyScalar(dist));
    cam.near = 0.05;
    cam.far = dist * 20;
    cam.updateProjectionMatrix();
    this.view.controls.target.copy(c);
    this.view.controls.update();
    this.view.invalidate();
  }

  /** Draws every actor at the current time (the live actor where the keys have taken it). */
  show(): void {
    const end = this.stage.end;
    this.t = Math.max(0, Math.min(this.t, end));
    this.scene.actors.forEach((_, a) => {
      if (this.live && this.live.actor === a) return;
      place(this.groups[a], this.stage.matrices(a, this.t));
    });
    this.renderClock();
    this.renderSight();
    this.renderMeasure();
    this.view.invalidate();
  }

  private renderClock(): void {
    const fps = this.scene.fps;
    $('scene-clock').textContent = this.t.toFixed(2);
    $('scene-frame').textContent = String(Math.round(this.t * fps));
    $('scene-end').textContent = String(Math.round(this.stage.end * fps));
    const scrub = $<HTMLInputElement>('scene-scrub');
    scrub.max = String(this.stage.end || 1);
    scrub.value = String(this.t);
    const cur = document.querySelector<HTMLElement>('#tracks .cursor');
    if (cur) cur.style.left = `calc(96px + (100% - 96px) * ${this.stage.end ? this.t / this.stage.end : 0})`;
    const s = this.selectedState();
    const pos = $('actor-position');
    pos.textContent = s ? fmt(s) : '–';
    // Full precision for automation (the text rounds to millimetres).
    pos.dataset.xyz = s ? JSON.stringify([s.x, s.y, s.z]) : '';
    pos.dataset.heading = s ? String(s.heading_deg) : '';
    $('actor-state').textContent = s ? `heading ${s.heading_deg.toFixed(1)}° · ${s.speed_mps.toFixed(2)} m/s · ${s.action}` : '';
    this.applyView();
  }

  selectedState(): ActorState | null {
    if (!this.scene.actors.length) return null;
    if (this.live && this.live.actor === this.actor && this.live.last) return this.live.last;
    return JSON.parse(this.stage.state(this.actor, this.t));
  }

  private renderSight(): void {
    if (this.sightLine) this.overlay.remove(this.sightLine);
    this.sightLine = null;
    const from = $<HTMLSelectElement>('los-from').value;
    const to = $<HTMLSelectElement>('los-to').value;
    const out = $('los-state');
    if (!from || !to || !this.scene.actors.length) {
      out.textContent = '';
      return;
    }
    const s = JSON.parse(this.stage.sight(Number(from), to, this.t));
    const g = new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(...s.from), new THREE.Vector3(...s.to)]);
    this.sightLine = new THREE.Line(g, new THREE.LineBasicMaterial({ color: s.visible ? 0x40ff60 : 0xff4040, depthTest: false }));
    this.sightLine.renderOrder = 5;
    this.overlay.add(this.sightLine);
    out.textContent = s.visible ? `visible, ${s.distance_m.toFixed(2)} m` : `occluded by ${s.blocked_by ?? '?'}, ${s.distance_m.toFixed(2)} m`;
    out.dataset.visible = String(s.visible);
  }

  /** Times where the line of sight changes, from the core's sight CSV. */
  private renderSightChanges(): void {
    const from = $<HTMLSelectElement>('los-from').value;
    const to = $<HTMLSelectElement>('los-to').value;
    const out = $('los-changes');
    if (!from || !to || !this.scene.actors.length) return void (out.textContent = '');
    const name = this.scene.actors[Number(from)].name;
    const rows = this.stage.sight_csv([`${name}:${to}`], 0.05).trim().split('\n').slice(1).map((r) => r.split(','));
    const changes: string[] = [];
    rows.forEach((r, i) => {
      if (i > 0 && r[3] !== rows[i - 1][3]) changes.push(`${r[3] === 'true' ? 'visible' : 'occluded'} at ${r[0]} s`);
    });
    out.textContent = changes.length ? changes.join(' · ') : `always ${rows[0]?.[3] === 'true' ? 'visible' : 'occluded'}`;
  }

  private renderMeasure(): void {
    const out = $('measure-out');
    if (this.measure.length === 0) return void (out.textContent = this.tool === 'measure' ? 'click the first point' : '');
    const [a, b] = this.measure;
    if (!b) return void (out.textContent = 'click the second point');
    const s = this.selectedState();
    const toB = s ? Math.hypot(s.x - b.x, s.z - b.z) : NaN;
    out.textContent = `${a.distanceTo(b).toFixed(3)} m between the points · ${this.scene.actors[this.actor]?.name ?? ''} to the second: ${toB.toFixed(3)} m now`;
  }

  private applyView(): void {
    const v = $<HTMLSelectElement>('view-select').value;
    const cam = this.view.camera;
    if (v.startsWith('camera:')) {
      const c = this.scene.cameras[Number(v.slice(7))];
      if (c?.position) {
        cam.position.set(...c.position);
        cam.lookAt(new THREE.Vector3(...(c.look_at ?? [0, 1, 0])));
        cam.fov = c.fov ?? 50;
        cam.updateProjectionMatrix();
      }
    } else if (v.startsWith('eyes:')) {
      const a = Number(v.slice(5));
      const s = this.live?.actor === a && this.live.last ? this.live.last : JSON.parse(this.stage.state(a, this.t));
      const h = (s.heading_deg * Math.PI) / 180;
      const eye = this.stage.eye_height(a);
      cam.position.set(s.x + 0.12 * Math.sin(h), eye, s.z + 0.12 * Math.cos(h));
      cam.lookAt(s.x + 10 * Math.sin(h), eye - 0.3, s.z + 10 * Math.cos(h));
      cam.fov = 60;
      cam.updateProjectionMatrix();
    } else if (this.mode === 'control' && ($<HTMLInputElement>('follow').checked) && this.live?.last) {
      const s = this.live.last;
      const target = new THREE.Vector3(s.x, 0.9, s.z);
      const offset = cam.position.clone().sub(this.view.controls.target);
      this.view.controls.target.copy(target);
      cam.position.copy(target).add(offset);
    }
  }

  // --- panels ---------------------------------------------------------------------------

  renderPanels(): void {
    const list = $('actor-list');
    list.replaceChildren(
      ...this.scene.actors.map((a, i) => {
        const li = document.createElement('li');
        const span = Object.assign(document.createElement('span'), { textContent: `${a.name} · ${a.model}${a.input ? ' · recorded input' : ''}` });
        span.className = i === this.actor ? 'selected' : '';
        span.setAttribute('data-testid', `actor-${a.name}`);
        span.onclick = () => this.selectActor(i);
        li.appendChild(span);
        return li;
      }),
    );
    const a = this.scene.actors[this.actor];
    $<HTMLInputElement>('actor-name').value = a?.name ?? '';
    $<HTMLInputElement>('actor-heading').value = String(a?.heading ?? 0);
    $('path-actor').textContent = a ? a.name : '';
    const props = $('prop-list');
    props.replaceChildren(
      ...this.scene.props.map((p, i) => {
        const li = document.createElement('li');
        const span = Object.assign(document.createElement('span'), { textContent: `${p.name} · ${p.box ? `box ${p.box.join('×')} m` : p.file}` });
        span.className = i === this.prop ? 'selected' : '';
        span.onclick = () => ((this.prop = this.prop === i ? -1 : i), this.rebuild());
        li.appendChild(span);
        return li;
      }),
    );
    this.renderPropEdit();
    $('extras-list').replaceChildren(
      ...this.scene.labels.map((l) => Object.assign(document.createElement('li'), { textContent: `label “${l.text}” at ${l.at.map((v) => round(v)).join(', ')}` })),
      ...this.scene.cameras.map((c) => Object.assign(document.createElement('li'), { textContent: `camera “${c.name}”${c.actor ? ` (${c.actor}'s eyes)` : ''}` })),
    );
    this.renderPointTable();
    this.renderTracks();
    this.renderChoices();
    this.renderSightChanges();
    const speeds = this.scene.actors.length ? this.stage.live_speeds(this.actor) : null;
    $('live-speeds').textContent = speeds ? `walks at ${speeds[0].toFixed(2)} m/s, runs at ${speeds[1].toFixed(2)} m/s` : '';
    $('live-speeds').dataset.walk = speeds ? String(speeds[0]) : '';
    $('live-speeds').dataset.run = speeds ? String(speeds[1]) : '';
  }

  private renderPropEdit(): void {
    const host = $('prop-edit');
    const p = this.scene.props[this.prop];
    if (!p) return void host.replaceChildren();
    const field = (label: string, value: number, step: number, set: (s: SceneProp, v: number) => void) => {
      const l = document.createElement('label');
      const input = Object.assign(document.createElement('input'), { type: 'number', step: String(step), value: String(round(value, 3)) });
      input.onchange = () => this.edit((s) => set(s.props[this.prop], Number(input.value)));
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

  /** The key-event manager: one row per path entry, with the core's schedule beside it. */
  private renderPointTable(): void {
    const table = $('point-table');
    const a = this.scene.actors[this.actor];
    const sched = this.schedule?.actors[this.actor];
    if (!a?.path) {
      table.innerHTML = a?.input ? `<tr><td class="muted">${a.name} replays ${a.input.length} recorded commands (ends at ${sched?.ends?.time ?? 0} s)</td></tr>` : '';
      return;
    }
    const head = document.createElement('tr');
    head.innerHTML = '<th>#</th><th>at (x, z)</th><th>action</th><th>timing</th><th>time s</th><th title="average speed of the segment">avg m/s</th><th>gait</th>';
    const rows = a.path.map((p, k) => {
      const tr = document.createElement('tr');
      tr.dataset.entry = String(k);
      tr.className = k === this.point ? 'selected' : '';
      tr.onclick = (e) => {
        if ((e.target as HTMLElement).tagName === 'TD') ((this.point = k), this.rebuild());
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
      const action = document.createElement('select');
      action.setAttribute('data-testid', `action-${k}`);
      for (const o of ['walk', 'run', 'mark-time', 'stand']) action.add(new Option(o, o));
      action.value = p.action ?? 'walk';
      action.onchange = () => this.setAction(k, action.value as PathPoint['action']);
      const kind = document.createElement('select');
      kind.setAttribute('data-testid', `timing-${k}`);
      for (const o of ['frames', 'arrive', 'speed']) kind.add(new Option(o, o));
      kind.value = p.frames !== undefined ? 'frames' : p.arrive !== undefined ? 'arrive' : 'speed';
      const value = Object.assign(document.createElement('input'), { type: 'number', step: 'any', value: String(p.frames ?? p.arrive ?? p.speed ?? '') });
      value.setAttribute('data-testid', `timing-value-${k}`);
      const setTiming = () =>
        this.edit((sc) => {
          const q = sc.actors[this.actor].path![k];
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
        if (s) value.value = String(kind.value === 'frames' ? Math.max(1, Math.round((s.time - (this.prevTime(k) ?? 0)) * this.scene.fps)) : kind.value === 'arrive' ? s.time : round(s.speed_mps, 3) || 1);
        setTiming();
      };
      value.onchange = setTiming;
      const timing = document.createElement('span');
      timing.append(kind, value);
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

  private prevTime(k: number): number | undefined {
    const pts = this.schedule?.actors[this.actor]?.points ?? [];
    return pts.filter((p) => p.entry < k).pop()?.time;
  }

  private setAction(k: number, action: PathPoint['action']): void {
    this.edit((sc) => {
      const path = sc.actors[this.actor].path!;
      const q = path[k];
      const wasInPlace = q.action === 'mark-time' || q.action === 'stand';
      q.action = action;
      const inPlace = action === 'mark-time' || action === 'stand';
      if (inPlace) {
        q.at = [...path[k - 1].at];
        if (q.speed !== undefined) ((q.frames = 60), delete q.speed);
      } else if (q.speed !== undefined || wasInPlace) {
        // A segment timed by speed goes at the new gait's usual speed.
        delete q.frames;
        delete q.arrive;
        q.speed = this.defaultSpeed(action!);
      }
    });
  }

  defaultSpeed(action: string): number {
    const [walk, run] = this.scene.actors.length ? this.stage.live_speeds(this.actor) : [1.2, 3.2];
    return round(action === 'run' ? run : walk, 2);
  }

  private renderTracks(): void {
    const host = $('tracks');
    const end = this.stage.end || 1;
    const rows = this.scene.actors.map((a, i) => {
      const trk = document.createElement('div');
      trk.className = 'trk';
      trk.append(Object.assign(document.createElement('span'), { className: 'label', textContent: a.name }));
      const bars = document.createElement('div');
      bars.style.cssText = 'position:absolute;left:96px;right:0;top:0;bottom:0';
      let t0 = 0;
      for (const p of this.schedule?.actors[i]?.points ?? []) {
        const b = document.createElement('div');
        b.className = 'bar';
        b.style.left = `${(t0 / end) * 100}%`;
        b.style.width = `${((p.time - t0) / end) * 100}%`;
        b.style.background = ACTION_COLOR[p.action] ?? '#888';
        b.title = `${p.action} to point ${p.entry}: ${t0.toFixed(2)}–${p.time.toFixed(2)} s, ${p.speed_mps.toFixed(2)} m/s`;
        bars.appendChild(b);
        t0 = p.time;
      }
      if (a.input) {
        const b = Object.assign(document.createElement('div'), { className: 'bar', title: 'recorded input' });
        b.style.cssText = `left:0;width:${((this.schedule?.actors[i]?.ends?.time ?? 0) / end) * 100}%;background:#70a070`;
        bars.appendChild(b);
      }
      trk.appendChild(bars);
      trk.onpointerdown = (e) => {
        const r = bars.getBoundingClientRect();
        this.t = Math.max(0, ((e.clientX - r.left) / r.width) * end);
        this.show();
      };
      return trk;
    });
    const cursor = Object.assign(document.createElement('div'), { className: 'cursor' });
    host.replaceChildren(...rows, cursor);
  }

  private renderChoices(): void {
    const keep = (sel: HTMLSelectElement, opts: [string, string][]) => {
      const v = sel.value;
      sel.replaceChildren(...opts.map(([label, value]) => new Option(label, value)));
      if (opts.some((o) => o[1] === v)) sel.value = v;
    };
    keep($<HTMLSelectElement>('view-select'), [
      ['free orbit', 'orbit'],
      ...this.scene.cameras.flatMap((c, i): [string, string][] => (c.position ? [[c.name, `camera:${i}`]] : [])),
      ...this.scene.actors.map((a, i): [string, string] => [`${a.name}'s eyes`, `eyes:${i}`]),
    ]);
    keep($<HTMLSelectElement>('los-from'), [['—', ''], ...this.scene.actors.map((a, i): [string, string] => [a.name, String(i)])]);
    keep($<HTMLSelectElement>('los-to'), [
      ['—', ''],
      ...this.scene.actors.map((a): [string, string] => [a.name, a.name]),
      ...this.scene.props.map((p): [string, string] => [`${p.name} (centre)`, p.position.join(',')]),
      ...this.scene.labels.map((l): [string, string] => [`“${l.text}”`, l.at.join(',')]),
    ]);
  }

  selectActor(i: number): void {
    if (i < 0 || i >= this.scene.actors.length) return;
    this.actor = i;
    this.point = -1;
    if (this.mode === 'control') this.startLive();
    this.rebuild();
  }

  // --- tools ----------------------------------------------------------------------------

  private listen(): void {
    const el = this.view.renderer.domElement;
    let down: { x: number; y: number; drag: [number, number] | null } | null = null;
    el.addEventListener('pointerdown', (e) => {
      if (this.mode !== 'scene' || e.button !== 0 || this.gizmo.axis !== null) return;
      const hit = this.pickPoint(e.clientX, e.clientY);
      down = { x: e.clientX, y: e.clientY, drag: hit };
      if (hit) {
        this.view.controls.enabled = false;
        el.setPointerCapture(e.pointerId);
      }
    });
    el.addEventListener('pointerup', (e) => {
      if (!down || this.mode !== 'scene') return;
      const d = down;
      down = null;
      this.view.controls.enabled = true;
      const g = this.view.groundAt(e.clientX, e.clientY);
      const moved = Math.hypot(e.clientX - d.x, e.clientY - d.y) > 4;
      if (d.drag && moved && g) return this.movePoint(d.drag[0], d.drag[1], g);
      if (d.drag && !moved) {
        [this.actor, this.point] = d.drag;
        return this.rebuild();
      }
      if (!moved && g) this.click(g);
    });
  }

  /** The path point under the pointer, if any: [actor, entry]. */
  private pickPoint(x: number, y: number): [number, number] | null {
    let best: [number, number] | null = null;
    let bestD = 12;
    this.scene.actors.forEach((a, i) =>
      (a.path ?? []).forEach((p, k) => {
        const [sx, sy] = this.view.toScreen(new THREE.Vector3(p.at[0], 0, p.at[1]));
        const d = Math.hypot(sx - x, sy - y);
        if (d < bestD) ((bestD = d), (best = [i, k]));
      }),
    );
    return best;
  }

  private click(g: THREE.Vector3): void {
    const at: [number, number] = [round(g.x, 3), round(g.z, 3)];
    if (this.tool === 'place-actor') {
      const model = $<HTMLSelectElement>('actor-model').value || 'mannequin.3ds';
      const names = new Set(this.scene.actors.map((a) => a.name));
      let n = this.scene.actors.length + 1;
      while (names.has(`actor ${n}`)) n++;
      const ok = this.edit((s) => s.actors.push({ name: `actor ${n}`, model, path: [{ at }, { at: [...at], action: 'stand', frames: 30 }] }));
      if (ok) {
        this.actor = this.scene.actors.length - 1;
        this.autoHold.add(this.actor);
        this.setTool('add-point');
        this.rebuild();
      }
    } else if (this.tool === 'add-point') {
      const a = this.scene.actors[this.actor];
      if (!a?.path) return this.onToast('this actor replays recorded input: give it a path by removing and adding it again');
      const auto = this.autoHold.has(this.actor);
      if (this.edit((s) => {
        const path = s.actors[this.actor].path!;
        if (auto) path.pop();
        path.push({ at, action: 'walk', speed: this.defaultSpeed('walk') });
      })) {
        this.autoHold.delete(this.actor);
        this.point = this.scene.actors[this.actor].path!.length - 1;
        this.rebuild();
      }
    } else if (this.tool === 'measure') {
      if (this.measure.length >= 2) this.measure = [];
      this.measure.push(g.clone());
      this.drawMeasure();
      this.renderMeasure();
    } else if (this.tool === 'label') {
      const text = $<HTMLInputElement>('label-text').value.trim() || 'label';
      this.edit((s) => s.labels.push({ text, at: [at[0], 1.8, at[1]] }));
      this.setTool('none');
    }
  }

  private drawMeasure(): void {
    this.overlay.children.filter((c) => c.userData.measure).forEach((c) => this.overlay.remove(c));
    const pts = this.measure.map((p) => p.clone().setY(0.03));
    if (!pts.length) return;
    const line = new THREE.Line(new THREE.BufferGeometry().setFromPoints(pts.length > 1 ? pts : [pts[0], pts[0]]), new THREE.LineBasicMaterial({ color: 0xffffff, depthTest: false }));
    line.userData.measure = true;
    this.overlay.add(line);
    this.view.invalidate();
  }

  private movePoint(a: number, k: number, g: THREE.Vector3): void {
    const at: [number, number] = [round(g.x, 3), round(g.z, 3)];
    this.edit((s) => {
      const path = s.actors[a].path!;
      const old = path[k].at;
      // An in-place entry that follows stays with its point.
      for (let j = k; j < path.length && (j === k || ((path[j].action === 'stand' || path[j].action === 'mark-time') && path[j].at[0] === old[0] && path[j].at[1] === old[1])); j++) path[j].at = [...at];
    });
    [this.actor, this.point] = [a, k];
    this.rebuild();
  }

  setTool(tool: SceneMode['tool']): void {
    this.tool = tool;
    $('add-point').classList.toggle('active', tool === 'add-point');
    $('measure').classList.toggle('active', tool === 'measure');
    $('scene-note').textContent =
      tool === 'place-actor' ? 'click on the ground where the actor starts' : tool === 'add-point' ? 'click on the ground to add path points (Esc to stop)' : tool === 'label' ? 'click where the label goes' : '';
    if (tool === 'measure') this.measure = [];
    this.renderMeasure();
  }

  deletePoint(): void {
    const a = this.scene.actors[this.actor];
    if (!a?.path || this.point < 1) return this.onToast('select a path point (not the start) first');
    if (a.path.length <= 2) return this.onToast('a path keeps two points; remove the actor instead');
    this.edit((s) => s.actors[this.actor].path!.splice(this.point, 1));
    this.point = -1;
    this.rebuild();
  }

  addHold(): void {
    const a = this.scene.actors[this.actor];
    if (!a?.path) return;
    const k = this.point >= 0 ? this.point : a.path.length - 1;
    this.edit((s) => s.actors[this.actor].path!.splice(k + 1, 0, { at: [...a.path![k].at], action: 'stand', frames: 30 }));
  }

  // --- playback -------------------------------------------------------------------------

  play(on = !this.playing): void {
    this.playing = on;
    $('scene-play').textContent = on ? 'Pause' : 'Play';
    if (!on) return this.autosave();
    if (this.t >= this.stage.end) this.t = 0;
    let last = performance.now();
    const tick = (now: number) => {
      if (!this.playing) return;
      this.t += (now - last) / 1000;
      last = now;
      if (this.t >= this.stage.end) {
        this.t = this.stage.end;
        this.show();
        return this.play(false);
      }
      this.show();
      requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  }

  // --- live control ---------------------------------------------------------------------

  startLive(): void {
    if (!this.scene.actors.length) return void (this.live = null);
    this.live = { actor: this.actor, commands: [], t0: performance.now(), recording: false, last: null, held: new Set() };
    $('record').textContent = 'Record';
    cancelAnimationFrame(this.frameReq);
    const tick = () => {
      if (!this.live || this.mode !== 'control') return;
      this.stepLive();
      this.frameReq = requestAnimationFrame(tick);
    };
    this.frameReq = requestAnimationFrame(tick);
  }

  stopLive(): void {
    cancelAnimationFrame(this.frameReq);
    this.live = null;
  }

  private liveStep(): number {
    return Math.floor(((performance.now() - this.live!.t0) / 1000) * LIVE_HZ);
  }

  private stepLive(): void {
    const l = this.live!;
    const seconds = (performance.now() - l.t0) / 1000;
    const r = JSON.parse(this.stage.live(l.actor, JSON.stringify(l.commands), seconds));
    l.last = r;
    place(this.groups[l.actor], new Float32Array(r.matrices));
    // The others play their schedules on the same clock.
    this.t = Math.min(seconds, this.stage.end);
    this.scene.actors.forEach((_, a) => a !== l.actor && place(this.groups[a], this.stage.matrices(a, this.t)));
    this.renderClock();
    $('scene-clock').textContent = seconds.toFixed(2);
    $('scene-frame').textContent = String(Math.round(seconds * this.scene.fps));
    this.view.invalidate();
  }

  private command(c: string): void {
    const l = this.live;
    if (!l) return;
    const step = this.liveStep();
    const last = l.commands[l.commands.length - 1];
    // Two commands in one step: the later one wins, as the controller reads them in order.
    if (last && last.step > step) return;
    l.commands.push({ step, command: c });
  }

  /** What the keys mean in control mode; returns whether the key was one of them. */
  key(e: KeyboardEvent, down: boolean): boolean {
    if (this.mode !== 'control' || !this.live) return false;
    const k = e.key.length === 1 ? e.key.toLowerCase() : e.key;
    const held = this.live.held;
    const was = held.has(k);
    if (down) held.add(k);
    else held.delete(k);
    if (down && was && k !== 'Shift') return ['w', 'a', 'd', 's', 'ArrowUp', 'ArrowLeft', 'ArrowRight', 'ArrowDown', ' ', 'm'].includes(k);
    const forward = held.has('w') || held.has('ArrowUp');
    const go = () => this.command(held.has('Shift') ? 'run' : 'walk');
    switch (k) {
      case 'w':
      case 'ArrowUp':
        if (down) go();
        else if (!forward) this.command('stop');
        return true;
      case 'Shift':
        if (forward) go();
        return true;
      case 'a':
      case 'ArrowLeft':
        this.command(down ? 'turn-left' : held.has('d') || held.has('ArrowRight') ? 'turn-right' : 'straight');
        return true;
      case 'd':
      case 'ArrowRight':
        this.command(down ? 'turn-right' : held.has('a') || held.has('ArrowLeft') ? 'turn-left' : 'straight');
        return true;
      case 's':
      case 'ArrowDown':
        if (down) this.command('stop');
        return true;
      case ' ':
        if (down) this.command('jump');
        return true;
      case 'm':
        if (down) this.command('mark-time');
        return true;
      case 'Tab':
        if (down) this.selectActor((this.actor + 1) % this.scene.actors.length);
        return true;
    }
    return false;
  }

  /** Record: start afresh from the actor's live start; stop: the commands become its input. */
  toggleRecord(): void {
    if (!this.live) return;
    if (!this.live.recording) {
      this.startLive();
      this.live!.recording = true;
      $('record').textContent = 'Stop recording';
      $('live-note').textContent = 'recording: drive with the keys';
      return;
    }
    const { actor, commands } = this.live;
    const end = this.live.last;
    const start = [...this.stage.live_start(actor)] as [number, number];
    const ok = this.edit((s) => {
      const a = s.actors[actor];
      delete a.path;
      a.input = commands.length ? commands : [{ step: 0, command: 'stop' }];
      a.start = start;
    });
    $('record').textContent = 'Record';
    $('live-note').textContent = ok ? `recorded ${commands.length} commands; they replay in Scene mode${end ? ` (ended at ${fmt(end)})` : ''}` : '';
    $('live-note').dataset.end = end ? JSON.stringify([end.x, end.y, end.z]) : '';
    this.startLive();
  }

  // --- exports --------------------------------------------------------------------------

  /** The view over the whole timeline as WebM with the clock burned in (real time). */
  async recordVideo(download: (b: Blob, name: string) => void): Promise<void> {
    const gl = this.view.renderer.domElement;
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
    const end = this.stage.end;
    await new Promise<void>((finish) => {
      const frame = () => {
        this.t = Math.min(end, (performance.now() - t0) / 1000);
        this.show();
        this.view.renderer.render(this.view.scene, this.view.camera);
        g.drawImage(gl, 0, 0);
        const fps = this.scene.fps;
        const text = `t = ${this.t.toFixed(2)} s   frame ${Math.round(this.t * fps)}`;
        g.font = `${Math.round(c.height / 24)}px monospace`;
        g.fillStyle = 'rgba(0,0,0,0.6)';
        g.fillRect(10, 10, g.measureText(text).width + 20, c.height / 24 + 16);
        g.fillStyle = '#ffffff';
        g.fillText(text, 20, 10 + c.height / 24 + 2);
        if (this.t >= end) return finish();
        requestAnimationFrame(frame);
      };
      requestAnimationFrame(frame);
    });
    rec.stop();
    await done;
    delete document.body.dataset.busy;
    download(new Blob(chunks, { type: 'video/webm' }), 'scene.webm');
  }
}

function place(groups: THREE.Group[] | undefined, m: Float32Array): void {
  groups?.forEach((g, i) => {
    g.matrix.fromArray(m, i * 16);
    g.matrixWorldNeedsUpdate = true;
  });
}

function label(text: string, at: THREE.Vector3): THREE.Sprite {
  const c = Object.assign(document.createElement('canvas'), { width: 256, height: 64 });
  const g = c.getContext('2d')!;
  g.fillStyle = 'rgba(20,24,28,0.75)';
  g.fillRect(0, 0, 256, 64);
  g.fillStyle = '#ffe080';
  g.font = '28px sans-serif';
  g.textAlign = 'center';
  g.textBaseline = 'middle';
  g.fillText(text, 128, 32, 240);
  const s = new THREE.Sprite(new THREE.SpriteMaterial({ map: new THREE.CanvasTexture(c), depthTest: false }));
  s.position.copy(at);
  s.scale.set(1.2, 0.3, 1);
  s.renderOrder = 6;
  return s;
}
