//! Small geometric helpers shared by the stages.

use crate::four::SolidAngles;
use glam::{DVec3, Vec3};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    pub min: Vec3,
    pub max: Vec3,
}

impl Aabb {
    pub const EMPTY: Aabb = Aabb { min: Vec3::splat(f32::INFINITY), max: Vec3::splat(f32::NEG_INFINITY) };

    pub fn of(points: impl IntoIterator<Item = Vec3>) -> Aabb {
        let mut b = Aabb::EMPTY;
        for p in points {
            b.add(p);
        }
        b
    }
    pub fn add(&mut self, p: Vec3) {
        self.min = self.min.min(p);
        self.max = self.max.max(p);
    }
    pub fn union(&self, o: &Aabb) -> Aabb {
        Aabb { min: self.min.min(o.min), max: self.max.max(o.max) }
    }
    pub fn intersection(&self, o: &Aabb) -> Aabb {
        Aabb { min: self.min.max(o.min), max: self.max.min(o.max) }
    }
    pub fn is_empty(&self) -> bool {
        self.min.x > self.max.x || self.min.y > self.max.y || self.min.z > self.max.z
    }
    pub fn expand(&self, by: f32) -> Aabb {
        Aabb { min: self.min - Vec3::splat(by), max: self.max + Vec3::splat(by) }
    }
    pub fn size(&self) -> Vec3 {
        if self.is_empty() {
            Vec3::ZERO
        } else {
            self.max - self.min
        }
    }
    pub fn center(&self) -> Vec3 {
        (self.min + self.max) * 0.5
    }
    pub fn diagonal(&self) -> f32 {
        self.size().length()
    }
    pub fn contains(&self, p: Vec3) -> bool {
        p.cmpge(self.min).all() && p.cmple(self.max).all()
    }
    /// Distance between two boxes (0 when they overlap).
    pub fn distance(&self, o: &Aabb) -> f32 {
        let gap = (o.min - self.max).max(self.min - o.max).max(Vec3::ZERO);
        gap.length()
    }
}

/// Area-weighted centroid of a triangle surface and its total area; falls back to the vertex mean
/// for a surface of zero area.
pub fn surface_centroid(positions: &[Vec3], triangles: &[[u32; 3]]) -> (Vec3, f64) {
    let mut sum = DVec3::ZERO;
    let mut area = 0.0f64;
    for t in triangles {
        // Per-triangle work in f32, running sums in f64 (a million small terms).
        let [a, b, c] = t.map(|i| positions[i as usize]);
        let w = (b - a).cross(c - a).length() * 0.5;
        sum += ((a + b + c) * (w / 3.0)).as_dvec3();
        area += w as f64;
    }
    if area > 0.0 {
        ((sum / area).as_vec3(), area)
    } else {
        (mean(positions), 0.0)
    }
}

pub fn mean(points: &[Vec3]) -> Vec3 {
    if points.is_empty() {
        return Vec3::ZERO;
    }
    let s: DVec3 = points.iter().map(|p| p.as_dvec3()).sum();
    (s / points.len() as f64).as_vec3()
}

/// Closest point to `p` on triangle `abc` (Ericson, Real-Time Collision Detection §5.1.5).
pub fn closest_on_triangle(p: Vec3, a: Vec3, b: Vec3, c: Vec3) -> Vec3 {
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(ap);
    let d2 = ac.dot(ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let d3 = ab.dot(bp);
    let d4 = ac.dot(bp);
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return a + ab * v;
    }
    let cp = p - c;
    let d5 = ab.dot(cp);
    let d6 = ac.dot(cp);
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return a + ac * w;
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return b + (c - b) * w;
    }
    let denom = 1.0 / (va + vb + vc);
    let v = vb * denom;
    let w = vc * denom;
    a + ab * v + ac * w
}

/// Generalised winding number of a triangle surface around `p`: ≈1 inside a closed surface,
/// ≈0 outside, and a graceful in-between for surfaces with holes (Jacobson et al. 2013).
pub fn winding_number(p: Vec3, positions: &[Vec3], triangles: &[[u32; 3]]) -> f64 {
    let mut angles = SolidAngles::default();
    for t in triangles {
        let [a, b, c] = t.map(|i| positions[i as usize]);
        angles.add(p, a, b, c);
    }
    angles.total() / (4.0 * std::f64::consts::PI)
}

/// Principal axis (largest variance) of a point set, by power iteration on its covariance.
pub fn principal_axis(points: &[Vec3]) -> Vec3 {
    let m = mean(points).as_dvec3();
    let mut cov = [[0.0f64; 3]; 3];
    for p in points {
        let d = p.as_dvec3() - m;
        let d = [d.x, d.y, d.z];
        for i in 0..3 {
            for j in 0..3 {
                cov[i][j] += d[i] * d[j];
            }
        }
    }
    power_iteration(&cov).as_vec3()
}

