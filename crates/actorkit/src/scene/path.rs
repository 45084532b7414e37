//! A path through ground points: straight lines, and at each corner a smooth curve that still
//! passes through the point: two cubic Bézier curves, from `V − r·d₁` (tangent to the first line)
//! to V (heading along the bisector) and from V to `V + r·d₂` (tangent to the second line),
//! mirror images of each other. A circle tangent to a line cannot meet that line again, so a
//! curve that leaves the line and still reaches V swings out a little first (an S); its largest
//! curvature for a corner of size r is `κ̂(φ)/r`, which `corner_for` inverts. Positions are
//! parameterised by arc length.

use crate::geom::{atan2, cos, sin};
use glam::Vec2;

#[derive(Debug, Clone, PartialEq)]
enum Piece {
    Line(Vec2, Vec2),
    /// A cubic Bézier curve by its four control points.
    Curve([Vec2; 4]),
}

/// How far along its tangent each Bézier control point sits, as a share of the corner size: the
/// value with the least peak curvature (0.4 for turns from 30° to 150°).
const HANDLE: f32 = 0.4;

impl Piece {
    fn at(&self, t: f32) -> Vec2 {
        match self {
            Piece::Line(a, b) => a.lerp(*b, t),
            Piece::Curve([a, b, c, d]) => {
                let u = 1.0 - t;
                *a * (u * u * u) + *b * (3.0 * u * u * t) + *c * (3.0 * u * t * t) + *d * (t * t * t)
            }
        }
    }

    /// The largest curvature (1/m), sampled.
    fn max_curvature(&self) -> f32 {
        let Piece::Curve([a, b, c, d]) = self else { return 0.0 };
        (0..=64)
            .map(|i| {
                let t = i as f32 / 64.0;
                let u = 1.0 - t;
                let v = (*b - *a) * (3.0 * u * u) + (*c - *b) * (6.0 * u * t) + (*d - *c) * (3.0 * t * t);
                let w = (*c - *b * 2.0 + *a) * (6.0 * u) + (*d - *c * 2.0 + *b) * (6.0 * t);
                let n = v.length();
                if n < 1e-9 {
                    0.0
                } else {
                    v.perp_dot(w).abs() / (n * n * n)
                }
            })
            .fold(0.0, f32::max)
    }
}

/// The two curves of a corner at `v` of size `r`, coming in along `d1` and leaving along `d2`.
fn corner(v: Vec2, d1: Vec2, d2: Vec2, r: f32) -> [Piece; 2] {
    let phi = atan2(d1.perp_dot(d2), d1.dot(d2));
    let mid = Vec2::new(cos(phi / 2.0), sin(phi / 2.0)).rotate(d1);
    let (p, q, h) = (v - d1 * r, v + d2 * r, r * HANDLE);
    [Piece::Curve([p, p + d1 * h, v - mid * h, v]), Piece::Curve([v, v + mid * h, q - d2 * h, q])]
}

/// Arc-length table of a piece: cumulative lengths at evenly spaced t.
const STEPS: usize = 64;

#[derive(Debug, Clone, PartialEq)]
pub struct Path {
    pieces: Vec<Piece>,
    /// Per piece: cumulative arc length at t = k/STEPS, starting from the piece's start.
    tables: Vec<Vec<f32>>,
    /// Arc length where each piece starts.
    starts: Vec<f32>,
    /// Arc length of each vertex (the corner curves pass through them at their middle).
    pub vertex_at: Vec<f32>,
    /// Peak curvature of the corner at each vertex (1/m; 0 at the ends and at sharp corners).
    pub corner_curvature: Vec<f32>,
    pub length: f32,
    /// The first point: where a path of one place (an actor standing) is.
    origin: Vec2,
}

impl Path {
    /// `points` without consecutive duplicates; `radius[k]` rounds the corner at point k (ends
    /// ignored), capped so two corners never overlap.
    pub fn new(points: &[Vec2], radius: &[f32]) -> Path {
        let n = points.len();
        let mut r = vec![0f32; n];
        for k in 1..n.saturating_sub(1) {
            let (a, b) = (points[k] - points[k - 1], points[k + 1] - points[k]);
            let turn = a.normalize_or_zero().dot(b.normalize_or_zero());
            r[k] = if turn > 0.9999 { 0.0 } else { radius[k].min(0.45 * a.length()).min(0.45 * b.length()) };
        }
        let mut pieces = Vec::new();
        let mut vertex_piece = vec![(0usize, 0.0f32); n];
        let mut corner_curvature = vec![0f32; n];
        let mut cursor = points[0];
        for k in 1..n {
            let d = (points[k] - points[k - 1]).normalize_or_zero();
            let end_line = points[k] - d * r[k];
            if end_line.distance(cursor) > 1e-7 {
                pieces.push(Piece::Line(cursor, end_line));
            }
            if r[k] > 0.0 {
                let d2 = (points[k + 1] - points[k]).normalize_or_zero();
                let [a, b] = corner(points[k], d, d2, r[k]);
                corner_curvature[k] = a.max_curvature().max(b.max_curvature());
                pieces.push(a);
                vertex_piece[k] = (pieces.len() - 1, 1.0);
                pieces.push(b);
                cursor = points[k] + d2 * r[k];
            } else {
                vertex_piece[k] = (pieces.len().saturating_sub(1), 1.0);
                cursor = points[k];
            }
        }
        let tables: Vec<Vec<f32>> = pieces
            .iter()
            .map(|p| {
                let mut acc = vec![0.0f32];
                let mut prev = p.at(0.0);
                for i in 1..=STEPS {
                    let q = p.at(i as f32 / STEPS as f32);
                    acc.push(acc[i - 1] + q.distance(prev));
                    prev = q;
                }
                acc
            })
            .collect();
        let mut starts = Vec::with_capacity(pieces.len());
        let mut total = 0.0;
        for t in &tables {
            starts.push(total);
            total += t[STEPS];
        }
        let arc_of = |piece: usize, t: f32| -> f32 {
            if pieces.is_empty() {
                return 0.0;
            }
            let tab = &tables[piece];
            let x = t * STEPS as f32;
            let i = (x as usize).min(STEPS - 1);
            starts[piece] + tab[i] + (tab[i + 1] - tab[i]) * (x - i as f32)
        };
        let vertex_at =
            (0..n).map(|k| if k == 0 { 0.0 } else { arc_of(vertex_piece[k].0, vertex_piece[k].1) }).collect();
        let origin = points.first().copied().unwrap_or(Vec2::ZERO);
        Path { pieces, tables, starts, vertex_at, corner_curvature, length: total, origin }
    }

