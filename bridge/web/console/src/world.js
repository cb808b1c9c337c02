// The scenario's world as the bridge serves it: /api/world is rows x cols little-endian float32
// depths [m, positive down; negative = above the surface], row-major, row 0 the north edge
// (x = x_max), col 0 the west edge (y = y_min); cell (r, c) centre:
//   x = x_max - (r + 0.5) res,  y = y_min + (c + 0.5) res.
// Contour lines are computed here by marching squares over the cell centres.

export class World {
  constructor(meta, depths) {
    this.name = meta.name;
    this.rows = meta.rows;
    this.cols = meta.cols;
    this.res = meta.resolution_m;
    this.xMin = meta.x_min_m;
    this.xMax = meta.x_max_m;
    this.yMin = meta.y_min_m;
    this.yMax = meta.y_max_m;
    this.depths = depths;
    let lo = Infinity;
    let hi = -Infinity;
    for (const d of depths) {
      if (!Number.isFinite(d)) continue;
      if (d < lo) lo = d;
      if (d > hi) hi = d;
    }
    this.minDepth = lo;
    this.maxDepth = hi;
  }

  static async load(meta, query = "") {
    if (!meta) return null;
    const response = await fetch(`api/world${query}`);
    if (!response.ok) throw new Error(`/api/world: HTTP ${response.status}`);
    const buffer = await response.arrayBuffer();
    const expected = meta.rows * meta.cols * 4;
    if (buffer.byteLength !== expected) {
      throw new Error(`/api/world: ${buffer.byteLength} bytes, expected rows x cols x 4 = ${expected}`);
    }
    const view = new DataView(buffer);
    const depths = new Float32Array(meta.rows * meta.cols);
    for (let i = 0; i < depths.length; i++) depths[i] = view.getFloat32(4 * i, true);
    return new World(meta, depths);
  }

  cellX(r) {
    return this.xMax - (r + 0.5) * this.res;
  }

  cellY(c) {
    return this.yMin + (c + 0.5) * this.res;
  }

  // Depth of the bottom at (x, y) (bilinear between cell centres), or null outside the world.
  depthAt(x, y) {
    const fr = (this.xMax - x) / this.res - 0.5;
    const fc = (y - this.yMin) / this.res - 0.5;
    if (!(fr >= -0.5 && fc >= -0.5 && fr <= this.rows - 0.5 && fc <= this.cols - 0.5)) return null;
    const r0 = Math.max(0, Math.min(this.rows - 1, Math.floor(fr)));
    const c0 = Math.max(0, Math.min(this.cols - 1, Math.floor(fc)));
    const r1 = Math.min(this.rows - 1, r0 + 1);
    const c1 = Math.min(this.cols - 1, c0 + 1);
    const ar = Math.max(0, Math.min(1, fr - r0));
    const ac = Math.max(0, Math.min(1, fc - c0));
    const d = this.depths;
    const top = d[r0 * this.cols + c0] * (1 - ac) + d[r0 * this.cols + c1] * ac;
    const bottom = d[r1 * this.cols + c0] * (1 - ac) + d[r1 * this.cols + c1] * ac;
    return top * (1 - ar) + bottom * ar;
  }

  // Contour levels every `step_m` metres over the world's depth range (0 = the shoreline).
  levels(stepM = 1) {
    const out = [];
    for (let l = Math.ceil(this.minDepth / stepM) * stepM; l <= this.maxDepth; l += stepM) out.push(l);
    return out;
  }

  // Marching squares: for each level, the contour as segments [x1, y1, x2, y2, ...] in {E} [m].
  contours(levels) {
    const { rows, cols, depths: d } = this;
    const result = [];
    for (const level of levels) {
      const segs = [];
      // edge crossing points of the square with top-left cell (r, c):
      //   top (r, c)-(r, c+1), right (r, c+1)-(r+1, c+1), bottom (r+1, c)-(r+1, c+1), left (r, c)-(r+1, c)
      const lerp = (a, b) => (level - a) / (b - a);
      for (let r = 0; r + 1 < rows; r++) {
        const x0 = this.cellX(r);
        const x1 = this.cellX(r + 1);
        for (let c = 0; c + 1 < cols; c++) {
          const tl = d[r * cols + c];
          const tr = d[r * cols + c + 1];
          const br = d[(r + 1) * cols + c + 1];
          const bl = d[(r + 1) * cols + c];
          const idx = (tl > level ? 8 : 0) | (tr > level ? 4 : 0) | (br > level ? 2 : 0) | (bl > level ? 1 : 0);
          if (idx === 0 || idx === 15) continue;
          const y0 = this.cellY(c);
          const y1 = this.cellY(c + 1);
          const top = () => [x0, y0 + (y1 - y0) * lerp(tl, tr)];
          const right = () => [x0 + (x1 - x0) * lerp(tr, br), y1];
          const bottom = () => [x1, y0 + (y1 - y0) * lerp(bl, br)];
          const left = () => [x0 + (x1 - x0) * lerp(tl, bl), y0];
          const seg = (a, b) => segs.push(a[0], a[1], b[0], b[1]);
          switch (idx) {
            case 1: case 14: seg(left(), bottom()); break;
            case 2: case 13: seg(bottom(), right()); break;
            case 3: case 12: seg(left(), right()); break;
            case 4: case 11: seg(top(), right()); break;
            case 6: case 9: seg(top(), bottom()); break;
            case 7: case 8: seg(left(), top()); break;
            case 5: case 10: {
              // saddle: the centre's mean decides which corners join
              const centreAbove = (tl + tr + br + bl) / 4 > level;
              if ((idx === 5) === centreAbove) {
                seg(left(), top());
                seg(bottom(), right());
              } else {
                seg(top(), right());
                seg(left(), bottom());
              }
              break;
            }
            default: break;
          }
        }
      }
      result.push({ level, segments: new Float32Array(segs) });
    }
    return result;
  }
}

// The colour of a depth (bathymetry shading): land in browns and greens, water darker with depth.
export function depthColor(d, maxDepth) {
  if (!Number.isFinite(d)) return [0, 0, 0];
  if (d < 0) {
    const a = Math.min(1, -d / 2);
    return [Math.round(120 + 40 * a), Math.round(112 + 30 * a), Math.round(80 + 20 * a)];
  }
  const a = Math.min(1, d / Math.max(1, maxDepth));
  return [Math.round(36 - 26 * a), Math.round(92 - 62 * a), Math.round(140 - 70 * a)];
}