/// The leading eigenvector of a symmetric 3×3 matrix (a covariance), by power iteration; +Y for
/// a zero matrix.
pub fn power_iteration(m: &[[f64; 3]; 3]) -> DVec3 {
    let mut v = DVec3::new(0.577, 0.577, 0.577);
    for _ in 0..64 {
        let n = DVec3::new(
            m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z,
            m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
            m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z,
        );
        let l = n.length();
        if l < 1e-30 {
            return DVec3::Y;
        }
        v = n / l;
    }
    v
}

/// Extents of a point set along its principal axes, largest first (the axes by power iteration:
/// the first, then the first of what lies across it, then across both).
pub fn extents(points: &[Vec3]) -> [f32; 3] {
    if points.is_empty() {
        return [0.0; 3];
    }
    let a1 = principal_axis(points);
    let across: Vec<Vec3> = points.iter().map(|p| *p - a1 * p.dot(a1)).collect();
    let a2 = principal_axis(&across);
    let a2 = (a2 - a1 * a2.dot(a1)).try_normalize().unwrap_or_else(|| a1.any_orthonormal_vector());
    let a3 = a1.cross(a2);
    let range = |a: Vec3| {
        let (lo, hi) =
            points.iter().fold((f32::INFINITY, f32::NEG_INFINITY), |(l, h), p| (l.min(p.dot(a)), h.max(p.dot(a))));
        hi - lo
    };
    let mut e = [range(a1), range(a2), range(a3)];
    e.sort_by(|x, y| y.total_cmp(x));
    e
}

/// Splits every triangle into four at its edge midpoints (shared edges share their midpoint, so a
/// closed or open surface keeps its boundary). Used to make large test meshes.
pub fn subdivide(positions: &[Vec3], triangles: &[[u32; 3]]) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let mut pos = positions.to_vec();
    let mut mid: std::collections::HashMap<(u32, u32), u32> = std::collections::HashMap::new();
    let mut out = Vec::with_capacity(triangles.len() * 4);
    for t in triangles {
        let mut m = [0u32; 3];
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            let key = (a.min(b), a.max(b));
            m[k] = *mid.entry(key).or_insert_with(|| {
                pos.push((positions[a as usize] + positions[b as usize]) * 0.5);
                pos.len() as u32 - 1
            });
        }
        out.push([t[0], m[0], m[2]]);
        out.push([m[0], t[1], m[1]]);
        out.push([m[2], m[1], t[2]]);
        out.push([m[0], m[1], m[2]]);
    }
    (pos, out)
}

/// A closed axis-aligned box as 8 corners and 12 triangles wound outward (for props and tests).
pub fn box_mesh(min: Vec3, max: Vec3) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let corner = |i: u32| {
        Vec3::new(
            if i & 1 == 0 { min.x } else { max.x },
            if i & 2 == 0 { min.y } else { max.y },
            if i & 4 == 0 { min.z } else { max.z },
        )
    };
    let faces = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
    ((0..8).map(corner).collect(), faces.iter().flat_map(|f| [[f[0], f[1], f[2]], [f[0], f[2], f[3]]]).collect())
}

/// One side of a sliced mesh: its own vertices and triangles.
pub type Piece = (Vec<Vec3>, Vec<[u32; 3]>);

/// Cuts a triangle mesh by the plane through `point` with normal `normal`: triangles crossing it
/// are split along the plane (a new vertex where an edge crosses, shared by both sides), so each
/// side's surface ends in an open loop on the plane. Returns (below, above) — below is the side
/// `normal` points away from; a vertex within `1e-6` of the plane's distance scale counts as on it.
/// Linear in the triangles; at most 2 new vertices and 3 triangles per input triangle.
pub fn slice(positions: &[Vec3], triangles: &[[u32; 3]], point: Vec3, normal: Vec3) -> [Piece; 2] {
    let n = normal.normalize_or_zero();
    let scale = positions.iter().map(|p| (*p - point).length()).fold(0.0f32, f32::max).max(1e-12);
    let eps = 1e-6 * scale;
    let side: Vec<f32> = positions
        .iter()
        .map(|p| {
            let d = (*p - point).dot(n);
            if d.abs() <= eps {
                0.0
            } else {
                d
            }
        })
        .collect();
    // Vertices of the sliced mesh: the originals, then one per crossed edge.
    let mut verts: Vec<Vec3> = positions.to_vec();
    let mut dist: Vec<f32> = side.clone();
    let mut on_edge = std::collections::HashMap::new();
    let mut cut = |a: u32, b: u32, verts: &mut Vec<Vec3>, dist: &mut Vec<f32>| -> u32 {
        let key = (a.min(b), a.max(b));
        *on_edge.entry(key).or_insert_with(|| {
            let (pa, pb) = (positions[key.0 as usize], positions[key.1 as usize]);
            let (da, db) = (side[key.0 as usize], side[key.1 as usize]);
            verts.push(pa + (pb - pa) * (da / (da - db)));
            dist.push(0.0);
            (verts.len() - 1) as u32
        })
    };
    let mut tris: [Vec<[u32; 3]>; 2] = [Vec::new(), Vec::new()];
    for t in triangles {
        let d = t.map(|i| side[i as usize]);
        if d.iter().all(|&x| x >= 0.0) || d.iter().all(|&x| x <= 0.0) {
            let up = d.iter().any(|&x| x > 0.0) || d.iter().all(|&x| x == 0.0);
            tris[up as usize].push(*t);
            continue;
        }
        let mut poly: Vec<u32> = Vec::with_capacity(5);
        for k in 0..3 {
            let (i, j) = (t[k], t[(k + 1) % 3]);
            poly.push(i);
            let (di, dj) = (side[i as usize], side[j as usize]);
            if di * dj < 0.0 {
                poly.push(cut(i, j, &mut verts, &mut dist));
            }
        }
        // The triangle with its crossing points inserted is convex, and so is each side's part
        // of it: that side's corners in the same cyclic order, fanned from the first.
        for up in [false, true] {
            let mine: Vec<u32> = poly
                .iter()
                .copied()
                .filter(|&v| if up { dist[v as usize] >= 0.0 } else { dist[v as usize] <= 0.0 })
                .collect();
            for k in 1..mine.len().saturating_sub(1) {
                tris[up as usize].push([mine[0], mine[k], mine[k + 1]]);
            }
        }
    }
    let [below, above] = tris;
    [compact(&verts, below), compact(&verts, above)]
}

