//! The bundled default actor: a chunked humanoid in T-pose with the GB 10000-88 50th-percentile
//! adult male proportions (stature 1678 mm; upper arm 313, forearm 237, thigh 465, shank 369 mm).
//! Every part is an open surface whose boundary rings coincide with its neighbours' — the kind of
//! model the paper's method expects. Units: metres, Y up, facing +Z, left = +X.
//!
//! Parts with several openings (chest, pelvis, head, hands, feet) are boxes with rectangular holes;
//! the rest are tubes between two rings. Rings are rectangles with `K` points per side.

use crate::import::RawObject;
use glam::Vec3;
use std::collections::HashMap;

const K: usize = 2;

/// Where the generator puts each joint (the centres of the rings it builds), root = chest centre.
pub fn expected_joints() -> Vec<(&'static str, Vec3)> {
    let mut v = vec![
        ("neck", Vec3::new(0.0, NECK_Y, 0.0)),
        ("waist", Vec3::new(0.0, CHEST_Y0, 0.0)),
        ("waist_2", Vec3::new(0.0, PELVIS_Y1, 0.0)),
    ];
    for (s, sx) in [("l", 1.0f32), ("r", -1.0)] {
        let name = |n: &str| -> &'static str { Box::leak(format!("{n}_{s}").into_boxed_str()) };
        v.push((name("shoulder"), Vec3::new(sx * SHOULDER_X, SHOULDER_Y, 0.0)));
        v.push((name("elbow"), Vec3::new(sx * ELBOW_X, SHOULDER_Y, 0.0)));
        v.push((name("wrist"), Vec3::new(sx * WRIST_X, SHOULDER_Y, 0.0)));
        v.push((name("hip"), Vec3::new(sx * HIP_X, HIP_Y, 0.0)));
        v.push((name("knee"), Vec3::new(sx * HIP_X, KNEE_Y, 0.0)));
        v.push((name("ankle"), Vec3::new(sx * HIP_X, ANKLE_Y, 0.0)));
    }
    v
}

const STATURE: f32 = 1.678;
const ANKLE_Y: f32 = 0.070;
const KNEE_Y: f32 = ANKLE_Y + 0.369;
const HIP_Y: f32 = KNEE_Y + 0.465;
const HIP_X: f32 = 0.090;
const PELVIS_Y1: f32 = 1.000;
const CHEST_Y0: f32 = 1.130;
const NECK_Y: f32 = 1.430;
const SHOULDER_Y: f32 = 1.367;
const SHOULDER_X: f32 = 0.187;
const ELBOW_X: f32 = SHOULDER_X + 0.313;
const WRIST_X: f32 = ELBOW_X + 0.237;
const HAND_LEN: f32 = 0.183;

/// A rectangular ring: centre, the axis it faces (0 = X, 1 = Y, 2 = Z) and half sizes along the
/// other two axes, in order (for axis X: Y then Z; for Y: X then Z; for Z: X then Y).
#[derive(Clone, Copy)]
struct Ring {
    centre: Vec3,
    axis: usize,
    half: [f32; 2],
}

impl Ring {
    fn others(&self) -> [usize; 2] {
        match self.axis {
            0 => [1, 2],
            1 => [0, 2],
            _ => [0, 1],
        }
    }
    /// 4K points around the rectangle.
    fn points(&self) -> Vec<Vec3> {
        let [u, v] = self.others();
        let corners = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];
        let mut out = Vec::new();
        for c in 0..4 {
            let (a, b) = (corners[c], corners[(c + 1) % 4]);
            for k in 0..K {
                let t = k as f32 / K as f32;
                let mut p = self.centre;
                p[u] += self.half[0] * (a.0 + (b.0 - a.0) * t);
                p[v] += self.half[1] * (a.1 + (b.1 - a.1) * t);
                out.push(p);
            }
        }
        out
    }
    /// Breakpoints this ring needs along world axis `axis` (its corners and side subdivisions).
    fn breaks(&self, axis: usize) -> Vec<f32> {
        let [u, v] = self.others();
        let h = if axis == u {
            self.half[0]
        } else if axis == v {
            self.half[1]
        } else {
            return vec![];
        };
        (0..=2 * K).map(|k| self.centre[axis] - h + h * k as f32 / K as f32).collect()
    }
}

