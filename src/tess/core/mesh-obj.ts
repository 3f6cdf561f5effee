/**
 * Wavefront OBJ of a surface mesh, produced in chunks so the largest meshes stream to disk instead
 * of being built as one string (a 2-million-triangle mesh took 2.4 GB that way): one group
 * `g patch-<index>` per patch, v/vt/vn with the same index per corner. Shared by the command line
 * (`tess surface --out`) and the browser's "Export mesh", so both write the same file.
 */
import type { Mesh } from './mesh.ts';

/** Exact powers of ten (10^k is exact in a double for k <= 22). */
const POW10 = Array.from({ length: 23 }, (_, k) => 10 ** k);

/**
 * The shortest decimal (6 to 9 significant digits) that reads back as the same float32: "1.4", not
 * "1.399999976158142". Integer arithmetic on exact powers of ten for the usual range (a tenth of
 * the time of toPrecision); toPrecision beyond it.
 */
export function formatFloat32(x: number): string {
  if (x === 0) return '0';
  const magnitude = Math.abs(x);
  if (magnitude >= 1e-12 && magnitude < 1e12) {
    const exponent = Math.floor(Math.log10(magnitude));
    for (let digits = 6; digits <= 9; digits++) {
      const shift = digits - 1 - exponent;
      // m / 10^shift (or m * 10^-shift) is the double nearest the decimal, as Number("...") would read it.
      // Halves round away from zero, as toPrecision does.
      const scaled =
        shift >= 0
          ? Math.round(magnitude * POW10[shift]!) / POW10[shift]!
          : Math.round(magnitude / POW10[-shift]!) * POW10[-shift]!;
      const value = x < 0 ? -scaled : scaled;
      if (Math.fround(value) === x) return String(value);
    }
  }
  for (let digits = 6; digits < 9; digits++) {
    const short = Number(x.toPrecision(digits));
    if (Math.fround(short) === x) return String(short);
  }
  return String(Number(x.toPrecision(9)));
}

/** Lines per chunk: about a megabyte of text. */
const CHUNK_LINES = 32_768;

/** The OBJ text in chunks of whole lines (each ends with a newline). */
export function* objChunks(mesh: Mesh, patchCount: number, header = 'Tessellation Lab surface'): Generator<string> {
  const P = mesh.positions,
    N = mesh.normals,
    ST = mesh.params,
    I = mesh.indices;
  const f = formatFloat32;
  let lines: string[] = [`# ${header}`, `# ${P.length / 3} vertices, ${I.length / 3} triangles`];
  const take = (): string => {
    const chunk = `${lines.join('\n')}\n`;
    lines = [];
    return chunk;
  };
  for (let v = 0; v < P.length / 3; v++) {
    lines.push(`v ${f(P[v * 3]!)} ${f(P[v * 3 + 1]!)} ${f(P[v * 3 + 2]!)}`);
    if (lines.length >= CHUNK_LINES) yield take();
  }
  for (let v = 0; v < ST.length / 2; v++) {
    lines.push(`vt ${f(ST[v * 2]!)} ${f(ST[v * 2 + 1]!)}`);
    if (lines.length >= CHUNK_LINES) yield take();
  }
  for (let v = 0; v < N.length / 3; v++) {
    lines.push(`vn ${f(N[v * 3]!)} ${f(N[v * 3 + 1]!)} ${f(N[v * 3 + 2]!)}`);
    if (lines.length >= CHUNK_LINES) yield take();
  }
  // Faces grouped by patch (a triangle's patch is its first corner's), in a counting sort.
  const triangles = I.length / 3;
  const start = new Uint32Array(patchCount + 1);
  for (let k = 0; k < triangles; k++) start[mesh.patchIds[I[k * 3]!]! + 1]!++;
  for (let p = 0; p < patchCount; p++) start[p + 1]! += start[p]!;
  const order = new Uint32Array(triangles);
  const next = start.slice(0, patchCount);
  for (let k = 0; k < triangles; k++) order[next[mesh.patchIds[I[k * 3]!]!]!++] = k;
  for (let p = 0; p < patchCount; p++) {
    lines.push(`g patch-${p}`);
    for (let r = start[p]!; r < start[p + 1]!; r++) {
      const k = order[r]! * 3;
      const a = I[k]! + 1,
        b = I[k + 1]! + 1,
        c = I[k + 2]! + 1;
      lines.push(`f ${a}/${a}/${a} ${b}/${b}/${b} ${c}/${c}/${c}`);
      if (lines.length >= CHUNK_LINES) yield take();
    }
  }
  if (lines.length > 0) yield take();
}

/** The whole OBJ as one string (for small meshes and tests; files stream objChunks). */
export function meshToObj(mesh: Mesh, patchCount: number, header = 'Tessellation Lab surface'): string {
  return [...objChunks(mesh, patchCount, header)].join('');
}
