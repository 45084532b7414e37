// The viewport: draws the actor the core rigged and posed. A pose is one matrix per part (from the
// core), then one skin matrix per joint; joints, bones, loops and frames ride on their parts. A
// part cut at inferred joints (a whole leg) is smooth-skinned: its vertices blend the skin
// matrices of up to four joints by the core's weights (linear blend skinning), so the knee bends.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import type { Report, Session } from './core';

export interface Toggles {
  loops: boolean;
  joints: boolean;
  bones: boolean;
  frames: boolean;
  accessories: boolean;
  onion: boolean;
  /** The camera keeps the actor in view as its motion carries it away. */
  follow: boolean;
}

const BACKGROUND = 0x2b3038;
const PALETTE = [0xc8a27a, 0x7aa6c8, 0x9cc87a, 0xc87aa0, 0xc8c07a, 0x8a7ac8, 0x7ac8b8, 0xc8877a];

/** A smooth-skinned part: its bind positions, 4 joints and 4 weights per vertex, and its mesh. */
interface Smooth {
  part: number;
  bind: Float32Array;
  weights: Float32Array;
  geometry: THREE.BufferGeometry;
}

interface Actor {
  smooth: Smooth[];
  groups: THREE.Group[];
  ghosts: [THREE.Group[], THREE.Group[]];
  meshes: THREE.Mesh[];
  joints: THREE.Mesh[];
  jointPart: number[];
  overlays: { loops: THREE.Object3D[]; bones: THREE.Object3D[]; frames: THREE.Object3D[]; joints: THREE.Object3D[] };
  accessory: boolean[];
  size: number;
}

export class View {
  readonly renderer: THREE.WebGLRenderer;
  readonly scene = new THREE.Scene();
  readonly camera = new THREE.PerspectiveCamera(40, 1, 0.01, 1000);
  readonly controls: OrbitControls;
  private actor: Actor | null = null;
  private root = new THREE.Group();
  /** What the scene modes draw (the editor's actor is hidden meanwhile). */
  readonly sceneRoot = new THREE.Group();
  private selected = -1;
  private dirty = true;
  toggles: Toggles = { loops: false, joints: true, bones: true, frames: false, accessories: true, onion: false, follow: true };
  /** Where the followed actor's root was last (ground x, z). */
  private followed: [number, number] | null = null;
  /** Called when the user clicks a part or joint: the joint index (or -1 for empty space). */
  onPick: (joint: number) => void = () => {};

  /** The floor grid: 20 cells, each a power of ten metres near the actor's height. */
  grid = new THREE.GridHelper(20, 20, 0x59606b, 0x3b4049);

  /** Scales the floor grid to an actor `height` metres tall (a 1.7 m person: 1 m cells; a 764 m
   * knight: 100 m; a 2 cm ant: 1 cm). */
  setGridFor(height: number): void {
    const cell = 10 ** Math.floor(Math.log10(Math.max(1e-3, height)));
    this.grid.scale.setScalar(cell);
    this.grid.userData.cell = cell;
    this.invalidate();
  }

