// Triangles as a set, for the tests: each turned to start at its smallest index (orientation
// kept), as strings, sorted — two lists of the same oriented triangles compare equal.
export function canon(ix: ArrayLike<number>): string[] {
  const out: string[] = [];
  for (let i = 0; i < ix.length; i += 3) {
    const [a, b, c] = [ix[i], ix[i + 1], ix[i + 2]];
    const m = Math.min(a, b, c);
    out.push(m === a ? `${a},${b},${c}` : m === b ? `${b},${c},${a}` : `${c},${a},${b}`);
  }
  return out.sort();
}
