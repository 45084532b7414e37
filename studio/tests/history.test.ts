import { describe, expect, it } from 'vitest';
import { History } from '../src/history';

describe('History', () => {
  it('undoes and redoes whole snapshots, and a new edit drops the redo branch', () => {
    const h = new History();
    h.push('a'); // a → b
    h.push('b'); // b → c
    expect(h.undo('c')).toBe('b');
    expect(h.undo('b')).toBe('a');
    expect(h.undo('a')).toBeUndefined();
    expect(h.redo('a')).toBe('b');
    h.push('b'); // b → d: "c" is gone
    expect(h.canRedo).toBe(false);
    expect(h.undo('d')).toBe('b');
    expect(h.redo('b')).toBe('d');
  });

  it('keeps at most its limit of steps', () => {
    const h = new History(3);
    for (const s of ['1', '2', '3', '4', '5']) h.push(s);
    expect([h.undo('6'), h.undo('5'), h.undo('4'), h.undo('3')]).toEqual(['5', '4', '3', undefined]);
  });
});
