//! Names, kinds and sides (design step 5): humanoid chains from topology and geometry — legs are
//! the two chains that reach the ground, arms the two that leave the chest sideways, the head the
//! one that rises — with part names as side hints (Le/Ri, L/R, Left/Right, Li/Re).

use super::anatomy::{JointKind, Side};
use super::nodes::{children, side_from_name, slug, subtree, BodyPlan, Naming, Node};
use super::tuning::TUNING;
use glam::Vec3;

/// Follows a limb outward from `start`, always into the child with the largest subtree.
fn chain(nodes: &[Node], start: usize) -> Vec<usize> {
    let mut out = vec![start];
    let mut cur = start;
    loop {
        let kids = children(nodes, cur);
        let Some(&next) = kids.iter().max_by_key(|&&k| subtree(nodes, k).len()) else {
            break;
        };
        out.push(next);
        cur = next;
    }
    out
}

fn snap(d: Vec3) -> Option<Vec3> {
    let h = Vec3::new(d.x, 0.0, d.z);
    if h.length() < 1e-9 {
        return None;
    }
    Some(if h.x.abs() > h.z.abs() { Vec3::X * h.x.signum() } else { Vec3::Z * h.z.signum() })
}

/// The body and its legs: the trunk is the root and the pieces between it and a fork of legs
/// (a waist, a pelvis carrying the hind legs); the legs are the chains that leave the trunk and
/// carry it on the ground, plus a leg held up (a flamingo's) that mirrors one of them — as many
/// links, attached as high, as long. Tails, trunks, antennae, wings and arms do not reach down.
pub struct Found {
    /// Trunk pieces below the root, root side first (the humanoid's waist).
    pub spine: Vec<usize>,
    pub legs: Vec<Vec<usize>>,
}

pub fn find_legs(nodes: &[Node], root: usize, height: f32) -> Found {
    let ground = nodes.iter().map(|x| x.low).fold(f32::INFINITY, f32::min);
    let reaches = |i: usize| subtree(nodes, i).iter().any(|&k| nodes[k].low < ground + TUNING.ground_band * height);
    let reaching = |i: usize| children(nodes, i).into_iter().filter(|&c| reaches(c)).collect::<Vec<_>>();
    // A trunk piece leads, through at most a few single pieces, to two or more reaching chains.
    let forks_below = |c: usize| {
        let mut x = c;
        for _ in 0..=TUNING.spine_pieces {
            match reaching(x)[..] {
                [] => return false,
                [one] => x = one,
                _ => return true,
            }
        }
        false
    };
    let mut found = Found { spine: Vec::new(), legs: Vec::new() };
    let mut trunk = vec![root];
    let mut k = 0;
    while k < trunk.len() {
        for c in reaching(trunk[k]) {
            if forks_below(c) && found.spine.len() < TUNING.spine_pieces {
                found.spine.push(c);
                trunk.push(c);
            } else {
                found.legs.push(chain(nodes, c));
            }
        }
        k += 1;
    }
    // Legs lift the trunk off the ground: a chain that reaches no lower than the trunk itself
    // (a shaft sunk into the base of a robot arm) carries nothing.
    let trunk_low = trunk.iter().map(|&t| nodes[t].low).fold(f32::INFINITY, f32::min);
    let lowest =
        |c: &[usize]| c.iter().flat_map(|&i| subtree(nodes, i)).map(|k| nodes[k].low).fold(f32::INFINITY, f32::min);
    found.legs.retain(|l| lowest(l) < trunk_low - TUNING.legs_lift * height);
    // A leg held up: a chain off the trunk that mirrors a standing leg.
    let links = |c: &[usize]| c.windows(2).map(|w| nodes[w[0]].joint.distance(nodes[w[1]].joint)).sum::<f32>();
    let standing = found.legs.clone();
    for &t in &trunk {
        for c in children(nodes, t) {
            if trunk.contains(&c) || found.legs.iter().any(|l| l[0] == c) {
                continue;
            }
            let held = chain(nodes, c);
            let mirrors = standing.iter().any(|l| {
                l.len() >= 2
                    && l.len() == held.len()
                    && (nodes[l[0]].joint.y - nodes[c].joint.y).abs() < TUNING.lateral * height
                    && (links(&held) - links(l)).abs() < 0.3 * links(l)
            });
            if mirrors {
                found.legs.push(held);
            }
        }
    }
    found
}