  constructor(private readonly host: HTMLElement) {
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
    this.renderer.setClearColor(BACKGROUND);
    host.appendChild(this.renderer.domElement);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x404850, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 1.8);
    sun.position.set(2, 4, 3);
    this.scene.add(sun);
    this.scene.add(this.grid, this.root, this.sceneRoot);
    this.sceneRoot.visible = false;
    this.camera.position.set(2.2, 1.6, 3.2);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.target.set(0, 0.9, 0);
    this.controls.addEventListener('change', () => (this.dirty = true));
    new ResizeObserver(() => this.resize()).observe(host);
    this.resize();
    this.listenForPicks();
    const loop = () => {
      if (this.dirty) {
        this.dirty = false;
        this.renderer.render(this.scene, this.camera);
      }
      requestAnimationFrame(loop);
    };
    requestAnimationFrame(loop);
  }

  private resize(): void {
    const w = Math.max(1, this.host.clientWidth);
    const h = Math.max(1, this.host.clientHeight);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.dirty = true;
  }

  private listenForPicks(): void {
    const el = this.renderer.domElement;
    let down: [number, number] | null = null;
    el.addEventListener('pointerdown', (e) => (down = [e.clientX, e.clientY]));
    el.addEventListener('pointerup', (e) => {
      if (!down || Math.hypot(e.clientX - down[0], e.clientY - down[1]) > 4 || !this.actor || !this.root.visible) return;
      down = null;
      const r = el.getBoundingClientRect();
      const ndc = new THREE.Vector2(((e.clientX - r.left) / r.width) * 2 - 1, -((e.clientY - r.top) / r.height) * 2 + 1);
      const ray = new THREE.Raycaster();
      ray.setFromCamera(ndc, this.camera);
      const a = this.actor;
      const hits = ray.intersectObjects([...a.joints.filter((j) => j.visible), ...a.meshes.filter((m) => m.visible)], false);
      const hit = hits[0]?.object;
      if (!hit) return this.onPick(-1);
      const j = a.joints.indexOf(hit as THREE.Mesh);
      this.onPick(j >= 0 ? j : (hit.userData.joint as number));
    });
  }

  /** Builds the actor's meshes and overlays from the session's geometry and rig report. */
  setActor(s: Session, report: Report): void {
    this.root.clear();
    const { groups, meshes, geometries, accessory, smooth, box } = this.addParts(s, report);
    const size = Math.max(0.1, box.getSize(new THREE.Vector3()).length());
    const overlays = { loops: [] as THREE.Object3D[], bones: [] as THREE.Object3D[], frames: [] as THREE.Object3D[], joints: [] as THREE.Object3D[] };
    addLoops(s, groups, overlays.loops);
    const { joints, jointPart } = addSkeleton(report, groups, size, overlays);
    // Onion skins: the same geometry, faint, at neighbouring frames.
    // (smooth parts' ghosts are rigid copies: the live mesh deforms in place).
    const ghost = (color: number) => this.addGhost(geometries, smooth, color);
    this.actor = { smooth, groups, ghosts: [ghost(0x60a0ff), ghost(0xff8060)], meshes, joints, jointPart, overlays, accessory, size };
    this.selected = -1;
    this.applyToggles();
    this.frameAll();
  }

  /** One group per part (placed by its matrix), its mesh coloured as the file says; smooth parts
   * keep their bind positions and weights for skinning. */
  private addParts(s: Session, report: Report) {
    const n = s.part_count;
    const groups: THREE.Group[] = [];
    const meshes: THREE.Mesh[] = [];
    const geometries: THREE.BufferGeometry[] = [];
    const accessory: boolean[] = [];
    const smooth: Smooth[] = [];
    const box = new THREE.Box3();
    for (let i = 0; i < n; i++) {
      const g = new THREE.BufferGeometry();
      const bind = s.part_positions(i);
      g.setAttribute('position', new THREE.BufferAttribute(bind.slice(), 3));
      const weights = s.part_weights(i);
      if (weights.length) smooth.push({ part: i, bind, weights, geometry: g });
      g.setIndex(new THREE.BufferAttribute(s.part_triangles(i), 1));
      g.computeVertexNormals();
      g.computeBoundingBox();
      geometries.push(g);
      const c = s.part_color(i);
      const joint = s.part_joint(i);
      const color = c.length === 3 ? new THREE.Color().setRGB(c[0], c[1], c[2], THREE.LinearSRGBColorSpace) : new THREE.Color(PALETTE[(joint + 8) % 8]);
      const role = report.parts[i]?.role ?? 'body';
      const mesh = new THREE.Mesh(g, new THREE.MeshStandardMaterial({ color, roughness: 0.75, flatShading: true, side: THREE.DoubleSide }));
      mesh.userData.joint = joint;
      const group = new THREE.Group();
      group.matrixAutoUpdate = false;
      group.add(mesh);
      this.root.add(group);
      groups.push(group);
      meshes.push(mesh);
      accessory.push(role === 'accessory');
      if (role !== 'scenery') box.union(g.boundingBox!);
    }
    return { groups, meshes, geometries, accessory, smooth, box };
  }

  /** A faint copy of every part, hidden until the onion skins are shown. */
  private addGhost(geometries: THREE.BufferGeometry[], smooth: Smooth[], color: number): THREE.Group[] {
    return geometries.map((g0, i) => {
      const g = smooth.some((x) => x.part === i) ? g0.clone() : g0;
      const group = new THREE.Group();
      group.matrixAutoUpdate = false;
      group.add(new THREE.Mesh(g, new THREE.MeshBasicMaterial({ color, transparent: true, opacity: 0.18, depthWrite: false })));
      group.visible = false;
      this.root.add(group);
      return group;
    });
  }

  /** Poses the actor: 16 floats (column-major) per part, then 16 per joint (skin matrices). */
  setMatrices(m: Float32Array): void {
    this.place(this.actor?.groups ?? [], m);
    if (this.actor) this.skin(this.actor, m);
  }

  /** Deforms the smooth parts: each vertex by its weighted joints' skin matrices, expressed in its
   * part's own placement (the group draws it there, with the overlays riding on it). */
  private skin(a: Actor, m: Float32Array): void {
    const parts = a.groups.length;
    const joint = (j: number) => new THREE.Matrix4().fromArray(m, (parts + j) * 16);
    const cache = new Map<number, THREE.Matrix4>();
    const at = (j: number) => cache.get(j) ?? cache.set(j, joint(j)).get(j)!;
    const v = new THREE.Vector3();
    const sum = new THREE.Vector3();
    for (const sp of a.smooth) {
      const back = new THREE.Matrix4().fromArray(m, sp.part * 16).invert();
      const pos = sp.geometry.getAttribute('position') as THREE.BufferAttribute;
      for (let k = 0; k < pos.count; k++) {
        sum.set(0, 0, 0);
        for (let c = 0; c < 4; c++) {
          const w = sp.weights[k * 8 + 4 + c];
          if (w <= 0) continue;
          v.fromArray(sp.bind, k * 3).applyMatrix4(at(sp.weights[k * 8 + c]));
          sum.addScaledVector(v, w);
        }
        sum.applyMatrix4(back);
        pos.setXYZ(k, sum.x, sum.y, sum.z);
      }
      pos.needsUpdate = true;
      sp.geometry.computeBoundingSphere();
    }
  }

  /** Ghosts before / after (null hides them). */
  setOnion(before: Float32Array | null, after: Float32Array | null): void {
    if (!this.actor) return;
    [before, after].forEach((m, k) => {
      const gs = this.actor!.ghosts[k];
      gs.forEach((g) => (g.visible = !!m && this.toggles.onion));
      if (m) this.place(gs, m);
    });
    this.dirty = true;
  }

  private place(groups: THREE.Group[], m: Float32Array): void {
    groups.forEach((g, i) => {
      g.matrix.fromArray(m, i * 16);
      g.matrixWorldNeedsUpdate = true;
    });
    this.dirty = true;
  }

  select(joint: number): void {
    if (!this.actor) return;
    const a = this.actor;
    a.joints.forEach((m, i) => ((m.material as THREE.MeshBasicMaterial).color.set(i === joint ? 0xff3030 : 0xffd060)));
    a.meshes.forEach((m) => {
      const mat = m.material as THREE.MeshStandardMaterial;
      mat.emissive.set(joint >= 0 && m.userData.joint === joint ? 0x553300 : 0x000000);
    });
    this.selected = joint;
    this.dirty = true;
  }

  applyToggles(): void {
    if (!this.actor) return;
    const t = this.toggles;
    const a = this.actor;
    a.overlays.loops.forEach((o) => (o.visible = t.loops));
    a.overlays.joints.forEach((o) => (o.visible = t.joints));
    a.overlays.bones.forEach((o) => (o.visible = t.bones));
    a.overlays.frames.forEach((o) => (o.visible = t.frames));
    a.meshes.forEach((m, i) => (m.visible = t.accessories || !a.accessory[i]));
    if (!t.onion) a.ghosts.flat().forEach((g) => (g.visible = false));
    this.dirty = true;
  }

  frameAll(): void {
    const box = new THREE.Box3();
    this.actor?.groups.forEach((g, i) => {
      if (this.actor!.accessory[i] && !this.toggles.accessories) return;
      g.updateMatrixWorld(true);
      box.expandByObject(g.children[0]);
    });
    if (box.isEmpty()) return;
    const c = box.getCenter(new THREE.Vector3());
    const r = Math.max(0.1, box.getSize(new THREE.Vector3()).length() / 2);
    const dist = r / Math.sin(THREE.MathUtils.degToRad(this.camera.fov / 2));
    const dir = new THREE.Vector3(0.55, 0.35, 0.9).normalize();
    this.camera.position.copy(c).addScaledVector(dir, dist);
    this.camera.near = dist / 100;
    this.camera.far = dist * 100;
    this.camera.updateProjectionMatrix();
    this.controls.target.copy(c);
    this.controls.update();
    this.dirty = true;
  }

  /** Moves the camera and its target with the actor's root over the ground (x, z), so a walk
   * stays in view; `null` forgets where it was (a new clip). */
  follow(root: [number, number] | null): void {
    if (!root || !this.toggles.follow) return void (this.followed = root);
    const [x0, z0] = this.followed ?? root;
    const d = new THREE.Vector3(root[0] - x0, 0, root[1] - z0);
    this.followed = root;
    if (d.lengthSq() === 0) return;
    this.controls.target.add(d);
    this.camera.position.add(d);
    this.controls.update();
    this.dirty = true;
  }

  /** Edit mode shows the editor's actor; the scene modes show the scene. */
  setEditorVisible(on: boolean): void {
    this.root.visible = on;
    this.sceneRoot.visible = !on;
    this.dirty = true;
  }

  invalidate(): void {
    this.dirty = true;
  }

  /** Where a pointer event meets the ground (y = 0), if it does. */
  groundAt(clientX: number, clientY: number): THREE.Vector3 | null {
    const r = this.renderer.domElement.getBoundingClientRect();
    const ndc = new THREE.Vector2(((clientX - r.left) / r.width) * 2 - 1, -((clientY - r.top) / r.height) * 2 + 1);
    const ray = new THREE.Raycaster();
    ray.setFromCamera(ndc, this.camera);
    const hit = new THREE.Vector3();
    return ray.ray.intersectPlane(new THREE.Plane(new THREE.Vector3(0, 1, 0), 0), hit) ? hit : null;
  }

  /** Screen position (client pixels) of a world point. */
  toScreen(p: THREE.Vector3): [number, number] {
    const r = this.renderer.domElement.getBoundingClientRect();
    const v = p.clone().project(this.camera);
    return [r.left + ((v.x + 1) / 2) * r.width, r.top + ((1 - v.y) / 2) * r.height];
  }

  get selectedJoint(): number {
    return this.selected;
  }
}