/// The vertices `tris` use, renumbered in order of first use.
fn compact(verts: &[Vec3], tris: Vec<[u32; 3]>) -> Piece {
    let mut map = vec![u32::MAX; verts.len()];
    let mut out = Vec::new();
    let tris = tris
        .into_iter()
        .map(|t| {
            t.map(|i| {
                if map[i as usize] == u32::MAX {
                    map[i as usize] = out.len() as u32;
                    out.push(verts[i as usize]);
                }
                map[i as usize]
            })
        })
        .collect();
    (out, tris)
}

// Trigonometry from `libm`, not the platform's: native and wasm32 builds then give the same bits,
// so a scene's report is byte for byte the same from the CLI and from the studio.
pub fn sin(x: f32) -> f32 {
    libm::sinf(x)
}
pub fn cos(x: f32) -> f32 {
    libm::cosf(x)
}
pub fn atan2(y: f32, x: f32) -> f32 {
    libm::atan2f(y, x)
}
pub fn asin(x: f32) -> f32 {
    libm::asinf(x)
}
pub fn acos(x: f32) -> f32 {
    libm::acosf(x)
}
pub fn powf(x: f32, y: f32) -> f32 {
    libm::powf(x, y)
}
pub fn exp(x: f32) -> f32 {
    libm::expf(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn area(p: &[Vec3], t: &[[u32; 3]]) -> f64 {
        surface_centroid(p, t).1
    }

    #[test]
    fn a_box_sliced_across_keeps_its_area_and_ends_in_one_loop_on_the_plane() {
        let (p, t) = box_mesh(Vec3::ZERO, Vec3::new(1.0, 2.0, 1.0));
        let [below, above] = slice(&p, &t, Vec3::new(0.5, 0.5, 0.5), Vec3::Y);
        assert!((area(&below.0, &below.1) + area(&above.0, &above.1) - area(&p, &t)).abs() < 1e-5);
        // Below: the bottom (1) and four sides 0.5 high (2): 3 m²; above: 1 + 4 × 1.5 = 7 m².
        assert!((area(&below.0, &below.1) - 3.0).abs() < 1e-5);
        assert!(below.0.iter().all(|v| v.y <= 0.5 + 1e-6) && above.0.iter().all(|v| v.y >= 0.5 - 1e-6));
        for piece in [&below, &above] {
            let counts = crate::rig::boundary::count_edges(piece.0.len(), &piece.1);
            let loops = crate::rig::boundary::loops(&piece.0, &counts.boundary);
            assert_eq!(loops.len(), 1, "one open loop where it was cut");
            // 4 corners and 4 points where the faces' diagonals cross the plane, all on it.
            assert_eq!(loops[0].vertices.len(), 8);
            assert!(loops[0].vertices.iter().all(|&v| (piece.0[v as usize].y - 0.5).abs() < 1e-6));
            assert_eq!(counts.non_manifold, 0);
        }
    }

    #[test]
    fn a_plane_that_misses_leaves_the_mesh_whole_on_one_side() {
        let (p, t) = box_mesh(Vec3::ZERO, Vec3::ONE);
        let [below, above] = slice(&p, &t, Vec3::new(0.0, 5.0, 0.0), Vec3::Y);
        assert_eq!((below.1.len(), above.1.len()), (12, 0));
        // A plane through a face keeps the face with the rest of the box.
        let [below, above] = slice(&p, &t, Vec3::ZERO, Vec3::Y);
        assert_eq!((below.1.len(), above.1.len()), (0, 12));
    }
}
