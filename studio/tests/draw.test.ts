// What a scene rebuild keeps and what it frees (no browser: three's objects alone).
import * as THREE from 'three';
import { describe, expect, it } from 'vitest';
import { Kept, pathMarks } from '../src/scene/draw';

/** Counts the dispose events an object sends. */
function disposals(o: THREE.BufferGeometry | THREE.Material): () => number {
  let n = 0;
  o.addEventListener('dispose', () => n++);
  return () => n;
}

describe('Kept', () => {
  it('makes a geometry or material once per key and frees only what it does not keep', () => {
    const kept = new Kept();
    let made = 0;
    const part = () => (made++, new THREE.BoxGeometry());
    const g = kept.geometry('mannequin.3ds@#0', part);
    expect(kept.geometry('mannequin.3ds@#0', part)).toBe(g);
    expect(made).toBe(1);
    const m = kept.material('part ff0000', () => new THREE.MeshBasicMaterial());
    const root = new THREE.Group();
    const own = new THREE.Mesh(new THREE.BoxGeometry(), new THREE.MeshBasicMaterial());
    const skipped = new THREE.Mesh(new THREE.BoxGeometry(), new THREE.MeshBasicMaterial());
    const inGroup = new THREE.Group().add(new THREE.Mesh(g, m), own);
    root.add(inGroup, skipped);
    const [keptG, keptM, ownG, ownM, skipG] = [g, m, own.geometry, own.material, skipped.geometry].map(disposals);
    kept.free(root, [skipped]);
    expect([keptG(), keptM(), ownG(), ownM(), skipG()]).toEqual([0, 0, 1, 1, 0]);
    kept.forgetGeometry();
    expect(keptG()).toBe(1);
    expect(kept.geometry('mannequin.3ds@#0', part)).not.toBe(g);
  });

  it('draws a path as its line at 1 cm and one disc per point, the selected one white', () => {
    const kept = new Kept();
    const path = [{ at: [0, 0] as [number, number] }, { at: [0, 2] as [number, number] }];
    const marks = pathMarks(kept, new Float32Array([0, 0, 0, 1, 0, 2]), path, 0x40b0e0, 1, 3);
    expect(marks.length).toBe(3);
    const line = marks[0] as THREE.Line;
    expect(Array.from(line.geometry.getAttribute('position').array)).toEqual(Array.from(new Float32Array([0, 0.01, 0, 0, 0.01, 1, 0, 0.01, 2])));
    const [a, b] = marks.slice(1) as THREE.Mesh[];
    expect(a.geometry).toBe(b.geometry);
    expect((a.material as THREE.MeshBasicMaterial).color.getHex()).toBe(0x40b0e0);
    expect((b.material as THREE.MeshBasicMaterial).color.getHex()).toBe(0xffffff);
    expect(b.userData.point).toEqual([3, 1]);
    expect([b.position.x, b.position.z]).toEqual([0, 2]);
  });
});
