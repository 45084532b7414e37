// Scene and control modes (paper Fig. 6b–d): actors on path points, props, labels, witness
// cameras on one timeline, and actors driven live from the keyboard. The scene is the core's JSON
// (docs/scene.md); the core's Stage schedules, animates, reports and exports it; this file edits
// the JSON and draws what the Stage answers.
import * as THREE from 'three';
import { TransformControls } from 'three/addons/controls/TransformControls.js';
import { Stage } from '../core';
import { History } from '../history';
import * as store from '../store';
import type { View } from '../view';
import * as panels from './panels';
import * as live from './live';
import { nextActorName } from './names';
import { $, round } from '../dom';
import { Kept, fmt, label, pathMarks, place } from './draw';
import { bodiesFirst, castFirst } from './cast';
import type { Jobs } from '../work/jobs';

export interface PathPoint {
  at: [number, number];
  /** A gait, or `clip:NAME`: one of the scene's captured clips. */
  action?: 'walk' | 'run' | 'trot' | 'gallop' | 'wave' | 'mark-time' | 'stand' | `clip:${string}`;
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
  clips?: Record<string, string>; // captured clips path points may play: name → BVH file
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
export interface ActorState {
  x: number;
  y: number;
  z: number;
  heading_deg: number;
  speed_mps: number;
  action: string;
}

const ACTOR_COLORS = [0xe0a030, 0x40b0e0, 0x90d060, 0xe06090, 0xb090f0];

export const EMPTY_SCENE: SceneFile = { version: 1, fps: 30, ground: { size: [40, 40] }, actors: [], props: [], cameras: [], labels: [] };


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
  measure: THREE.Vector3[] = [];
  live: { actor: number; commands: { step: number; command: string }[]; t0: number; recording: boolean; last: ActorState | null; held: Set<string> } | null = null;
  groups: THREE.Group[][] = [];
  overlay = new THREE.Group();
  sightLine: THREE.Line | null = null;
  private saveTimer = 0;
  /** Geometry and materials kept from one rebuild to the next. */
  private kept = new Kept();
  frameReq = 0;
  /** The move gizmo of the selected prop, on a stand-in object at the prop's position. */
  private gizmo: TransformControls;
  private gizmoTarget = new THREE.Object3D();
  onToast: (text: string, info?: boolean) => void = () => {};
  onChange: () => void = () => {}; // after every change of the scene: the App redraws Undo / Redo
  jobs!: Jobs; // the App's worker: it rigs the actors' models
  /** Settles when the scene last set is staged (its models rigged in the worker first). */
  staging: Promise<void> = Promise.resolve();
  /** The cast members the worker rigged, by model and height: it needs them to animate bodies. */
  members = new Map<string, Uint8Array>();
  private sets = 0;

  constructor(readonly view: View) {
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
    const seq = ++this.sets; // a later scene wins over one still waiting for its rigs
    const again = () => this.sets === seq && this.set(next, undoable);
    if (castFirst(this, next, again) || bodiesFirst(this, next, again)) return true;
    const before = JSON.stringify(this.scene);
    try {
      this.schedule = next.actors.length ? JSON.parse(this.stage.set_scene(JSON.stringify(next))) : null;
    } catch (e) {
      this.onToast(e instanceof Error ? e.message : String(e));
      if (this.scene.actors.length) this.stage.set_scene(before);
      return false;
    }
    if (undoable && before !== JSON.stringify(next)) this.history.push(before);
    this.scene = { ...next, props: next.props ?? [], cameras: next.cameras ?? [], labels: next.labels ?? [] }; // a file may leave them out
    this.actor = Math.min(this.actor, Math.max(0, next.actors.length - 1));
    this.rebuild();
    this.autosave();
    this.onChange();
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
    this.kept.forgetGeometry();
    for (const k of [...this.members.keys()]) if (k.startsWith(`${name}@`)) this.members.delete(k); // rigged from the old file
  }

