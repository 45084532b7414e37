//! Legs posed off the ground — a flamingo resting on one leg with the other tucked up, a dog with
//! a paw raised — are stood on it before the anatomy is read: each segment of such a leg turns
//! rigidly to the pose of the same segment of its counterpart on the other side, mirrored, so its
//! joints rest as a standing leg's do (frames, limits and gaits read a standing pose, as an
//! artist's T-pose would give them). The segments' shapes say how each turns: their principal
//! axes matched to the mirrored counterpart's, the sign and order that fit its surface best.

use super::parts::Geo;
use super::tree::Tree;
use crate::geom::power_iteration;
use crate::model::Model;
use crate::spatial::TriangleTree;
use glam::{DVec3, Mat3, Quat, Vec3};

/// A leg whose lowest point is this share of its counterpart's length above the ground is posed
/// off it (a stride in a walking pose lifts a foot less).
const OFF_GROUND: f32 = 0.25;

/// A counterpart reaches the ground when its lowest point is within this share of its length.
const ON_GROUND: f32 = 0.05;

/// Points of a segment scored against the counterpart's surface (a subsample: the fit of a few
/// hundred points is as telling as all of them).
const SCORED_POINTS: usize = 256;

/// One leg's segments: the parts each chain joint moves (its own, its accessories', and for the
/// last those of everything below it), in chain order.
fn segments(tree: &Tree, leg: &[usize]) -> Vec<Vec<usize>> {
    let chain: Vec<usize> = leg.iter().map(|&j| tree.order[j]).collect();
    let mut out: Vec<Vec<usize>> = vec![Vec::new(); chain.len()];
    for p in 0..tree.parent.len() {
        // The part that carries p (its host for an accessory), then up to the chain.
        let mut q = tree.host[p].unwrap_or(p);
        let seg = loop {
            if let Some(k) = chain.iter().position(|&c| c == q) {
                break Some(k);
            }
            match tree.parent[q] {
                Some(up) => q = up,
                None => break None,
            }
        };
        if let Some(k) = seg {
            out[k].push(p);
        }
    }
    out
}

fn lowest(model: &Model, parts: &[usize]) -> f32 {
    parts.iter().flat_map(|&p| model.parts[p].positions.iter().map(|v| v.y)).fold(f32::INFINITY, f32::min)
}

/// A surface made of some parts' triangles, mirrored through the plane x = `mirror_x` when given.
fn surface(model: &Model, parts: &[usize], mirror_x: Option<f32>) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let (mut positions, mut triangles) = (Vec::new(), Vec::new());
    for &p in parts {
        let part = &model.parts[p];
        let base = positions.len() as u32;
        positions.extend(part.positions.iter().map(|&v| match mirror_x {
            Some(x) => Vec3::new(2.0 * x - v.x, v.y, v.z),
            None => v,
        }));
        triangles.extend(part.triangles.iter().map(|t| t.map(|i| i + base)));
    }
    (positions, triangles)
}

/// Area-weighted centre and principal axes (largest spread first, right-handed) of a surface.
fn principal_frame(positions: &[Vec3], triangles: &[[u32; 3]]) -> (Vec3, [Vec3; 3]) {
    let tris: Vec<(DVec3, f64)> = triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|i| positions[i as usize].as_dvec3());
            ((a + b + c) / 3.0, (b - a).cross(c - a).length() * 0.5)
        })
        .collect();
    let area: f64 = tris.iter().map(|t| t.1).sum::<f64>().max(1e-30);
    let m = tris.iter().map(|(c, a)| *c * *a).sum::<DVec3>() / area;
    let mut cov = [[0.0f64; 3]; 3];
    for (c, a) in &tris {
        let d = (*c - m).to_array();
        for i in 0..3 {
            for j in 0..3 {
                cov[i][j] += a * d[i] * d[j];
            }
        }
    }
    let a1 = power_iteration(&cov);
    // Deflated: what spreads across the first axis.
    let l1 = a1.dot(DVec3::from_array(cov.map(|r| DVec3::from_array(r).dot(a1))));
    for i in 0..3 {
        for j in 0..3 {
            cov[i][j] -= l1 * a1[i] * a1[j];
        }
    }
    let a2 = power_iteration(&cov);
    let a2 = (a2 - a1 * a2.dot(a1)).try_normalize().unwrap_or_else(|| a1.any_orthonormal_vector());
    (m.as_vec3(), [a1.as_vec3(), a2.as_vec3(), a1.cross(a2).as_vec3()])
}

