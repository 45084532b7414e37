//! Joints inferred inside whole-limb chunks: where a limb has fewer chunks than its anatomy has
//! segments — a leg from hip to foot in one mesh, an arm from shoulder to hand — the chunk is cut
//! at the missing joints by planes across the limb, so each segment becomes a piece whose cut
//! loop coincides with its neighbour's (the paper's joints, found again by step 2). Smooth skin
//! weights later blend the pieces over a band around each cut (`skin`).
//!
//! Where each joint goes: the ankle at the top of the foot where the foot stands out of the
//! leg's column (its footprint beyond the column above), else at the human foot height; knee and
//! elbow and wrist by GB 10000-88 segment ratios along the limb (`PROPORTIONS`).

use super::anatomy::JointKind;
use super::parts::Geo;
use super::tree::{Piece, Tree};
use crate::geom::{principal_axis, slice, Aabb};
use crate::model::{Model, Part};
use glam::Vec3;

/// Segment lengths of the 50th-percentile adult male of GB 10000-88 (mm).
pub struct Proportions {
    pub thigh: f32,
    pub shank: f32,
    /// Ankle above the sole.
    pub foot_height: f32,
    pub upper_arm: f32,
    pub forearm: f32,
    pub hand: f32,
}

pub const PROPORTIONS: Proportions =
    Proportions { thigh: 465.0, shank: 369.0, foot_height: 44.0, upper_arm: 313.0, forearm: 237.0, hand: 183.0 };

/// A foot stands out of the leg's column when its footprint passes the column's by this share
/// of the leg's length; only the lower half of the leg is searched for it.
const FOOT_OUT_OF_COLUMN: f32 = 0.05;

/// One plane across a limb chunk where a joint of `kind` goes; `normal` points away from the body.
#[derive(Debug, Clone, Copy)]
pub(super) struct Cut {
    pub point: Vec3,
    pub normal: Vec3,
    pub kind: JointKind,
    /// For a middle joint (knee, elbow): its share of the way from the joint above to the one below.
    pub share: Option<f32>,
}

/// A limb chunk and its cuts, body side first.
#[derive(Debug, Clone)]
pub(super) struct Split {
    pub part: usize,
    /// The kind of the chunk's own joint (hip, shoulder), kept by its first piece.
    pub kind: JointKind,
    pub cuts: Vec<Cut>,
}

/// The cuts a named tree needs: every hip without a knee below it and every shoulder without an
/// elbow. Empty for a tree that has its joints (or is not a humanoid).
pub(super) fn plan(model: &Model, geo: &[Geo], tree: &Tree) -> Vec<Split> {
    let kinds = &tree.naming.kinds;
    let part_of = |j: usize| tree.order[j];
    let joint_at = |part: usize| tree.link_at[part].map(|l| l.0).unwrap_or(geo[part].centre);
    let children = |j: usize| -> Vec<usize> {
        (0..tree.order.len()).filter(|&k| tree.parent[part_of(k)] == Some(part_of(j))).collect()
    };
    let many_legs = !matches!(tree.naming.plan, super::BodyPlan::Biped | super::BodyPlan::None);
    let mut out = Vec::new();
    for j in 0..tree.order.len() {
        if many_legs {
            // An animal's or an insect's leg: only its knee (elbow) may be missing.
            let Some(leg) = tree.naming.legs.iter().find(|l| l[0] == j) else { continue };
            let lower = if kinds[j] == JointKind::Shoulder { JointKind::Elbow } else { JointKind::Knee };
            if leg.len() == 1 {
                let cuts = animal_leg_cut(&model.parts[part_of(j)], joint_at(part_of(j)), lower);
                out.push(Split { part: part_of(j), kind: kinds[j], cuts });
            }
            continue;
        }
        let lower = match kinds[j] {
            JointKind::Hip => JointKind::Knee,
            JointKind::Shoulder => JointKind::Elbow,
            _ => continue,
        };
        // The chain below: one child after another (a limb does not fork before its end).
        let mut chain = vec![j];
        while let [c] = children(*chain.last().unwrap())[..] {
            chain.push(c);
        }
        if chain.iter().any(|&k| kinds[k] == lower) {
            continue;
        }
        let part = part_of(j);
        let top = joint_at(part);
        let points = &model.parts[part].positions;
        let cuts = match (kinds[j], chain.get(1)) {
            (JointKind::Hip, None) => leg_cuts(points, top),
            (_, None) => arm_cuts(points, top),
            (k, Some(&next)) => {
                // The chunk runs from its joint to the next one: only the middle joint is missing.
                let below = joint_at(part_of(next));
                let share = if k == JointKind::Hip {
                    PROPORTIONS.thigh / (PROPORTIONS.thigh + PROPORTIONS.shank)
                } else {
                    PROPORTIONS.upper_arm / (PROPORTIONS.upper_arm + PROPORTIONS.forearm)
                };
                let axis = (below - top).normalize_or_zero();
                vec![Cut { point: top + (below - top) * share, normal: axis, kind: lower, share: Some(share) }]
            }
        };
        let cuts: Vec<Cut> = cuts.into_iter().filter(|c| c.normal != Vec3::ZERO).collect();
        if !cuts.is_empty() {
            out.push(Split { part, kind: kinds[j], cuts });
        }
    }
    out
}

