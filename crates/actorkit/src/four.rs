//! Four triangles at a time, for the leaves of the spatial tree (`spatial`): their corners in
//! four lanes ([`Four`]), their distances from a point without branches, and the running sum of
//! solid angles the winding number adds them into ([`SolidAngles`]). A solid angle in the lanes
//! takes the same operations as one triangle alone, so the same bits, a few vector instructions
//! for four.

use glam::{BVec4A, Vec3, Vec4};

/// A running sum of triangles' signed solid angles seen from one point, with one arctangent in
/// all instead of one a triangle (the rig's inside tests spent a fifth of their time in
/// `atan2f`). Van Oosterom & Strackee give half a triangle's angle as the argument of
/// (den, num); a sum of arguments is the argument of their product, plus a whole turn each time
/// the product passes the negative real axis.
#[derive(Debug, Clone, Copy)]
pub struct SolidAngles {
    /// The product so far, kept near unit size; `turns` counts its whole turns.
    re: f64,
    im: f64,
    turns: i32,
}

impl Default for SolidAngles {
    fn default() -> Self {
        SolidAngles { re: 1.0, im: 0.0, turns: 0 }
    }
}

impl SolidAngles {
    /// Adds triangle abc seen from p (single precision: winding numbers only tell 1 from 0).
    pub fn add(&mut self, p: Vec3, a: Vec3, b: Vec3, c: Vec3) {
        let (a, b, c) = (a - p, b - p, c - p);
        let (la, lb, lc) = (a.length(), b.length(), c.length());
        let num = a.dot(b.cross(c));
        let den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
        self.add_half_angle(num, den);
    }

    /// Adds four triangles at once, lane by lane in the same operations as [`SolidAngles::add`]
    /// (so the same bits): the corners of a tree's leaf, a few vector instructions for four.
    pub fn add_four(&mut self, p: Vec3, t: &Four) {
        let at = [Vec4::splat(p.x), Vec4::splat(p.y), Vec4::splat(p.z)];
        let (a, b, c) = (sub(&t.a, &at), sub(&t.b, &at), sub(&t.c, &at));
        // Square roots are correctly rounded everywhere: the same bits as `length`.
        let sqrt = |v: Vec4| Vec4::from_array(v.to_array().map(f32::sqrt));
        let (la, lb, lc) = (sqrt(dot(&a, &a)), sqrt(dot(&b, &b)), sqrt(dot(&c, &c)));
        let num = dot(&a, &cross(&b, &c));
        let den = la * lb * lc + dot(&a, &b) * lc + dot(&b, &c) * la + dot(&c, &a) * lb;
        for (n, d) in num.to_array().into_iter().zip(den.to_array()).take(t.count) {
            self.add_half_angle(n, d);
        }
    }

    /// Multiplies in (den, num), whose argument is half a triangle's solid angle. Branch-free:
    /// which half-plane each argument lies in is data, not a guess to mispredict.
    #[inline]
    fn add_half_angle(&mut self, num: f32, den: f32) {
        let (x, y) = (den as f64, num as f64);
        // p at a corner gives (0, 0): no angle, a factor of 1.
        let x = if x == 0.0 && y == 0.0 { 1.0 } else { x };
        let (re, im) = (self.re * x - self.im * y, self.re * y + self.im * x);
        // Arguments in [−π, π], the half by the sign (as `atan2` reads −0: a point on a
        // triangle's face gives −π there): two in the upper half sum past π when the product
        // falls below the axis; two in the lower half sum below −π when it rises above it.
        let (up, factor_up, now_up) = (self.im.is_sign_positive(), y.is_sign_positive(), im.is_sign_positive());
        self.turns += (up & factor_up & !now_up) as i32 - (!up & !factor_up & now_up) as i32;
        // Factors come from single precision (at most 1e39 long and at least 1e-45): scaled by
        // whole powers, the product never overflows nor underflows.
        let size = re.abs() + im.abs();
        let k = if size < 1e-200 {
            1e200
        } else if size > 1e200 {
            1e-200
        } else {
            1.0
        };
        (self.re, self.im) = (re * k, im * k);
    }

    /// The sum in steradians.
    pub fn total(&self) -> f64 {
        2.0 * (libm::atan2(self.im, self.re) + std::f64::consts::TAU * self.turns as f64)
    }
}

/// Up to four triangles corner by corner: lane i of `a`, `b` and `c` ([x, y, z]) is triangle
/// i's corners, for `count` triangles.
#[derive(Debug, Clone, Copy)]
pub struct Four {
    pub a: [Vec4; 3],
    pub b: [Vec4; 3],
    pub c: [Vec4; 3],
    pub count: usize,
}