    /// Position and unit direction at arc length `s` (clamped to the path).
    pub fn at(&self, s: f32) -> (Vec2, Vec2) {
        if self.pieces.is_empty() {
            return (self.origin, Vec2::Y);
        }
        let s = s.clamp(0.0, self.length);
        let i = self.starts.partition_point(|&x| x <= s).saturating_sub(1).min(self.pieces.len() - 1);
        let tab = &self.tables[i];
        let local = s - self.starts[i];
        let k = tab.partition_point(|&x| x <= local).clamp(1, STEPS);
        let span = (tab[k] - tab[k - 1]).max(1e-12);
        let t = ((k - 1) as f32 + (local - tab[k - 1]) / span) / STEPS as f32;
        let p = self.pieces[i].at(t.clamp(0.0, 1.0));
        let e = 1e-3;
        let dir = (self.pieces[i].at((t + e).min(1.0)) - self.pieces[i].at((t - e).max(0.0))).normalize_or_zero();
        (p, dir)
    }

    /// The largest curvature on the path (1/m): the corners' curves.
    pub fn max_curvature(&self) -> f32 {
        self.pieces.iter().map(Piece::max_curvature).fold(0.0, f32::max)
    }
}

/// The corner size `r` (distance from the point to where the curve leaves the line) for which
/// a turn of `phi` radians has curvature at most `k` (1/m): curvature scales as 1/r.
pub fn corner_for(phi: f32, k: f32) -> f32 {
    let d2 = Vec2::new(-sin(phi.abs()), cos(phi.abs()));
    let unit = corner(Vec2::ZERO, Vec2::Y, d2, 1.0);
    unit.iter().map(Piece::max_curvature).fold(0.0, f32::max) / k.max(1e-9)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_path_of_one_place_is_at_that_place() {
        // An actor just placed stands where it was put (not at the origin).
        let p = Path::new(&[Vec2::new(2.0, -2.0), Vec2::new(2.0, -2.0)], &[0.0, 0.0]);
        assert_eq!(p.length, 0.0);
        assert_eq!(p.at(0.0).0, Vec2::new(2.0, -2.0));
        assert_eq!(p.at(5.0).0, Vec2::new(2.0, -2.0));
    }

    #[test]
    fn a_rounded_corner_still_passes_through_its_point() {
        let pts = [Vec2::ZERO, Vec2::new(0.0, 4.0), Vec2::new(3.0, 4.0)];
        let p = Path::new(&pts, &[0.0, 1.0, 0.0]);
        let (v, dir) = p.at(p.vertex_at[1]);
        assert!(v.distance(pts[1]) < 2e-3, "{v}");
        // Halfway round a right-angle corner the direction is the diagonal.
        assert!(dir.distance(Vec2::new(1.0, 1.0).normalize()) < 0.02, "{dir}");
        assert!(p.at(0.5).0.distance(Vec2::new(0.0, 0.5)) < 1e-4, "straight before the corner");
        assert!((p.at(p.length).0 - pts[2]).length() < 1e-4);
        // Passing through the corner point is a little longer than the lines.
        assert!(p.length > 7.0 && p.length < 7.2, "{}", p.length);
        // No jumps: 1 cm of arc length never moves the point more than 1 cm.
        let n = (p.length / 0.01) as usize;
        for i in 1..=n {
            let (a, b) = (p.at((i - 1) as f32 * 0.01).0, p.at(i as f32 * 0.01).0);
            assert!(a.distance(b) <= 0.0101, "jump of {} at {} m", a.distance(b), i as f32 * 0.01);
        }
        // The corner size for a curvature limit gives that curvature.
        let r = corner_for(std::f32::consts::FRAC_PI_2, 0.5);
        let q = Path::new(&[Vec2::ZERO, Vec2::new(0.0, 20.0), Vec2::new(20.0, 20.0)], &[0.0, r, 0.0]);
        assert!((q.max_curvature() - 0.5).abs() < 0.01, "{} at r = {r}", q.max_curvature());
    }

    #[test]
    fn a_straight_path_has_no_curve() {
        let p = Path::new(&[Vec2::ZERO, Vec2::new(0.0, 2.0), Vec2::new(0.0, 5.0)], &[0.0, 1.0, 0.0]);
        assert!((p.length - 5.0).abs() < 1e-5);
        assert!((p.vertex_at[1] - 2.0).abs() < 1e-5);
        assert_eq!(p.max_curvature(), 0.0);
    }
}