/// A whole leg from its hip joint `top` down: ankle, then knee between hip and ankle.
fn leg_cuts(points: &[Vec3], top: Vec3) -> Vec<Cut> {
    let b = Aabb::of(points.iter().copied());
    let sole = b.min.y;
    let length = top.y - sole;
    if length <= 0.0 {
        return Vec::new();
    }
    let mid = sole + 0.5 * length;
    // The column: the footprint of the leg's upper half.
    let column = Aabb::of(points.iter().copied().filter(|p| p.y >= mid).map(|p| Vec3::new(p.x, 0.0, p.z)));
    let margin = FOOT_OUT_OF_COLUMN * length;
    let outside = |p: &Vec3| {
        let (x, z) = (p.x, p.z);
        x < column.min.x - margin || x > column.max.x + margin || z < column.min.z - margin || z > column.max.z + margin
    };
    let foot_top = points.iter().filter(|p| p.y < mid && outside(p)).map(|p| p.y).fold(f32::NEG_INFINITY, f32::max);
    let human =
        sole + length * PROPORTIONS.foot_height / (PROPORTIONS.thigh + PROPORTIONS.shank + PROPORTIONS.foot_height);
    let ankle_y = if foot_top > sole + 1e-3 * length { foot_top.max(human) } else { human };
    let c = if column.is_empty() { b.center() } else { column.center() };
    let ankle = Vec3::new(c.x, ankle_y, c.z);
    let share = PROPORTIONS.thigh / (PROPORTIONS.thigh + PROPORTIONS.shank);
    let knee = top + (ankle - top) * share;
    vec![
        Cut { point: knee, normal: (ankle - top).normalize_or_zero(), kind: JointKind::Knee, share: Some(share) },
        Cut { point: ankle, normal: -Vec3::Y, kind: JointKind::Ankle, share: None },
    ]
}

/// The medial line of a leg is sampled in this many slices along it.
const MEDIAL_SLICES: usize = 16;

/// Where along a leg (share of the line from its joint to its foot) its knee may be.
const KNEE_SPAN: [f32; 2] = [0.2, 0.8];

/// About this many points sample a leg's surface for its medial line.
const MEDIAL_SAMPLES: usize = 4000;

/// A leg counts as bent when its medial line leaves the line from its joint to its foot by this
/// share of that line's length.
const BENT: f32 = 0.08;