impl Four {
    /// The first four of `triangles`' corners; lanes past them hold no triangle.
    pub fn new(triangles: &[[Vec3; 3]]) -> Four {
        let lanes = |corner: usize, axis: usize| {
            Vec4::from_array(std::array::from_fn(|i| triangles.get(i).map_or(0.0, |t| t[corner][axis])))
        };
        let corner = |k: usize| [lanes(k, 0), lanes(k, 1), lanes(k, 2)];
        Four { a: corner(0), b: corner(1), c: corner(2), count: triangles.len().min(4) }
    }

    /// Squared distance from `p` to each triangle (∞ in lanes past `count`), without branches:
    /// inside the triangle's prism the distance to its plane, else the nearest of its edges.
    pub fn distance2(&self, p: Vec3) -> Vec4 {
        let at = [Vec4::splat(p.x), Vec4::splat(p.y), Vec4::splat(p.z)];
        let (ab, ac, bc) = (sub(&self.b, &self.a), sub(&self.c, &self.a), sub(&self.c, &self.b));
        let (ap, bp, cp) = (sub(&at, &self.a), sub(&at, &self.b), sub(&at, &self.c));
        let edges = to_segment2(&ap, &ab).min(to_segment2(&ap, &ac)).min(to_segment2(&bp, &bc));
        let n = cross(&ab, &ac);
        let nn = dot(&n, &n);
        let ca = sub(&self.a, &self.c);
        let zero = Vec4::ZERO;
        let inner = |edge: &[Vec4; 3], from: &[Vec4; 3]| dot(&cross(edge, from), &n).cmpge(zero);
        let inside = inner(&ab, &ap) & inner(&bc, &bp) & inner(&ca, &cp) & nn.cmpgt(zero);
        let h = dot(&ap, &n);
        let d2 = Vec4::select(inside, (h * h / nn).min(edges), edges);
        let used = BVec4A::new(self.count > 0, self.count > 1, self.count > 2, self.count > 3);
        Vec4::select(used, d2, Vec4::INFINITY)
    }
}

/// Lane-wise vectors as [x, y, z].
fn sub(u: &[Vec4; 3], v: &[Vec4; 3]) -> [Vec4; 3] {
    [u[0] - v[0], u[1] - v[1], u[2] - v[2]]
}

fn dot(u: &[Vec4; 3], v: &[Vec4; 3]) -> Vec4 {
    u[0] * v[0] + u[1] * v[1] + u[2] * v[2]
}

fn cross(u: &[Vec4; 3], v: &[Vec4; 3]) -> [Vec4; 3] {
    [u[1] * v[2] - v[1] * u[2], u[2] * v[0] - v[2] * u[0], u[0] * v[1] - v[0] * u[1]]
}