/// The rigid move of a segment (`own`) onto its target shape: centre onto centre, principal axes
/// onto the target's — of the eight proper sign-and-order choices the one whose points lie nearest
/// the target's surface on average. Returns the centres (from, to) and the turn.
fn fit(own: (&[Vec3], &[[u32; 3]]), target: (&[Vec3], &[[u32; 3]])) -> (Vec3, Vec3, Quat) {
    let (c_own, e) = principal_frame(own.0, own.1);
    let (c_target, f) = principal_frame(target.0, target.1);
    let tree = TriangleTree::new(target.0, target.1);
    let stride = own.0.len().div_ceil(SCORED_POINTS).max(1);
    // Each point's distance counts up to a tenth of the target's size (a wrong turn leaves most
    // points that far off; the search stops there), and a choice is dropped once it scores worse
    // than the best so far.
    let cap = 0.1 * crate::geom::Aabb::of(target.0.iter().copied()).diagonal();
    let score = |r: Mat3, best: f32| -> f32 {
        let mut sum = 0.0;
        for &p in own.0.iter().step_by(stride) {
            sum += tree.distance_within(c_target + r * (p - c_own), cap).min(cap);
            if sum >= best {
                break;
            }
        }
        sum
    };
    let own_axes = Mat3::from_cols(e[0], e[1], e[2]);
    let mut best = (f32::INFINITY, Quat::IDENTITY);
    for (order, flip) in [([0, 1, 2], 1.0), ([0, 2, 1], -1.0)] {
        for signs in [[1.0, 1.0, 1.0], [1.0, -1.0, -1.0], [-1.0, 1.0, -1.0], [-1.0, -1.0, 1.0]] {
            // Signs whose product makes the map proper for this axis order.
            let s = [signs[0], signs[1], signs[2] * flip];
            let target_axes = Mat3::from_cols(f[order[0]] * s[0], f[order[1]] * s[1], f[order[2]] * s[2]);
            let r = target_axes * own_axes.transpose();
            let d = score(r, best.0);
            if d < best.0 {
                best = (d, Quat::from_mat3(&r).normalize());
            }
        }
    }
    (c_own, c_target, best.1)
}

/// Stands every leg posed off the ground on the mirror of its counterpart's pose (see the module
/// note), moving its parts in `model` and its joints in `tree` (the tree stays: which part hangs
/// from which is not a matter of pose), and measuring the moved parts again in `geo`. Each
/// segment goes onto the mirrored segment of the counterpart and each joint onto the mirrored
/// joint (a folded leg's own contacts say little about where its straightened joints are); the
/// leg then rolls about its hip so its foot is under it, as a one-legged stance tucks the
/// standing foot under the body and its mirror would stand on it — the foot carried along flat.
/// Says what it did in the tree's warnings.
pub(super) fn stand_legs(model: &mut Model, geo: &mut [Geo], tree: &mut Tree, scenery: &[bool]) {
    let body: Vec<usize> = (0..model.parts.len()).filter(|&p| !scenery[p]).collect();
    let ground = lowest(model, &body);
    let Some(&root) = tree.order.first() else { return };
    let mid_x = geo[root].centre.x;
    let mirror = |v: Vec3| Vec3::new(2.0 * mid_x - v.x, v.y, v.z);
    let legs = tree.naming.legs.clone();
    let centres: Vec<Vec3> = geo.iter().map(|g| g.centre).collect();
    let joint = |tree: &Tree, p: usize| tree.link_at[p].map(|l| l.0).unwrap_or(centres[p]);
    let hips: Vec<Vec3> = legs.iter().map(|leg| joint(tree, tree.order[leg[0]])).collect();
    // Each leg's lowest point and its hip's height above the ground.
    let heights: Vec<(f32, f32)> = legs
        .iter()
        .zip(&hips)
        .map(|(leg, hip)| (lowest(model, &segments(tree, leg).concat()) - ground, hip.y - ground))
        .collect();
    for (i, leg) in legs.iter().enumerate() {
        let Some(c) = counterpart(&hips, &legs, i, mid_x, &heights) else { continue };
        let (mine, theirs) = (segments(tree, leg), segments(tree, &legs[c]));
        let Some(moves) = fits(model, &mine, &theirs, mid_x) else { continue };
        // The roll that brings the mirrored foot under the hip.
        let hip = mirror(hips[c]);
        let foot = moves.last().map(|m| m.1).unwrap_or(hip) - hip;
        let roll = Quat::from_rotation_arc(Vec3::new(foot.x, foot.y, 0.0).normalize_or(-Vec3::Y), -Vec3::Y);
        let rolled = |v: Vec3| hip + roll * (v - hip);
        let last = mine.len() - 1;
        for (k, (seg, (from, to, r))) in mine.iter().zip(moves).enumerate() {
            // The foot goes with its joint but keeps its mirrored turn: flat, as the other's.
            let carried = if k == last {
                rolled(mirror(joint(tree, tree.order[legs[c][k]]))) - mirror(joint(tree, tree.order[legs[c][k]]))
            } else {
                Vec3::ZERO
            };
            let place = |v: Vec3| if k == last { to + r * (v - from) + carried } else { rolled(to + r * (v - from)) };
            for &p in seg {
                model.parts[p].positions.iter_mut().for_each(|v| *v = place(*v));
                let theirs_joint = joint(tree, tree.order[legs[c][k]]);
                if let Some(l) = tree.link_at[p].as_mut() {
                    l.0 = if p == tree.order[leg[k]] { rolled(mirror(theirs_joint)) } else { place(l.0) };
                }
                geo[p] = super::parts::analyse_part(&model.parts[p]);
            }
        }
        let names: Vec<&str> = leg.iter().map(|&j| tree.naming.names[j].as_str()).collect();
        let note = format!(
            "the leg {} rested {:.0} % of its length off the ground (posed): it stands as the mirror of {}",
            names.join("→"),
            100.0 * heights[i].0 / heights[c].1.max(1e-6),
            tree.naming.names[legs[c][0]]
        );
        tree.warnings.push(note);
    }
}