/// The limbs off the trunk, by role: the waist pieces, each leg's chain, the lateral limbs that
/// are arms (rods) or wings (plates), and the head (the highest other child rising above the root).
struct Limbs {
    spine: Vec<usize>,
    legs: Vec<Vec<usize>>,
    arms: Vec<usize>,
    wings: Vec<usize>,
    head: Option<usize>,
}

fn limbs(nodes: &[Node], root: usize, height: f32, found: Found) -> Limbs {
    let starts: Vec<usize> = found.legs.iter().map(|l| l[0]).collect();
    let root_kids: Vec<usize> =
        children(nodes, root).into_iter().filter(|c| !found.spine.contains(c) && !starts.contains(c)).collect();
    let lateral = |i: usize| {
        (nodes[i].joint.x - nodes[root].joint.x).abs().max((nodes[i].centre.x - nodes[root].joint.x).abs())
            > TUNING.lateral * height
    };
    let head = root_kids
        .iter()
        .copied()
        .filter(|&c| !lateral(c) && nodes[c].centre.y > nodes[root].joint.y)
        .max_by(|a, b| nodes[*a].centre.y.total_cmp(&nodes[*b].centre.y));
    Limbs {
        arms: root_kids.iter().copied().filter(|&c| lateral(c) && !nodes[c].flat).collect(),
        wings: root_kids.iter().copied().filter(|&c| lateral(c) && nodes[c].flat).collect(),
        legs: starts.iter().map(|&l| chain(nodes, l)).collect(),
        spine: found.spine,
        head,
    }
}

/// Names the tree (`root` is node 0's index in `nodes`; `height` the actor's height), in phases:
/// legs and body plan, limbs by role, biped or humanoid, facing, then the names and kinds.
pub fn name(nodes: &[Node], root: usize, height: f32) -> Naming {
    let n = nodes.len();
    let found = find_legs(nodes, root, height);
    let mut out = Naming {
        kinds: vec![JointKind::Generic; n],
        sides: vec![Side::Center; n],
        names: vec![String::new(); n],
        humanoid: false,
        plan: BodyPlan::of_legs(found.legs.len()),
        legs: found.legs.clone(),
        facing: None,
    };
    out.kinds[root] = JointKind::Root;
    let l = limbs(nodes, root, height, found);
    let opposite =
        |a: usize, b: usize| (nodes[a].joint.x - nodes[root].joint.x) * (nodes[b].joint.x - nodes[root].joint.x) < 0.0;
    let biped = l.legs.len() == 2 && opposite(l.legs[0][0], l.legs[1][0]);
    out.humanoid = biped && l.arms.len() == 2 && opposite(l.arms[0], l.arms[1]) && l.wings.is_empty();
    if !biped {
        if l.legs.len() == 2 {
            // Two legs side by side along x: the actor faces ±X; the rig turns it and names again.
            out.facing = feet_facing(nodes, &l.legs);
        } else if l.legs.len() >= 3 {
            out.facing = super::legged::facing(nodes, root, &l.legs);
            super::legged::name_legs(nodes, root, out.plan, &l.legs, &mut out);
        }
        name_rest(nodes, &mut out);
        return out;
    }
    let arm_chains: Vec<Vec<usize>> =
        if out.humanoid { l.arms.iter().map(|&a| chain(nodes, a)).collect() } else { Vec::new() };
    out.facing = facing(nodes, &l, &arm_chains);
    name_biped(nodes, root, height, &l, &arm_chains, &mut out);
    name_rest(nodes, &mut out);
    out
}

