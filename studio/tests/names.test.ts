import { describe, expect, it } from 'vitest';
import { nextActorName } from '../src/scene/names';

describe('nextActorName', () => {
  it('names actors A, B, C, … then A2, B2, …, the first unused', () => {
    expect(nextActorName(new Set())).toBe('A');
    expect(nextActorName(new Set(['A', 'B']))).toBe('C');
    expect(nextActorName(new Set(['B']))).toBe('A');
    const all = new Set([...Array(26).keys()].map((c) => String.fromCharCode(65 + c)));
    expect(nextActorName(all)).toBe('A2');
    expect(nextActorName(new Set([...all, 'A2']))).toBe('B2');
  });
});