/// A closed box [min, max] with the given rings cut out of its faces (each ring lies on a face).
fn box_with_holes(min: Vec3, max: Vec3, holes: &[Ring]) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let mut breaks: [Vec<f32>; 3] = [vec![min.x, max.x], vec![min.y, max.y], vec![min.z, max.z]];
    for h in holes {
        for (a, b) in breaks.iter_mut().enumerate() {
            b.extend(h.breaks(a));
        }
    }
    for b in &mut breaks {
        b.sort_by(f32::total_cmp);
        b.dedup_by(|x, y| (*x - *y).abs() < 1e-7);
    }
    let mut index: HashMap<[usize; 3], u32> = HashMap::new();
    let mut pos: Vec<Vec3> = Vec::new();
    let mut tris = Vec::new();
    let mut vert = |ix: [usize; 3], pos: &mut Vec<Vec3>| -> u32 {
        *index.entry(ix).or_insert_with(|| {
            pos.push(Vec3::new(breaks[0][ix[0]], breaks[1][ix[1]], breaks[2][ix[2]]));
            pos.len() as u32 - 1
        })
    };
    // Each face: its axis, which end, and (u, v) axes with u × v pointing outward.
    let faces = [(0, 0, 2, 1), (0, 1, 1, 2), (1, 0, 0, 2), (1, 1, 2, 0), (2, 0, 1, 0), (2, 1, 0, 1)];
    for (axis, end, u, v) in faces {
        let fixed = if end == 0 { 0 } else { breaks[axis].len() - 1 };
        for i in 0..breaks[u].len() - 1 {
            for j in 0..breaks[v].len() - 1 {
                let mid_u = (breaks[u][i] + breaks[u][i + 1]) * 0.5;
                let mid_v = (breaks[v][j] + breaks[v][j + 1]) * 0.5;
                let plane = breaks[axis][fixed];
                let in_hole = holes.iter().any(|h| {
                    if h.axis != axis || (h.centre[axis] - plane).abs() > 1e-6 {
                        return false;
                    }
                    let [hu, hv] = h.others();
                    let along = |a: usize, m: f32| {
                        let half = if a == hu { h.half[0] } else { h.half[1] };
                        (m - h.centre[a]).abs() < half
                    };
                    let (mu, mv) = if u == hu && v == hv { (mid_u, mid_v) } else { (mid_v, mid_u) };
                    along(hu, mu) && along(hv, mv)
                });
                if in_hole {
                    continue;
                }
                let corner = |a: usize, b: usize| {
                    let mut ix = [0usize; 3];
                    ix[axis] = fixed;
                    ix[u] = a;
                    ix[v] = b;
                    ix
                };
                let q =
                    [corner(i, j), corner(i + 1, j), corner(i + 1, j + 1), corner(i, j + 1)].map(|c| vert(c, &mut pos));
                tris.push([q[0], q[1], q[2]]);
                tris.push([q[0], q[2], q[3]]);
            }
        }
    }
    (pos, tris)
}

/// An open tube between two rings of equal point count, wound outward.
fn tube(a: Ring, b: Ring) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let (pa, pb) = (a.points(), b.points());
    let m = pa.len() as u32;
    let mut pos = pa.clone();
    pos.extend(pb.iter());
    let mut tris = Vec::new();
    for i in 0..m {
        let j = (i + 1) % m;
        tris.push([i, j, m + j]);
        tris.push([i, m + j, m + i]);
    }
    // Outward: the first face's normal must point away from the tube's axis.
    let axis_mid = (a.centre + b.centre) * 0.5;
    let [x, y, z] = tris[0].map(|k| pos[k as usize]);
    let n = (y - x).cross(z - x);
    if n.dot((x + y + z) / 3.0 - axis_mid) < 0.0 {
        for t in &mut tris {
            t.swap(1, 2);
        }
    }
    (pos, tris)
}

fn part(name: &str, color: [f32; 3], (positions, triangles): (Vec<Vec3>, Vec<[u32; 3]>)) -> RawObject {
    RawObject { name: name.into(), positions, triangles, color: Some(color), ..Default::default() }
}

