// The shapes of WIF import and export: the draft read from a file, the problems found in it and
// the error thrown when a file cannot be used. No behaviour lives here; read.ts and write.ts
// produce and consume these types.
import type { WeavePattern } from '../params.ts';

/** A problem found in a WIF file: a warning for what was repaired, an error for what makes it unusable. */
export interface WifProblem {
  severity: 'warning' | 'error';
  /** 1-based line in the file, when it has one. */
  line?: number;
  section?: string;
  message: string;
}

/** A WIF file that cannot be used: names the file, the line and what was wrong. */
export class WifError extends Error {
  constructor(
    readonly file: string,
    readonly line: number | undefined,
    readonly reason: string,
  ) {
    super(line === undefined ? `${file}: ${reason}` : `${file}:${line}: ${reason}`);
    this.name = 'WifError';
  }
}

/** Largest drawdown accepted, crossings per side (ends and picks); larger drafts are refused, never truncated. */
export const WIF_MAX_THREADS = 1024;

/**
 * A draft read from a WIF file. The drawdown is the whole draft, up to WIF_MAX_THREADS a side: it
 * may be larger than the material's MAX_PATTERN_SIZE, and the caller decides what to do with it
 * (take a repeat, refuse, tile).
 */
export interface WifDraft {
  file: string;
  /** [WIF] / [TEXT] Title. */
  title?: string;
  /** [WIF] Source Program (and its version). */
  sourceProgram?: string;
  ends: number;
  picks: number;
  shafts: number;
  treadles: number;
  risingShed: boolean;
  /** How the drawdown was got: from threading + tie-up + treadling, or from a liftplan. */
  from: 'treadling' | 'liftplan';
  /** pick 1 first (rows[0]), end 1 leftmost (rows[j][0]); 1 = warp on top. */
  drawdown: WeavePattern;
  /**
   * The file's own draft as written, so an editor can open it as the weaver drew it (readWif always
   * fills these; optional for drafts made by hand). Each list is ascending, empty for none.
   * threading[i]: the shafts of end i + 1 (length = ends). When `from` is 'treadling': tieup[t - 1],
   * the shafts treadle t moves (length = treadles), and treadling[j], the treadles pressed at pick
   * j + 1 (length = picks). When `from` is 'liftplan': liftplan[j], the shafts moved at pick j + 1
   * (length = picks). Moved shafts rise on a rising shed and sink on a sinking one (`risingShed`).
   */
  threading?: number[][];
  tieup?: number[][];
  treadling?: number[][];
  liftplan?: number[][];
  /** sRGB '#rrggbb' per end / per pick when the file gives colours (else undefined). */
  warpColours?: string[];
  weftColours?: string[];
  /** Thread spacing and thickness per end / pick in centimetres where the file gives them (units converted). */
  warpSpacingCm?: number[];
  weftSpacingCm?: number[];
  warpThicknessCm?: number[];
  weftThicknessCm?: number[];
  /** The file's declared units ('centimeters', 'inches', 'decipoints'), when given. */
  units?: string;
  /** Warnings (errors throw WifError). */
  problems: WifProblem[];
}
