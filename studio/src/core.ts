// The core, built for the browser (crates/actorkit-wasm): every stage runs there; this file only
// gives its JSON answers TypeScript shapes.
import init, { Session, Stage, locomotion } from '../pkg/actorkit_wasm.js';

export { Session, Stage };

export async function loadCore(): Promise<void> {
  await init();
}

/** The core's locomotion numbers (crates/actorkit/src/motion/locomotion.rs), read once. */
export interface Locomotion {
  live_hz: number;
  live_speeds_mps: [number, number];
  walk_mps: [number, number];
  run_mps: [number, number];
}
let numbers: Locomotion | null = null;
export function locomotionNumbers(): Locomotion {
  return (numbers ??= JSON.parse(locomotion()) as Locomotion);
}

export type Vec3 = [number, number, number];
/** Anatomical angles in degrees, as the rig report gives them: [bend, askew, roll]. */
export type Angles = [number, number, number];
export interface Pose {
  root: Vec3;
  joints: Record<string, Angles>;
}
export const AXES = ['bend', 'askew', 'roll'] as const;
export type Axis = (typeof AXES)[number];

export interface JointInfo {
  name: string;
  kind: string;
  side: string;
  parent: string | null;
  part: string;
  position: Vec3;
  found_by: string;
  limits: Partial<Record<Axis, [number, number]>>;
  rest: Record<Axis, number>;
  frame: Record<Axis, Vec3>;
  end?: Vec3;
}
export interface PartInfo {
  name: string;
  object: string;
  triangles: number;
  role: 'body' | 'accessory' | 'scenery';
  joint: string | null;
}
export interface Report {
  root: string | null;
  height: number;
  facing: string;
  humanoid: boolean;
  body_plan: string;
  legs: string[][];
  unit_guess: { unit: string; metres_per_unit: number; height_m: number };
  limits_profile: string;
  warnings: string[];
  notes: string[];
  found: Record<string, number>;
  parts: PartInfo[];
  joints: JointInfo[];
}
export interface ClipInfo {
  name: string;
  fps: number;
  interp: string;
  planted: boolean;
  last_frame: number;
  keys: number[];
}
export interface Clamp {
  joint: string;
  axis: Axis;
  by_deg: number;
  frame?: number;
}
export interface ProjectFile {
  version: number;
  model: string;
  rig: { root?: string; height?: number; limits?: unknown };
  clips: { name: string; keys: (Pose & { frame: number })[] }[];
}

/** Model files handed to the core: the main file and the ones it refers to (.mtl, .bin, textures). */
export interface ModelFiles {
  name: string;
  files: { name: string; bytes: Uint8Array }[];
}

export const MODEL_EXTENSIONS = ['.3ds', '.prj', '.obj', '.gltf', '.glb'];
export const isModel = (name: string) => MODEL_EXTENSIONS.some((e) => name.toLowerCase().endsWith(e));
export const isProject = (name: string) => name.toLowerCase().endsWith('.json');
