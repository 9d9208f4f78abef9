/**
 * The cloth's distance constraints and their projection (XPBD, one Gauss-Seidel pass a substep;
 * see clothSolver.ts for the model). The constraints sit on the solver's regular lattice, so they
 * need no index arrays: each family is one offset between particles (1: along u, nu: along v,
 * nu + 1 and nu - 1: the diagonals, 2, 2 nu and longer: bending) over a rectangle of the lattice,
 * with one compliance and a rest length per constraint, and the pass over it is plain arithmetic
 * on the positions.
 */

/**
 * A family of distance constraints on the lattice: particle a = j * nu + i to a + offset, for i in
 * [i0, i1) and j in [j0, j1), rest lengths row-major, one compliance.
 */
export interface Family {
  offset: number;
  i0: number;
  i1: number;
  j0: number;
  j1: number;
  rest: Float32Array;
  compliance: number;
}

/** How the families' rest lengths are chosen, and their compliances (see ClothSolverOptions). */
export interface FamilySettings {
  /** Stretch and shear rest lengths. */
  restLengths: 'flat' | 'drape' | 'initial';
  /** Bending rest lengths. */
  bendRest: 'flat' | 'initial';
  shearCompliance: number;
  bendCompliance: number;
  /** Long-range bending span, lattice spacings (no long-range bending unless 2 < span < nu, nv). */
  longBend: number;
  longBendCompliance: number;
}

/**
 * The lattice's constraint families, in the order they are solved: structural along u and v,
 * shear (both diagonals), bending along u and v, long-range bending along u and v. `x0` is the
 * lattice's rest shape (nu x nv particles), su and sv its flat-cloth spacings, metres.
 */
export function buildFamilies(x0: Float32Array, nu: number, nv: number, su: number, sv: number, s: FamilySettings): Family[] {
  const dist = (a: number, b: number) => Math.hypot(x0[3 * a] - x0[3 * b], x0[3 * a + 1] - x0[3 * b + 1], x0[3 * a + 2] - x0[3 * b + 2]);
  const family = (offset: number, i0: number, i1: number, j0: number, j1: number, flat: number, compliance: number, m: 'flat' | 'drape' | 'initial'): Family => {
    const rest = new Float32Array((i1 - i0) * (j1 - j0));
    let c = 0;
    for (let j = j0; j < j1; j++) {
      for (let i = i0; i < i1; i++) {
        const a = j * nu + i;
        const d = dist(a, a + offset);
        rest[c++] = m === 'initial' ? d : m === 'drape' ? Math.max(flat, d) : flat;
      }
    }
    return { offset, i0, i1, j0, j1, rest, compliance };
  };
  const mode = s.restLengths;
  const bendMode = s.bendRest;
  const diag = Math.hypot(su, sv);
  const L = s.longBend;
  return [
    family(1, 0, nu - 1, 0, nv, su, 0, mode),
    family(nu, 0, nu, 0, nv - 1, sv, 0, mode),
    family(nu + 1, 0, nu - 1, 0, nv - 1, diag, s.shearCompliance, mode),
    family(nu - 1, 1, nu, 0, nv - 1, diag, s.shearCompliance, mode),
    family(2, 0, nu - 2, 0, nv, 2 * su, s.bendCompliance, bendMode),
    family(2 * nu, 0, nu, 0, nv - 2, 2 * sv, s.bendCompliance, bendMode),
    ...(L > 2 && L < nu && L < nv
      ? [family(L, 0, nu - L, 0, nv, L * su, s.longBendCompliance, bendMode), family(L * nu, 0, nu, 0, nv - L, L * sv, s.longBendCompliance, bendMode)]
      : []),
  ];
}

/** Number of constraints of each kind (structural, shear, bending) in buildFamilies' families. */
export function familyCounts(families: readonly Family[]): { structural: number; shear: number; bending: number } {
  const n = (k: number) => families[k].rest.length;
  let bending = 0;
  for (let k = 4; k < families.length; k++) bending += n(k);
  return { structural: n(0) + n(1), shear: n(2) + n(3), bending };
}

/**
 * One Gauss-Seidel pass over a family, on positions x with inverse masses w, rows of nu particles;
 * alphaTilde is the compliance over the substep squared. Along a row, constraints `offset` apart
 * share a particle, so each waits for the one before; the pass takes the row's constraints in
 * `offset` interleaved sweeps where that chain would be tight (offset 1: the even ones, then the
 * odd ones), which lets the processor overlap them (about twice as fast, same convergence).
 */
export function solveFamily(f: Family, x: Float32Array, w: Float32Array, nu: number, alphaTilde: number): void {
  const R = f.rest;
  const off = f.offset;
  const off3 = 3 * off;
  const { i0, i1, j0, j1 } = f;
  const width = i1 - i0;
  const sweeps = off < 4 ? off + 1 : 1;
  for (let j = j0; j < j1; j++) {
    const row = j * nu;
    const base = (j - j0) * width - i0;
    for (let start = 0; start < sweeps; start++) {
      for (let i = i0 + start; i < i1; i += sweeps) {
        const ia = row + i;
        const wa = w[ia];
        const wb = w[ia + off];
        const a3 = 3 * ia;
        const b3 = a3 + off3;
        const dx = x[b3] - x[a3];
        const dy = x[b3 + 1] - x[a3 + 1];
        const dz = x[b3 + 2] - x[a3 + 2];
        const len = Math.sqrt(dx * dx + dy * dy + dz * dz);
        const den = (wa + wb + alphaTilde) * len;
        if (den < 1e-12) continue;
        // Delta lambda = -C / (wa + wb + alpha~), lambda starting at 0 each substep.
        const s = (len - R[base + i]) / den;
        const sa = wa * s;
        const sb = wb * s;
        x[a3] += sa * dx;
        x[a3 + 1] += sa * dy;
        x[a3 + 2] += sa * dz;
        x[b3] -= sb * dx;
        x[b3 + 1] -= sb * dy;
        x[b3 + 2] -= sb * dz;
      }
    }
  }
}
