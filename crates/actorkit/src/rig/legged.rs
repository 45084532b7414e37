//! Names, kinds and sides of the legs of bodies with more than two (quadrupeds, insects,
//! spiders): which way the body faces, each leg's side and place front to back, and its upper and
//! lower joints — hip and knee, a quadruped's forelegs shoulder and elbow.
//!
//! Facing comes from the body's layout: the legs stand in rows along the body's long axis, and the
//! head end is the one with the paired parts (eyes, ears, horns, antennae), else the smaller end
//! (a spider's head against its abdomen).

use super::anatomy::{JointKind, Side};
use super::nodes::{children, subtree, BodyPlan, Naming, Node};
use glam::Vec3;

/// Two parts mirror each other across the body's midline when their distances along the body
/// differ by less than this share of the legs' spread, and their offsets across it match as well.
const PAIR_TOLERANCE: f32 = 0.15;

/// Legs stand in rows along the body when their spread along one axis passes the other's by this
/// factor; a square stance (a cube pet's) says nothing.
const ROWS: f32 = 1.3;

/// The body's long axis (±X or ±Z, sign unknown) from where its legs leave it; None for a square
/// stance.
fn long_axis(nodes: &[Node], legs: &[Vec<usize>]) -> Option<Vec3> {
    let hips: Vec<Vec3> = legs.iter().map(|l| nodes[l[0]].joint).collect();
    let mean = crate::geom::mean(&hips);
    let (sx, sz) = hips.iter().fold((0.0, 0.0), |(x, z), h| (x + (h.x - mean.x).powi(2), z + (h.z - mean.z).powi(2)));
    if sx > ROWS * ROWS * sz {
        Some(Vec3::X)
    } else if sz > ROWS * ROWS * sx {
        Some(Vec3::Z)
    } else {
        None
    }
}

/// Which way a many-legged body faces (snapped to ±X/±Z), and the cue: along its long axis (or,
/// for a square stance, whichever axis has head parts paired across it).
pub(super) fn facing(nodes: &[Node], root: usize, legs: &[Vec<usize>]) -> Option<(Vec3, String)> {
    if legs.len() < 3 {
        return None;
    }
    match long_axis(nodes, legs) {
        Some(axis) => facing_along(nodes, root, legs, axis),
        None => [Vec3::Z, Vec3::X]
            .into_iter()
            .find_map(|axis| facing_along(nodes, root, legs, axis).filter(|f| f.1 == PAIRED)),
    }
}

const PAIRED: &str = "paired head parts";

/// The head end along `axis`: paired parts first, else the smaller end.
fn facing_along(nodes: &[Node], root: usize, legs: &[Vec<usize>], axis: Vec3) -> Option<(Vec3, String)> {
    let across = Vec3::Y.cross(axis);
    let centre = nodes[root].joint;
    let in_legs: Vec<usize> = legs.iter().flat_map(|l| l.iter().flat_map(|&s| subtree(nodes, s))).collect();
    let others: Vec<usize> = (0..nodes.len()).filter(|&i| i != root && !in_legs.contains(&i)).collect();
    let spread = legs.iter().map(|l| (nodes[l[0]].joint - centre).dot(axis).abs()).fold(0.0f32, f32::max).max(1e-6);
    let along = |i: usize| (nodes[i].centre - centre).dot(axis);
    let side = |i: usize| (nodes[i].centre - centre).dot(across);
    // Paired parts: the mean place along the body of every mirrored pair.
    let mut pairs = Vec::new();
    for (k, &a) in others.iter().enumerate() {
        for &b in &others[k + 1..] {
            let tol = PAIR_TOLERANCE * spread;
            if (along(a) - along(b)).abs() < tol
                && side(a) * side(b) < 0.0
                && (side(a) + side(b)).abs() < tol
                && side(a).abs() > 0.5 * tol
            {
                pairs.push(0.5 * (along(a) + along(b)));
            }
        }
    }
    let mean_pair = pairs.iter().sum::<f32>() / pairs.len().max(1) as f32;
    if !pairs.is_empty() && mean_pair.abs() > PAIR_TOLERANCE * spread {
        return Some((axis * mean_pair.signum(), PAIRED.to_string()));
    }
    // Else the trunk's two ends: the smaller one is the head.
    let ends: Vec<usize> = children(nodes, root).into_iter().filter(|c| others.contains(c)).collect();
    let size = |i: usize| subtree(nodes, i).iter().map(|&k| nodes[k].length).sum::<f32>();
    let front = ends.iter().copied().filter(|&c| along(c) > 0.0).map(size).fold(0.0f32, f32::max);
    let back = ends.iter().copied().filter(|&c| along(c) < 0.0).map(size).fold(0.0f32, f32::max);
    if front > 0.0 && back > 0.0 && (front - back).abs() > 0.2 * front.max(back) {
        return Some((if front < back { axis } else { -axis }, "the smaller end of the body".to_string()));
    }
    None
}