/** Boundary loops, on the part they bound. */
function addLoops(s: Session, groups: THREE.Group[], out: THREE.Object3D[]): void {
  const seg = s.loop_segments();
  const segPart = s.loop_parts();
  for (let i = 0; i < groups.length; i++) {
    const pts: number[] = [];
    segPart.forEach((p, k) => {
      if (p === i) for (let c = 0; c < 6; c++) pts.push(seg[k * 6 + c]);
    });
    if (!pts.length) continue;
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.Float32BufferAttribute(pts, 3));
    const lines = new THREE.LineSegments(g, new THREE.LineBasicMaterial({ color: 0x40e0ff, depthTest: false }));
    lines.renderOrder = 2;
    groups[i].add(lines);
    out.push(lines);
  }
}

/** Joints (on their own part), bones parent → joint (on the parent's part), leaf ends, and each
 * joint's anatomical axes. */
function addSkeleton(report: Report, groups: THREE.Group[], size: number, overlays: Actor['overlays']) {
  const jointIndex = new Map(report.joints.map((j, i) => [j.name, i]));
  const partIndex = new Map(report.parts.map((p, i) => [p.name, i]));
  const jointPart = report.joints.map((j) => partIndex.get(j.part) ?? 0);
  const r = size * 0.008;
  const joints: THREE.Mesh[] = [];
  report.joints.forEach((j, i) => {
    const m = new THREE.Mesh(new THREE.SphereGeometry(r, 12, 8), new THREE.MeshBasicMaterial({ color: 0xffd060, depthTest: false }));
    m.position.set(...j.position);
    m.renderOrder = 3;
    groups[jointPart[i]].add(m);
    joints.push(m);
    overlays.joints.push(m);
    const from = j.parent !== null ? report.joints[jointIndex.get(j.parent)!] : null;
    const boneMat = new THREE.LineBasicMaterial({ color: 0xffa040, depthTest: false });
    if (from) {
      const g = new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(...from.position), new THREE.Vector3(...j.position)]);
      const line = new THREE.Line(g, boneMat);
      line.renderOrder = 2;
      groups[jointPart[jointIndex.get(from.name)!]].add(line);
      overlays.bones.push(line);
    }
    if (j.end) {
      const g = new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(...j.position), new THREE.Vector3(...j.end)]);
      const line = new THREE.Line(g, boneMat);
      line.renderOrder = 2;
      groups[jointPart[i]].add(line);
      overlays.bones.push(line);
    }
    // The joint's anatomical axes: bend red, askew green, roll blue (in its parent's frame).
    const host = from ? groups[jointPart[jointIndex.get(from.name)!]] : groups[jointPart[i]];
    (['bend', 'askew', 'roll'] as const).forEach((axis, k) => {
      const d = new THREE.Vector3(...j.frame[axis]).multiplyScalar(size * 0.05);
      const p = new THREE.Vector3(...j.position);
      const g = new THREE.BufferGeometry().setFromPoints([p, p.clone().add(d)]);
      const line = new THREE.Line(g, new THREE.LineBasicMaterial({ color: [0xff5050, 0x50ff50, 0x5080ff][k], depthTest: false }));
      line.renderOrder = 2;
      host.add(line);
      overlays.frames.push(line);
    });
  });
  return { joints, jointPart };
}