/// The mannequin's parts (16 chunks), in a fixed order so the written file is reproducible.
pub fn parts() -> Vec<RawObject> {
    let skin = [0.80, 0.62, 0.48];
    let shirt = [0.25, 0.42, 0.70];
    let trousers = [0.22, 0.24, 0.30];
    let shoes = [0.12, 0.10, 0.09];
    let ring = |centre: Vec3, axis: usize, half: [f32; 2]| Ring { centre, axis, half };

    let neck = ring(Vec3::new(0.0, NECK_Y, 0.0), 1, [0.05, 0.05]);
    let chest_bottom = ring(Vec3::new(0.0, CHEST_Y0, 0.0), 1, [0.15, 0.095]);
    let waist = ring(Vec3::new(0.0, PELVIS_Y1, 0.0), 1, [0.165, 0.09]);
    let mut out = vec![
        part("head", skin, box_with_holes(Vec3::new(-0.08, NECK_Y, -0.1), Vec3::new(0.08, STATURE, 0.1), &[neck])),
        part("chest", shirt, {
            let sl = ring(Vec3::new(SHOULDER_X, SHOULDER_Y, 0.0), 0, [0.05, 0.05]);
            let sr = ring(Vec3::new(-SHOULDER_X, SHOULDER_Y, 0.0), 0, [0.05, 0.05]);
            box_with_holes(
                Vec3::new(-SHOULDER_X, CHEST_Y0, -0.11),
                Vec3::new(SHOULDER_X, NECK_Y, 0.11),
                &[chest_bottom, neck, sl, sr],
            )
        }),
        part("abdomen", shirt, tube(chest_bottom, waist)),
        part("pelvis", trousers, {
            let hl = ring(Vec3::new(HIP_X, HIP_Y, 0.0), 1, [0.075, 0.075]);
            let hr = ring(Vec3::new(-HIP_X, HIP_Y, 0.0), 1, [0.075, 0.075]);
            box_with_holes(Vec3::new(-0.17, HIP_Y, -0.1), Vec3::new(0.17, PELVIS_Y1, 0.1), &[waist, hl, hr])
        }),
    ];
    for (s, sx) in [("l", 1.0f32), ("r", -1.0)] {
        let shoulder = ring(Vec3::new(sx * SHOULDER_X, SHOULDER_Y, 0.0), 0, [0.05, 0.05]);
        let elbow = ring(Vec3::new(sx * ELBOW_X, SHOULDER_Y, 0.0), 0, [0.04, 0.04]);
        let wrist = ring(Vec3::new(sx * WRIST_X, SHOULDER_Y, 0.0), 0, [0.025, 0.035]);
        let hand_far = sx * (WRIST_X + HAND_LEN);
        let (hx0, hx1) = if sx > 0.0 { (WRIST_X, hand_far) } else { (hand_far, -WRIST_X) };
        out.push(part(&format!("upper_arm_{s}"), shirt, tube(shoulder, elbow)));
        out.push(part(&format!("forearm_{s}"), skin, tube(elbow, wrist)));
        out.push(part(
            &format!("hand_{s}"),
            skin,
            box_with_holes(
                Vec3::new(hx0, SHOULDER_Y - 0.03, -0.045),
                Vec3::new(hx1, SHOULDER_Y + 0.03, 0.045),
                &[wrist],
            ),
        ));
    }
    for (s, sx) in [("l", 1.0f32), ("r", -1.0)] {
        let x = sx * HIP_X;
        let hip = ring(Vec3::new(x, HIP_Y, 0.0), 1, [0.075, 0.075]);
        let knee = ring(Vec3::new(x, KNEE_Y, 0.0), 1, [0.05, 0.05]);
        let ankle = ring(Vec3::new(x, ANKLE_Y, 0.0), 1, [0.035, 0.035]);
        out.push(part(&format!("thigh_{s}"), trousers, tube(hip, knee)));
        out.push(part(&format!("shank_{s}"), trousers, tube(knee, ankle)));
        out.push(part(
            &format!("foot_{s}"),
            shoes,
            box_with_holes(Vec3::new(x - 0.045, 0.0, -0.05), Vec3::new(x + 0.045, ANKLE_Y, 0.197), &[ankle]),
        ));
    }
    out
}

/// The mannequin as 3DS bytes (what `actorkit mannequin` writes).
pub fn tds_bytes() -> Vec<u8> {
    crate::export::tds::write(&parts()).expect("the mannequin fits in 3DS")
}