/// Squared distance from a point to a segment, the point `d` from its start and the segment
/// `e` long (a segment of no length: its start).
fn to_segment2(d: &[Vec4; 3], e: &[Vec4; 3]) -> Vec4 {
    let ee = dot(e, e);
    let t = Vec4::select(ee.cmpgt(Vec4::ZERO), dot(d, e) / ee, Vec4::ZERO).max(Vec4::ZERO).min(Vec4::ONE);
    let r = [d[0] - e[0] * t, d[1] - e[1] * t, d[2] - e[2] * t];
    dot(&r, &r)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::{box_mesh, closest_on_triangle, subdivide};

    /// Triangles of all shapes (long, flat, needle, a point) and points all around them.
    fn triangles() -> Vec<[Vec3; 3]> {
        let f = |k: usize, m: f32| (k as f32 * m).sin() * 2.0;
        let mut t: Vec<[Vec3; 3]> = (0..40)
            .map(|k| {
                let v = |j: f32| Vec3::new(f(k, 0.71 + j), f(k, 1.37 + j), f(k, 0.23 + j));
                [v(0.0), v(0.5), v(1.1)]
            })
            .collect();
        let a = Vec3::new(0.3, -0.2, 0.1);
        t.push([a, a, a]);
        t.push([a, a + Vec3::X, a + 2.0 * Vec3::X]);
        t.push([a, a, a + Vec3::Y]);
        t
    }

    fn points() -> Vec<Vec3> {
        (0..60)
            .map(|k| Vec3::new((k as f32 * 0.91).sin(), (k as f32 * 0.47).cos(), (k as f32 * 1.71).sin()) * 2.5)
            .collect()
    }

    #[test]
    fn four_lanes_give_each_triangle_s_distance() {
        let t = triangles();
        for chunk in t.chunks(3).chain(t.chunks(4)) {
            let four = Four::new(chunk);
            for p in points().into_iter().chain(chunk.iter().flatten().copied()) {
                let d = four.distance2(p).to_array();
                for (lane, [a, b, c]) in chunk.iter().enumerate() {
                    // The scalar closest point gives NaN on a triangle with two equal corners:
                    // its nearest edge, then.
                    let edge = |u: Vec3, v: Vec3| {
                        let t =
                            if u == v { 0.0 } else { ((p - u).dot(v - u) / (v - u).length_squared()).clamp(0.0, 1.0) };
                        (u + (v - u) * t).distance_squared(p)
                    };
                    let want = closest_on_triangle(p, *a, *b, *c).distance_squared(p);
                    let want = if want.is_nan() { edge(*a, *b).min(edge(*b, *c)).min(edge(*c, *a)) } else { want };
                    assert!((d[lane] - want).abs() <= 1e-5 * (1.0 + want), "{p} lane {lane}: {} vs {want}", d[lane]);
                }
                assert!(d[chunk.len()..].iter().all(|x| *x == f32::INFINITY), "{d:?}");
            }
        }
    }

    #[test]
    fn four_lanes_add_the_same_bits_as_one_triangle_at_a_time() {
        let t = triangles();
        for p in points() {
            let (mut one, mut four) = (SolidAngles::default(), SolidAngles::default());
            for chunk in t.chunks(4) {
                chunk.iter().for_each(|[a, b, c]| one.add(p, *a, *b, *c));
                four.add_four(p, &Four::new(chunk));
            }
            assert_eq!(one.total().to_bits(), four.total().to_bits(), "{p}");
        }
    }

    #[test]
    fn the_product_s_turns_give_the_sum_of_the_angles() {
        // The angles one by one (2·atan2 each, in double precision) against the running product.
        let t = triangles();
        for p in points() {
            let mut angles = SolidAngles::default();
            let mut sum = 0.0f64;
            for [a, b, c] in &t {
                angles.add(p, *a, *b, *c);
                let (a, b, c) = ((*a - p).as_dvec3(), (*b - p).as_dvec3(), (*c - p).as_dvec3());
                let (la, lb, lc) = (a.length(), b.length(), c.length());
                let den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
                sum += 2.0 * a.dot(b.cross(c)).atan2(den);
            }
            assert!((angles.total() - sum).abs() < 1e-3, "{p}: {} vs {sum}", angles.total());
        }
    }

    #[test]
    fn closed_surfaces_wind_whole_turns_around_a_point() {
        // A sphere of 384 triangles: 4π inside, 0 outside; two spheres inside each other wind
        // twice, and turned inside out, once the other way.
        let (mut p, mut t) = box_mesh(Vec3::splat(-1.0), Vec3::ONE);
        for _ in 0..3 {
            (p, t) = subdivide(&p, &t);
        }
        let sphere: Vec<[Vec3; 3]> = t.iter().map(|tri| tri.map(|i| p[i as usize].normalize())).collect();
        let total = |tris: &[[Vec3; 3]], q: Vec3| {
            let mut angles = SolidAngles::default();
            tris.chunks(4).for_each(|c| angles.add_four(q, &Four::new(c)));
            angles.total() / (4.0 * std::f64::consts::PI)
        };
        let twice: Vec<[Vec3; 3]> = sphere.iter().chain(sphere.iter()).map(|t| t.map(|v| v * 1.0)).collect();
        let inverted: Vec<[Vec3; 3]> = sphere.iter().map(|[a, b, c]| [*a, *c, *b]).collect();
        for q in [Vec3::ZERO, Vec3::new(0.3, -0.5, 0.2), Vec3::new(0.0, 0.0, 0.9)] {
            assert!((total(&sphere, q) - 1.0).abs() < 1e-4, "{q}: {}", total(&sphere, q));
            assert!((total(&twice, q) - 2.0).abs() < 1e-4, "{q}: {}", total(&twice, q));
            assert!((total(&inverted, q) + 1.0).abs() < 1e-4, "{q}: {}", total(&inverted, q));
        }
        for q in [Vec3::splat(2.0), Vec3::new(0.0, 1.5, 0.0)] {
            assert!(total(&sphere, q).abs() < 1e-4, "{q}: {}", total(&sphere, q));
        }
        // At a corner of the surface: every triangle there adds nothing, the rest about half.
        let corner = sphere[0][0];
        assert!((total(&sphere, corner) - 0.5).abs() < 0.1, "{}", total(&sphere, corner));
    }
}
