// Names for new things in a scene.
/** A new actor's name as a reconstruction names people: A, B, C, … then A2, B2, …, the first unused. */
export function nextActorName(taken: Set<string>): string {
  for (let round = 1; ; round++) {
    for (let c = 0; c < 26; c++) {
      const name = String.fromCharCode(65 + c) + (round > 1 ? String(round) : '');
      if (!taken.has(name)) return name;
    }
  }
}