/// How each segment moves onto the mirror of its counterpart (its centre from, to, and its turn),
/// or None when a segment or its counterpart has no surface to fit.
fn fits(model: &Model, mine: &[Vec<usize>], theirs: &[Vec<usize>], mid_x: f32) -> Option<Vec<(Vec3, Vec3, Quat)>> {
    mine.iter()
        .zip(theirs)
        .map(|(seg, other)| {
            let own = surface(model, seg, None);
            let target = surface(model, other, Some(mid_x));
            (!own.1.is_empty() && !target.1.is_empty()).then(|| fit((&own.0, &own.1), (&target.0, &target.1)))
        })
        .collect()
}

/// The leg on the other side that mirrors leg `i` (as many joints, its hip nearest the mirror of
/// `i`'s), when `i` is posed off the ground and it stands on it.
fn counterpart(hips: &[Vec3], legs: &[Vec<usize>], i: usize, mid_x: f32, heights: &[(f32, f32)]) -> Option<usize> {
    let mirrored = Vec3::new(2.0 * mid_x - hips[i].x, hips[i].y, hips[i].z);
    (0..legs.len())
        .filter(|&c| c != i && legs[c].len() == legs[i].len())
        .filter(|&c| (hips[c].x - mid_x) * (hips[i].x - mid_x) < 0.0)
        .filter(|&c| heights[c].0 <= ON_GROUND * heights[c].1 && heights[i].0 > OFF_GROUND * heights[c].1)
        .min_by(|&a, &b| hips[a].distance(mirrored).total_cmp(&hips[b].distance(mirrored)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::box_mesh;

    /// An L of two boxes (no symmetry a fit could mistake) as one surface.
    fn ell() -> (Vec<Vec3>, Vec<[u32; 3]>) {
        let (mut p, mut t) = box_mesh(Vec3::ZERO, Vec3::new(0.2, 1.0, 0.3));
        let (q, u) = box_mesh(Vec3::new(0.0, 0.0, 0.3), Vec3::new(0.2, 0.15, 0.8));
        let base = p.len() as u32;
        p.extend(q);
        t.extend(u.iter().map(|x| x.map(|i| i + base)));
        (p, t)
    }

    #[test]
    fn a_fit_finds_the_turn_and_the_move_that_put_a_shape_onto_another() {
        let (target, tris) = ell();
        let turn = Quat::from_euler(glam::EulerRot::YXZ, 2.1, -0.7, 0.4);
        let shift = Vec3::new(0.5, -2.0, 1.0);
        let own: Vec<Vec3> = target.iter().map(|&v| turn * v + shift).collect();
        let (from, to, r) = fit((&own, &tris), (&target, &tris));
        for (a, b) in own.iter().zip(&target) {
            assert!((to + r * (*a - from)).distance(*b) < 1e-3, "{a} → {b}");
        }
        assert!(r.angle_between(turn.inverse()) < 1e-3);
    }

    #[test]
    fn a_mirrored_surface_is_the_mirror_image_of_its_parts() {
        let (p, t) = ell();
        let model = Model {
            parts: vec![crate::model::Part { positions: p.clone(), triangles: t, ..Default::default() }],
            ..Default::default()
        };
        let (m, tris) = surface(&model, &[0], Some(1.0));
        assert_eq!(tris.len(), 24);
        assert_eq!(m[7], Vec3::new(2.0 - p[7].x, p[7].y, p[7].z));
    }
}