/// Names, kinds and sides of each leg (the body faces +Z by now): sides by position, legs
/// numbered front to back on each side; the upper joint is the first long link, the lower the
/// next (or what a cut piece says it is).
pub(super) fn name_legs(nodes: &[Node], root: usize, plan: BodyPlan, legs: &[Vec<usize>], out: &mut Naming) {
    let centre = nodes[root].joint;
    let side_of = |l: &[usize]| if nodes[l[0]].joint.x >= centre.x { Side::Left } else { Side::Right };
    let mut order: Vec<usize> = (0..legs.len()).collect();
    order.sort_by(|&a, &b| nodes[legs[b][0]].joint.z.total_cmp(&nodes[legs[a][0]].joint.z));
    let mut count = [0usize; 2];
    for k in order {
        let leg = &legs[k];
        let side = side_of(leg);
        let n = &mut count[usize::from(side == Side::Right)];
        *n += 1;
        let foreleg = plan == BodyPlan::Quadruped && *n == 1;
        let (upper, lower) =
            if foreleg { (JointKind::Shoulder, JointKind::Elbow) } else { (JointKind::Hip, JointKind::Knee) };
        let kinds = leg_kinds(nodes, leg, upper, lower);
        let s = if side == Side::Left { "l" } else { "r" };
        // A quadruped's legs are told apart by their kinds; insects' and spiders' by number.
        let tag = if plan == BodyPlan::Quadruped { s.to_string() } else { format!("{s}{n}") };
        let mut piece = 0;
        for (i, &j) in leg.iter().enumerate() {
            out.kinds[j] = kinds[i];
            out.sides[j] = side;
            out.names[j] = if kinds[i] == JointKind::Generic {
                piece += 1;
                format!("leg_{tag}_{piece}")
            } else {
                format!("{}_{tag}", kinds[i].as_str())
            };
        }
    }
}

/// The upper and lower joints of a leg chain: pieces cut at inferred joints say what they are;
/// else the first link at least a quarter of the leg is the upper, the next such one the lower.
fn leg_kinds(nodes: &[Node], c: &[usize], upper: JointKind, lower: JointKind) -> Vec<JointKind> {
    let mut kinds = vec![JointKind::Generic; c.len()];
    if c.iter().any(|&i| nodes[i].kind.is_some()) {
        for (k, &i) in c.iter().enumerate() {
            kinds[k] = match nodes[i].kind {
                Some(JointKind::Hip | JointKind::Shoulder) => upper,
                Some(JointKind::Knee | JointKind::Elbow) => lower,
                _ => JointKind::Generic,
            };
        }
        return kinds;
    }
    let len =
        |k: usize| if k + 1 < c.len() { nodes[c[k]].joint.distance(nodes[c[k + 1]].joint) } else { nodes[c[k]].length };
    let total: f32 = (0..c.len()).map(len).sum();
    let long: Vec<usize> = (0..c.len()).filter(|&k| len(k) >= 0.25 * total).collect();
    let u = long.first().copied().unwrap_or(0);
    kinds[u] = upper;
    if let Some(&l) = long.iter().find(|&&k| k > u) {
        kinds[l] = lower;
    }
    kinds
}