/// A whole leg of a many-legged body from its joint `top` to its foot (its lowest points): the knee
/// where the leg's medial line (the area-weighted mean of each slice across it: a low-poly leg's
/// few corners say little) bends farthest from the line top → foot, or halfway down a straight
/// leg; the plane is across that line.
fn animal_leg_cut(part: &Part, top: Vec3, kind: JointKind) -> Vec<Cut> {
    let points = &part.positions;
    let low = points.iter().map(|p| p.y).fold(f32::INFINITY, f32::min);
    let reach = points.iter().map(|p| p.distance(top)).fold(0.0f32, f32::max);
    let sole: Vec<Vec3> = points.iter().copied().filter(|p| p.y <= low + 0.02 * reach).collect();
    if sole.is_empty() {
        return Vec::new();
    }
    let foot = crate::geom::mean(&sole);
    let chord = foot - top;
    let length = chord.length();
    let Some(axis) = chord.try_normalize() else { return Vec::new() };
    // The surface sampled evenly: each triangle on a lattice as fine as its share of the area.
    let area = |[a, b, c]: [Vec3; 3]| 0.5 * (b - a).cross(c - a).length();
    let tris: Vec<[Vec3; 3]> = part.triangles.iter().map(|t| t.map(|i| points[i as usize])).collect();
    let total: f32 = tris.iter().map(|&t| area(t)).sum::<f32>().max(f32::MIN_POSITIVE);
    let mut sums = [(Vec3::ZERO, 0.0f32); MEDIAL_SLICES];
    for &t in &tris {
        let share = area(t) / total;
        let k = (share * MEDIAL_SAMPLES as f32).sqrt().ceil().clamp(1.0, 64.0) as usize;
        let w = area(t) / (k * k) as f32;
        for (i, j) in (0..k).flat_map(|i| (0..k - i).map(move |j| (i, j))) {
            for (u, v) in [(i as f32 + 1.0 / 3.0, j as f32 + 1.0 / 3.0), (i as f32 + 2.0 / 3.0, j as f32 + 2.0 / 3.0)] {
                if u + v > k as f32 {
                    continue;
                }
                let (u, v) = (u / k as f32, v / k as f32);
                let p = t[0] + (t[1] - t[0]) * u + (t[2] - t[0]) * v;
                let along = ((p - top).dot(axis) / length).clamp(0.0, 0.9999);
                let s = &mut sums[(along * MEDIAL_SLICES as f32) as usize];
                *s = (s.0 + p * w, s.1 + w);
            }
        }
    }
    let off_line = |p: Vec3| {
        let d = p - top;
        (d - axis * d.dot(axis)).length()
    };
    // A knee lies in the leg's middle stretch: a hoof or a paw bending at the very end is a foot.
    let middle = (KNEE_SPAN[0] * MEDIAL_SLICES as f32) as usize..(KNEE_SPAN[1] * MEDIAL_SLICES as f32) as usize;
    let bend = sums[middle]
        .iter()
        .filter(|s| s.1 > 0.0)
        .map(|s| s.0 / s.1)
        .max_by(|a, b| off_line(*a).total_cmp(&off_line(*b)))
        .filter(|&m| off_line(m) > BENT * length);
    let knee = bend.unwrap_or(top + chord * 0.5);
    vec![Cut { point: knee, normal: axis, kind, share: None }]
}

/// A whole arm from its shoulder joint `top` out along its long axis: elbow and wrist by ratio.
fn arm_cuts(points: &[Vec3], top: Vec3) -> Vec<Cut> {
    let mut axis = principal_axis(points);
    let centre = crate::geom::mean(points);
    if (centre - top).dot(axis) < 0.0 {
        axis = -axis;
    }
    let length = points.iter().map(|p| (*p - top).dot(axis)).fold(0.0f32, f32::max);
    if length <= 0.0 {
        return Vec::new();
    }
    let p = &PROPORTIONS;
    let total = p.upper_arm + p.forearm + p.hand;
    vec![
        Cut {
            point: top + axis * length * p.upper_arm / total,
            normal: axis,
            kind: JointKind::Elbow,
            share: Some(p.upper_arm / (p.upper_arm + p.forearm)),
        },
        Cut {
            point: top + axis * length * (p.upper_arm + p.forearm) / total,
            normal: axis,
            kind: JointKind::Wrist,
            share: None,
        },
    ]
}

/// Cuts the planned chunks in `model`: the first piece keeps the chunk's place, the others are
/// new parts of the same object named `<part>.<kind>`. Returns what each part is (None for parts
/// that were not cut).
pub(super) fn apply(model: &mut Model, splits: &[Split]) -> Vec<Option<Piece>> {
    let mut hints = vec![None; model.parts.len()];
    for s in splits {
        let original = model.parts[s.part].clone();
        let mut rest = (original.positions.clone(), original.triangles.clone());
        let mut pieces: Vec<(Piece, (Vec<Vec3>, Vec<[u32; 3]>))> = Vec::new();
        let mut piece = Piece { kind: s.kind, at: None, share: None };
        for c in &s.cuts {
            let [near, far] = slice(&rest.0, &rest.1, c.point, c.normal);
            if near.1.is_empty() || far.1.is_empty() {
                continue;
            }
            pieces.push((piece, near));
            rest = far;
            piece = Piece { kind: c.kind, at: Some(c.point), share: c.share };
        }
        pieces.push((piece, rest));
        if pieces.len() < 2 {
            continue;
        }
        for (k, (piece, (positions, triangles))) in pieces.into_iter().enumerate() {
            if k == 0 {
                let p = &mut model.parts[s.part];
                p.positions = positions;
                p.triangles = triangles;
                hints[s.part] = Some(piece);
            } else {
                model.parts.push(Part {
                    name: format!("{}.{}", original.name, piece.kind.as_str()),
                    positions,
                    triangles,
                    parent_hint: None,
                    ..original.clone()
                });
                hints.push(Some(piece));
            }
        }
    }
    hints
}