/// Facing: feet point forward; else the face (accessories ahead of the head); else names on both
/// limbs of a pair ("upper le01" is no "Le").
fn facing(nodes: &[Node], l: &Limbs, arm_chains: &[Vec<usize>]) -> Option<(Vec3, String)> {
    if let Some(f) = feet_facing(nodes, &l.legs) {
        return Some(f);
    }
    if let Some(acc) = l.head.and_then(|h| nodes[h].accessories.map(|a| (a, h))) {
        if let Some(f) = snap(acc.0 - nodes[acc.1].centre) {
            return Some((f, "face".to_string()));
        }
    }
    let name_side = |ids: &[usize]| -> Option<Side> {
        let (mut left, mut right) = (0, 0);
        for &i in ids {
            match side_from_name(&nodes[i].part_name) {
                Some(Side::Left) => left += 1,
                Some(Side::Right) => right += 1,
                _ => {}
            }
        }
        match left.cmp(&right) {
            std::cmp::Ordering::Greater => Some(Side::Left),
            std::cmp::Ordering::Less => Some(Side::Right),
            _ => None,
        }
    };
    for pair in [arm_chains, &l.legs[..]] {
        if pair.len() < 2 {
            continue;
        }
        if let (Some(a), Some(b)) = (name_side(&pair[0]), name_side(&pair[1])) {
            if a != b {
                let left = (nodes[pair[0][0]].joint - nodes[pair[1][0]].joint) * a.sign();
                if let Some(f) = snap(left.cross(Vec3::Y)) {
                    return Some((f, "part names".to_string()));
                }
            }
        }
    }
    None
}

/// A biped's names and kinds: chest (a humanoid's root), waist, arms, legs, wings, head. Sides by
/// position (left = +X when facing +Z): the rig turns the model to face +Z before naming.
fn name_biped(nodes: &[Node], root: usize, height: f32, l: &Limbs, arm_chains: &[Vec<usize>], out: &mut Naming) {
    let side_of = |c: &[usize]| if nodes[c[0]].joint.x > nodes[root].joint.x { Side::Left } else { Side::Right };
    // A humanoid's root is its chest; another biped's (a bird's body, a pelvis chosen as root)
    // keeps its part's name.
    out.names[root] = if out.humanoid { "chest".into() } else { slug(&nodes[root].part_name) };
    for (k, &s) in l.spine.iter().enumerate() {
        out.kinds[s] = JointKind::Waist;
        out.names[s] = if k == 0 { "waist".into() } else { format!("waist_{}", k + 1) };
    }
    for c in arm_chains {
        let arm = [JointKind::Shoulder, JointKind::Elbow, JointKind::Wrist];
        let kinds = limb_kinds(nodes, c, TUNING.arm_long_link * height, arm, false);
        name_limb(c, &kinds, "arm", side_of(c), out);
    }
    for c in &l.legs {
        let leg = [JointKind::Hip, JointKind::Knee, JointKind::Ankle];
        let kinds = limb_kinds(nodes, c, TUNING.leg_long_link * height, leg, true);
        name_limb(c, &kinds, "leg", side_of(c), out);
    }
    for &w in &l.wings {
        let c = chain(nodes, w);
        name_limb(&c, &vec![JointKind::Generic; c.len()], "wing", side_of(&c), out);
    }
    if let Some(h) = l.head {
        let c = chain(nodes, h);
        let mut kinds = vec![JointKind::Generic; c.len()];
        kinds[0] = JointKind::Neck;
        name_limb(&c, &kinds, "head", Side::Center, out);
    }
}

/// Every joint not named yet: its part's name, its side from name words; then all made unique.
fn name_rest(nodes: &[Node], out: &mut Naming) {
    for (i, node) in nodes.iter().enumerate() {
        if out.names[i].is_empty() {
            out.names[i] = slug(&node.part_name);
            out.sides[i] = side_from_name(&node.part_name).unwrap_or(Side::Center);
        }
    }
    unique(&mut out.names);
}

/// Feet point forward: each leg's foot is its chain's lowest part beyond the knee, its toes ahead
/// of its joint. None unless both legs have three pieces or more.
fn feet_facing(nodes: &[Node], leg_chains: &[Vec<usize>]) -> Option<(Vec3, String)> {
    if leg_chains.is_empty() || !leg_chains.iter().all(|c| c.len() >= 3) {
        return None;
    }
    let foot = |c: &[usize]| {
        c[2..].iter().copied().min_by(|a, b| nodes[*a].centre.y.total_cmp(&nodes[*b].centre.y)).unwrap_or(c[2])
    };
    let d: Vec3 = leg_chains.iter().map(|c| nodes[foot(c)].centre - nodes[foot(c)].joint).sum();
    snap(d).map(|f| (f, "feet".to_string()))
}