  async restore(): Promise<void> {
    const saved = await store.loadScene();
    if (!saved) return;
    for (const f of saved.files) this.addFile(f.name, f.bytes);
    this.set(JSON.parse(saved.text), false);
    await this.staging;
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
    this.kept.free(root, [this.gizmo.getHelper()]);
    root.clear();
    this.overlay = new THREE.Group();
    root.add(this.overlay);
    this.groups = this.scene.actors.map((actor, a) => {
      const gs: THREE.Group[] = [];
      for (let i = 0; i < this.stage.part_count(a); i++) {
        const g = this.kept.geometry(`${actor.model}@${actor.height ?? ''}#${i}`, () => {
          const g = new THREE.BufferGeometry();
          g.setAttribute('position', new THREE.BufferAttribute(this.stage.part_positions(a, i), 3));
          g.setIndex(new THREE.BufferAttribute(this.stage.part_triangles(a, i), 1));
          return g.computeVertexNormals(), g;
        });
        const c = this.stage.part_color(a, i);
        const color = c.length === 3 ? new THREE.Color().setRGB(c[0], c[1], c[2], THREE.LinearSRGBColorSpace) : new THREE.Color(ACTOR_COLORS[a % ACTOR_COLORS.length]);
        const material = this.kept.material(`part ${color.getHexString()}`, () => new THREE.MeshStandardMaterial({ color, roughness: 0.75, flatShading: true }));
        const mesh = new THREE.Mesh(g, material);
        mesh.userData.actor = a;
        const group = new THREE.Group();
        group.matrixAutoUpdate = false;
        group.add(mesh);
        root.add(group);
        gs.push(group);
      }
      return gs;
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
    this.scene.actors.forEach((actor, a) => {
      const selected = a === this.actor ? this.point : -1;
      for (const m of pathMarks(this.kept, this.stage.path_line(a), actor.path ?? [], ACTOR_COLORS[a % ACTOR_COLORS.length], selected, a)) root.add(m);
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

  renderClock(): void {
    panels.renderClock(this);
  }

  selectedState(): ActorState | null {
    if (!this.scene.actors.length) return null;
    if (this.live && this.live.actor === this.actor && this.live.last) return this.live.last;
    return JSON.parse(this.stage.state(this.actor, this.t));
  }

  renderSight(): void {
    panels.renderSight(this);
  }

  /** Times where the line of sight changes, from the core's sight CSV. */
  renderSightChanges(): void {
    panels.renderSightChanges(this);
  }

  renderMeasure(): void {
    panels.renderMeasure(this);
  }

  applyView(): void {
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
    panels.renderPanels(this);
  }

  renderPropEdit(): void {
    panels.renderPropEdit(this);
  }

  /** The key-event manager: one row per path entry, with the core's schedule beside it. */
  renderPointTable(): void {
    panels.renderPointTable(this);
  }

  prevTime(k: number): number | undefined {
    return panels.prevTime(this, k);
  }

  setAction(k: number, action: PathPoint['action']): void {
    panels.setAction(this, k, action);
  }

  defaultSpeed(action: string): number {
    return panels.defaultSpeed(this, action);
  }

  renderTracks(): void {
    panels.renderTracks(this);
  }

  renderChoices(): void {
    panels.renderChoices(this);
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
      const name = nextActorName(names);
      const ok = this.edit((s) => s.actors.push({ name, model, path: [{ at }, { at: [...at], action: 'stand', frames: 30 }] }));
      // A model new to the scene is rigged in the worker first: select the actor once it is in.
      if (ok) void this.staging.then(() => {
        if (this.scene.actors.at(-1)?.name !== name) return;
        this.actor = this.scene.actors.length - 1;
        this.autoHold.add(this.actor);
        this.setTool('add-point');
        this.rebuild();
      });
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
    live.startLive(this);
  }

  stopLive(): void {
    live.stopLive(this);
  }

  liveStep(): number {
    return live.liveStep(this);
  }

  stepLive(): void {
    live.stepLive(this);
  }

  command(c: string): void {
    live.command(this, c);
  }

  /** What the keys mean in control mode; returns whether the key was one of them. */
  key(e: KeyboardEvent, down: boolean): boolean {
    return live.key(this, e, down);
  }

  /** Record: start afresh from the actor's live start; stop: the commands become its input. */
  toggleRecord(): void {
    live.toggleRecord(this);
  }

  // --- exports --------------------------------------------------------------------------

  /** The view over the whole timeline as WebM with the clock burned in (real time). */
  recordVideo(download: (b: Blob, name: string) => void): Promise<void> {
    return live.recordVideo(this, download);
  }
}