/// Kinds along a limb chain by the length of each link (joint to next joint): short pieces at the
/// root end (a socket, a collar) and between the long bones stay generic. The first long link is
/// the upper bone (shoulder / hip), the next at least half as long the lower (elbow / knee), and
/// the part after it the end (wrist; for a leg, its lowest part: the foot). A limb of one chunk
/// from shoulder to wrist simply has no elbow.
fn limb_kinds(
    nodes: &[Node],
    c: &[usize],
    long: f32,
    [upper, lower, end]: [JointKind; 3],
    lowest_end: bool,
) -> Vec<JointKind> {
    let len =
        |k: usize| if k + 1 < c.len() { nodes[c[k]].joint.distance(nodes[c[k + 1]].joint) } else { nodes[c[k]].length };
    let mut kinds = vec![JointKind::Generic; c.len()];
    if c.iter().any(|&i| nodes[i].kind.is_some()) {
        // Pieces cut at inferred joints say what they are; the rest of the chain stays generic.
        for (k, &i) in c.iter().enumerate() {
            kinds[k] = nodes[i].kind.unwrap_or(JointKind::Generic);
        }
        return kinds;
    }
    let Some(u) = (0..c.len()).find(|&k| len(k) >= long).or(Some(0)) else { return kinds };
    kinds[u] = upper;
    let l = (u + 1..c.len()).find(|&k| len(k) >= 0.5 * len(u) && len(k) >= 0.5 * long);
    let after = l.unwrap_or(u) + 1;
    if let Some(l) = l {
        kinds[l] = lower;
    }
    if after < c.len() {
        let e = if lowest_end && l.is_some() {
            (after..c.len()).min_by(|&a, &b| nodes[c[a]].centre.y.total_cmp(&nodes[c[b]].centre.y)).unwrap_or(after)
        } else {
            after
        };
        kinds[e] = end;
    }
    kinds
}

/// Names a chain by its kinds: `knee_l`; generic pieces as `leg_l_1`, `leg_l_2`...
fn name_limb(c: &[usize], kinds: &[JointKind], limb: &str, side: Side, out: &mut Naming) {
    let suffix = match side {
        Side::Left => "_l",
        Side::Right => "_r",
        Side::Center => "",
    };
    let mut piece = 0;
    for (k, &i) in c.iter().enumerate() {
        out.sides[i] = side;
        out.kinds[i] = kinds[k];
        out.names[i] = if kinds[k] == JointKind::Generic {
            piece += 1;
            format!("{limb}{suffix}_{piece}")
        } else {
            format!("{}{suffix}", kinds[k].as_str())
        };
    }
}

fn unique(names: &mut [String]) {
    let mut seen = std::collections::HashMap::new();
    for nm in names.iter_mut() {
        let k = seen.entry(nm.clone()).or_insert(0);
        *k += 1;
        if *k > 1 {
            *nm = format!("{nm}_{k}");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sides_from_names() {
        assert_eq!(side_from_name("Bein1Li"), Some(Side::Left));
        assert_eq!(side_from_name("Bein4Re"), Some(Side::Right));
        assert_eq!(side_from_name("LowerLegL_1"), Some(Side::Left));
        assert_eq!(side_from_name("upper_arm_R"), Some(Side::Right));
        assert_eq!(side_from_name("LeftFoot"), Some(Side::Left));
        assert_eq!(side_from_name("Le_Hand"), Some(Side::Left));
        assert_eq!(side_from_name("Head"), None);
        assert_eq!(side_from_name("upper arm "), None);
        assert_eq!(side_from_name("HLeib01"), None);
    }

    #[test]
    fn slugs() {
        assert_eq!(slug("upper arm "), "upper_arm");
        assert_eq!(slug("H-Shaft"), "h_shaft");
        assert_eq!(slug("  "), "part");
    }
}
