//! Rig: [`Model`] → [`Rig`] — the automatic skeleton of paper §2, extended to closed parts.
//!
//! 1. Per part: open boundary loops (edge-use counting), centre, bounds. Flat parts far larger than
//!    the body are scenery.
//! 2. Joints where loops of two parts coincide; parts still apart meet where their surfaces touch
//!    or interpenetrate (the centre of the contact region). Small parts sitting on or inside another
//!    are accessories and ride on it.
//! 3. Root = the chest-like part (most joints, nearest the centre of mass); the tree grows from it
//!    by the closest link first (paper §2.2: the child is the chunk whose boundary centre is nearest).
//! 4. Names, kinds and sides; the model is turned to face +Z; anatomical frames, rest angles, limits.

pub mod anatomy;
pub mod boundary;
pub mod contact;
pub mod humanoid;
pub mod report;

use crate::error::{Error, Result};
use crate::geom::{principal_axis, surface_centroid, Aabb};
use crate::model::Model;
use anatomy::{Angles, Frame, JointKind, Limits, Profile, Side};
use boundary::Loop;
use contact::{contact, Contact, Surface};
use glam::{Quat, Vec3};

#[derive(Debug, Clone, Default)]
pub struct RigOptions {
    /// Name of the part to use as root (matched against part and object names, case-insensitively).
    pub root: Option<String>,
    /// Rescale the model so that the actor is this tall (metres).
    pub height: Option<f32>,
    /// Limit profile; the human table of GB 10000-88 when absent.
    pub profile: Option<Profile>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    Body,
    Accessory,
    Scenery,
}

/// How a joint was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FoundBy {
    /// Coinciding open boundary loops of the two parts (the paper's method).
    Boundary,
    /// Where the surfaces touch, overlap or come closest.
    Contact,
    /// The file's own hierarchy (the parts do not meet).
    File,
    /// The root: its part's centre.
    Centre,
}

impl FoundBy {
    pub fn as_str(self) -> &'static str {
        match self {
            FoundBy::Boundary => "boundary",
            FoundBy::Contact => "contact",
            FoundBy::File => "file",
            FoundBy::Centre => "centre",
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    pub name: String,
    pub kind: JointKind,
    pub side: Side,
    pub parent: Option<usize>,
    /// The part this joint moves (its accessories ride along).
    pub part: usize,
    /// World position in the bind pose.
    pub position: Vec3,
    pub found_by: FoundBy,
    /// End point for a leaf: the far end of its part (top of the head, tip of a hand).
    pub end: Option<Vec3>,
    /// Axes in the parent's neutral frame.
    pub frame: Frame,
    pub limits: Limits,
    /// The bind pose's angles from neutral (radians; `limits.bend_zero` not added).
    pub rest: Angles,
    /// World rotation from the neutral pose to the bind pose of this joint's bone.
    pub rest_world: Quat,
}

/// Joints in parent-before-child order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Skeleton {
    pub joints: Vec<Joint>,
}

impl Skeleton {
    pub fn find(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct PartInfo {
    pub name: String,
    pub object: String,
    pub triangles: usize,
    pub open_loops: usize,
    pub role: Role,
    /// The joint that moves this part (for an accessory, its host's joint).
    pub joint: Option<usize>,
    pub centre: Vec3,
}

#[derive(Debug, Clone)]
pub struct Rig {
    /// The model as rigged: rescaled and turned to face +Z where that was asked or needed.
    pub model: Model,
    pub skeleton: Skeleton,
    pub parts: Vec<PartInfo>,
    pub height: f32,
    /// Which way the actor faces after rigging, and why.
    pub facing: String,
    pub humanoid: bool,
    pub warnings: Vec<String>,
    pub profile: String,
}

/// Per-part geometry that every later step reads.
struct Geo {
    bounds: Aabb,
    centre: Vec3,
    area: f64,
    loops: Vec<Loop>,
    non_manifold: usize,
}

fn analyse(model: &Model) -> Vec<Geo> {
    model
        .parts
        .iter()
        .map(|p| {
            let counts = boundary::count_edges(p.positions.len(), &p.triangles);
            let loops = boundary::loops(&p.positions, &counts.boundary);
            let (centre, area) = surface_centroid(&p.positions, &p.triangles);
            Geo {
                bounds: Aabb::of(p.positions.iter().copied()),
                centre,
                area,
                loops,
                non_manifold: counts.non_manifold,
            }
        })
        .collect()
}

/// A flat part much wider than everything else together (a floor) is scenery.
fn find_scenery(geo: &[Geo]) -> Vec<bool> {
    (0..geo.len())
        .map(|i| {
            let s = geo[i].bounds.size();
            let wide = s.x.max(s.z);
            let others =
                geo.iter().enumerate().filter(|(j, _)| *j != i).fold(Aabb::EMPTY, |b, (_, g)| b.union(&g.bounds));
            let o = others.size();
            geo.len() > 1 && s.y < 0.05 * wide && wide > 2.0 * o.max_element()
        })
        .collect()
}

fn body_bounds(geo: &[Geo], scenery: &[bool]) -> Aabb {
    geo.iter().zip(scenery).filter(|(_, s)| !**s).fold(Aabb::EMPTY, |b, (g, _)| b.union(&g.bounds))
}

/// One candidate link between two parts.
#[derive(Debug, Clone)]
struct Link {
    a: usize,
    b: usize,
    at: Vec3,
    /// Lower is tighter: loop-centre distance, or the contact gap.
    cost: f32,
    found_by: FoundBy,
    contact: Option<Contact>,
    /// How near the ends of both parts the link lies (1 = at an end of each, 0 = mid-side of one):
    /// joints sit at the ends of chunks, a hand resting on a thigh touches its side.
    ends: f32,
}

/// Rigs a model. Fails only on input it cannot use (no body, an unknown `--root` name, a bad
/// height); everything else it notices becomes a warning in the rig.
pub fn rig(model: &Model, opts: &RigOptions) -> Result<Rig> {
    rig_owned(model.clone(), opts)
}

/// [`rig`] for a model the caller hands over (no copy: the rig keeps it).
pub fn rig_owned(mut model: Model, opts: &RigOptions) -> Result<Rig> {
    let profile = opts.profile.clone().unwrap_or_else(Profile::human);
    if model.parts.is_empty() {
        return Err(Error::Input("the model has no parts".into()));
    }
    let mut geo = analyse(&model);
    let scenery = find_scenery(&geo);
    if scenery.iter().all(|s| *s) {
        return Err(Error::Input("the model holds only scenery".into()));
    }
    let mut height = body_bounds(&geo, &scenery).size().y;
    if let Some(target) = opts.height {
        if !(target.is_finite() && target > 0.0) {
            return Err(Error::Input(format!("height must be a positive number of metres, not {target}")));
        }
        if height <= 0.0 {
            return Err(Error::Input("the model is flat, so it cannot be scaled to a height".into()));
        }
        model.scale(target / height);
        geo = analyse(&model);
        height = target;
    }
    if height <= 0.0 {
        height = body_bounds(&geo, &scenery).size().max_element();
    }
    if height <= 0.0 {
        return Err(Error::Input("the model has no extent".into()));
    }
    let mut tree = build_tree(&model, &geo, &scenery, height, opts)?;
    let mut facing = "+Z (as in the file; no facing cue)".to_string();
    if let Some((f, cue)) = tree.naming.facing.clone() {
        let quarters = if f == Vec3::Z {
            0
        } else if f == -Vec3::Z {
            2
        } else if f == Vec3::X {
            3
        } else {
            1
        };
        let was = axis_name(f);
        if quarters != 0 {
            model.turn_y(quarters);
            geo = analyse(&model);
            tree = build_tree(&model, &geo, &scenery, height, opts)?;
            facing = format!("+Z (from the {cue}; the file faced {was}, turned to +Z)");
        } else {
            facing = format!("+Z (from the {cue})");
        }
    }
    finish(model, geo, scenery, tree, height, profile, facing)
}

fn axis_name(f: Vec3) -> &'static str {
    match (f.x, f.z) {
        (x, _) if x > 0.5 => "+X",
        (x, _) if x < -0.5 => "-X",
        (_, z) if z < -0.5 => "-Z",
        _ => "+Z",
    }
}

struct Tree {
    /// Body parts in parent-before-child order.
    order: Vec<usize>,
    parent: Vec<Option<usize>>,
    link_at: Vec<Option<(Vec3, FoundBy)>>,
    host: Vec<Option<usize>>,
    root: usize,
    naming: humanoid::Naming,
    warnings: Vec<String>,
}

fn build_tree(model: &Model, geo: &[Geo], scenery: &[bool], height: f32, opts: &RigOptions) -> Result<Tree> {
    let n = model.parts.len();
    let body: Vec<usize> = (0..n).filter(|&i| !scenery[i]).collect();
    let mut warnings = Vec::new();
    let mut links: Vec<Link> = Vec::new();

    // Coinciding loops (paper §2.1), greedily from the closest pair.
    let mut cands = Vec::new();
    for (ai, &a) in body.iter().enumerate() {
        for &b in &body[ai + 1..] {
            for (la, x) in geo[a].loops.iter().enumerate() {
                for (lb, y) in geo[b].loops.iter().enumerate() {
                    let d = x.centre.distance(y.centre);
                    let r = x.radius.max(y.radius);
                    let ratio = x.radius.min(y.radius) / r.max(1e-12);
                    if d <= 0.25 * r + 1e-4 * height && ratio > 0.5 {
                        cands.push((d, a, la, b, lb));
                    }
                }
            }
        }
    }
    cands.sort_by(|p, q| p.0.total_cmp(&q.0));
    let mut loop_used = std::collections::HashSet::new();
    let mut comp: Vec<usize> = (0..n).collect();
    fn root_of(c: &mut [usize], mut x: usize) -> usize {
        while c[x] != x {
            c[x] = c[c[x]];
            x = c[x];
        }
        x
    }
    for (d, a, la, b, lb) in cands {
        if loop_used.contains(&(a, la)) || loop_used.contains(&(b, lb)) {
            continue;
        }
        loop_used.insert((a, la));
        loop_used.insert((b, lb));
        let at = (geo[a].loops[la].centre + geo[b].loops[lb].centre) * 0.5;
        links.push(Link { a, b, at, cost: d, found_by: FoundBy::Boundary, contact: None, ends: 1.0 });
        let (ra, rb) = (root_of(&mut comp, a), root_of(&mut comp, b));
        comp[ra] = rb;
    }

    // Contacts between parts that the loops left apart.
    let reach = 0.04 * height;
    let spacing = height / 150.0;
    let mut surfaces: Vec<Option<Surface>> = (0..n).map(|_| None).collect();
    let mut axes: Vec<Option<(Vec3, f32, f32, bool)>> = vec![None; n];
    for (ai, &a) in body.iter().enumerate() {
        for &b in &body[ai + 1..] {
            if root_of(&mut comp, a) == root_of(&mut comp, b) || geo[a].bounds.distance(&geo[b].bounds) > reach {
                continue;
            }
            for i in [a, b] {
                if surfaces[i].is_none() {
                    let p = &model.parts[i];
                    surfaces[i] = Some(Surface::new(&p.positions, &p.triangles, spacing, 6000));
                }
            }
            let (Some(sa), Some(sb)) = (&surfaces[a], &surfaces[b]) else {
                continue;
            };
            if let Some(c) = contact(sa, sb, reach, 0.01 * height) {
                for i in [a, b] {
                    if axes[i].is_none() {
                        axes[i] = Some(long_axis(&model.parts[i].positions));
                    }
                }
                let end = |i: usize| axes[i].map(|ax| endness(ax, c.centre)).unwrap_or(1.0);
                let ends = end(a).min(end(b));
                links.push(Link {
                    a,
                    b,
                    at: c.centre,
                    cost: c.gap,
                    found_by: FoundBy::Contact,
                    contact: Some(c),
                    ends,
                });
            }
        }
    }

    // Accessories: parts that sit on or inside a larger part rather than hang from it.
    let mut host = find_accessories(model, geo, &body, &links, &loop_used, reach);
    // An accessory on an accessory rides on the final host.
    for i in 0..n {
        let mut h = host[i];
        let mut steps = 0;
        while let Some(x) = h {
            if host[x].is_none() || steps > n {
                break;
            }
            h = host[x];
            steps += 1;
        }
        host[i] = h;
    }
    let members: Vec<usize> = body.iter().copied().filter(|&i| host[i].is_none()).collect();
    links.retain(|l| host[l.a].is_none() && host[l.b].is_none());

    // The strongest links that join the parts without a cycle (a maximum spanning forest), so a
    // finger brushing a thigh never beats the wrist that holds the hand.
    // Where geometry is ambiguous (a hand resting on a thigh), a link the file's own hierarchy
    // also draws counts double.
    let in_hint = |l: &Link| {
        let named = |c: usize, p: usize| {
            model.parts[c]
                .parent_hint
                .as_deref()
                .is_some_and(|h| h == model.parts[p].object || h == model.parts[p].name)
        };
        named(l.a, l.b) || named(l.b, l.a)
    };
    let weight = |l: &Link| strength(l, reach) * if in_hint(l) { 2.0 } else { 1.0 };
    let mut by_strength: Vec<&Link> = links.iter().collect();
    by_strength.sort_by(|x, y| weight(y).total_cmp(&weight(x)).then(x.cost.total_cmp(&y.cost)));
    let mut forest: Vec<usize> = (0..n).collect();
    let mut tree_links: Vec<Link> = Vec::new();
    for l in by_strength {
        let (ra, rb) = (root_of(&mut forest, l.a), root_of(&mut forest, l.b));
        if ra != rb {
            forest[ra] = rb;
            tree_links.push(l.clone());
        }
    }

    // Root: the chest-like part — most joints, then nearest the centre of mass.
    let mass: Vec3 = {
        let w: f64 = members.iter().map(|&i| geo[i].area).sum();
        if w > 0.0 {
            (members.iter().map(|&i| geo[i].centre.as_dvec3() * geo[i].area).sum::<glam::DVec3>() / w).as_vec3()
        } else {
            crate::geom::mean(&members.iter().map(|&i| geo[i].centre).collect::<Vec<_>>())
        }
    };
    let degree = |i: usize| neighbours(i, &tree_links).len();
    let root = match &opts.root {
        Some(want) => {
            let w = want.trim().to_lowercase();
            let found = (0..n)
                .find(|&i| model.parts[i].name.trim().to_lowercase() == w)
                .or_else(|| (0..n).find(|&i| model.parts[i].object.trim().to_lowercase() == w));
            match found {
                Some(i) if members.contains(&i) => i,
                Some(i) => {
                    return Err(Error::Input(format!(
                        "--root \"{want}\": part \"{}\" is {}, not a body part",
                        model.parts[i].name,
                        if scenery[i] { "scenery" } else { "an accessory" }
                    )))
                }
                None => {
                    let names: Vec<&str> = members.iter().map(|&i| model.parts[i].name.as_str()).collect();
                    return Err(Error::Input(format!(
                        "--root \"{want}\": no part of that name; the body parts are: {}",
                        names.join(", ")
                    )));
                }
            }
        }
        None => {
            // Only parts near the centre of mass qualify, so a head crowded with small pieces does not.
            let near: Vec<usize> =
                members.iter().copied().filter(|&i| geo[i].centre.distance(mass) < 0.25 * height).collect();
            let pool = if near.is_empty() { &members } else { &near };
            let best = pool
                .iter()
                .copied()
                .max_by(|&x, &y| {
                    degree(x)
                        .cmp(&degree(y))
                        .then(geo[y].centre.distance(mass).total_cmp(&geo[x].centre.distance(mass)))
                })
                .unwrap_or(0);
            // A plain chain (a robot arm) has no chest: the file's own root is the better guess.
            let chain = members.iter().all(|&i| degree(i) <= 2);
            let hint_root = members.iter().copied().find(|&i| {
                let p = &model.parts[i];
                p.parent_hint.is_none()
                    && members.iter().any(|&j| model.parts[j].parent_hint.as_deref() == Some(p.object.as_str()))
            });
            match hint_root {
                Some(h) if chain => h,
                _ => best,
            }
        }
    };

    // Hang the tree from the root (paper §2.2: children outward from the root).
    let mut parent: Vec<Option<usize>> = vec![None; n];
    let mut link_at: Vec<Option<(Vec3, FoundBy)>> = vec![None; n];
    let mut in_tree = vec![false; n];
    let mut order = Vec::new();
    let grow = |start: usize,
                order: &mut Vec<usize>,
                in_tree: &mut Vec<bool>,
                parent: &mut Vec<Option<usize>>,
                link_at: &mut Vec<Option<(Vec3, FoundBy)>>| {
        in_tree[start] = true;
        order.push(start);
        let mut k = order.len() - 1;
        while k < order.len() {
            let x = order[k];
            for l in &tree_links {
                let y = if l.a == x {
                    l.b
                } else if l.b == x {
                    l.a
                } else {
                    continue;
                };
                if !in_tree[y] {
                    in_tree[y] = true;
                    parent[y] = Some(x);
                    link_at[y] = Some((l.at, l.found_by));
                    order.push(y);
                }
            }
            k += 1;
        }
    };
    grow(root, &mut order, &mut in_tree, &mut parent, &mut link_at);
    // Parts that meet nothing: the file's hierarchy if it names a parent, else the nearest part;
    // whatever hangs on such a part comes along.
    loop {
        let rest: Vec<usize> = members.iter().copied().filter(|&i| !in_tree[i]).collect();
        if rest.is_empty() {
            break;
        }
        let by_hint = rest.iter().find_map(|&i| {
            let h = model.parts[i].parent_hint.as_deref()?;
            let p = (0..n).find(|&j| in_tree[j] && (model.parts[j].object == h || model.parts[j].name == h))?;
            let p = host[p].unwrap_or(p);
            Some((i, p, FoundBy::File))
        });
        let (i, p, how) = by_hint.unwrap_or_else(|| {
            let mut best = (f32::INFINITY, rest[0], root);
            for &i in &rest {
                for &j in &order {
                    let d = geo[i].bounds.distance(&geo[j].bounds);
                    if d < best.0 {
                        best = (d, i, j);
                    }
                }
            }
            warnings.push(format!(
                "part \"{}\" does not touch the body (gap {:.3}); attached to the nearest part, \"{}\"",
                model.parts[best.1].name, best.0, model.parts[best.2].name
            ));
            (best.1, best.2, FoundBy::Contact)
        });
        let target = geo[p].centre;
        let at = model.parts[i]
            .positions
            .iter()
            .copied()
            .min_by(|a, b| a.distance(target).total_cmp(&b.distance(target)))
            .unwrap_or(geo[i].centre);
        grow(i, &mut order, &mut in_tree, &mut parent, &mut link_at);
        parent[i] = Some(p);
        link_at[i] = Some((at, how));
    }

    // Name the tree.
    let index_of = |part: usize| order.iter().position(|&x| x == part);
    let nodes: Vec<humanoid::Node> = order
        .iter()
        .map(|&i| {
            let joint = link_at[i].map(|x| x.0).unwrap_or(geo[i].centre);
            let far = model.parts[i].positions.iter().map(|p| p.distance(joint)).fold(0.0f32, f32::max);
            let acc: Vec<Vec3> = (0..n).filter(|&a| host[a] == Some(i)).map(|a| geo[a].centre).collect();
            humanoid::Node {
                parent: parent[i].and_then(index_of),
                part_name: model.parts[i].name.clone(),
                joint,
                centre: geo[i].centre,
                low: geo[i].bounds.min.y,
                length: far,
                accessories: if acc.is_empty() { None } else { Some(crate::geom::mean(&acc)) },
            }
        })
        .collect();
    let naming = humanoid::name(&nodes, 0, height);
    Ok(Tree { order, parent, link_at, host, root, naming, warnings })
}

fn finish(
    model: Model,
    geo: Vec<Geo>,
    scenery: Vec<bool>,
    tree: Tree,
    height: f32,
    profile: Profile,
    facing: String,
) -> Result<Rig> {
    let n = model.parts.len();
    let mut warnings = tree.warnings.clone();
    let order = &tree.order;
    let joint_of_part = |p: usize| order.iter().position(|&x| x == p);
    let naming = &tree.naming;

    // Joint positions and leaf end points.
    let positions: Vec<Vec3> = order.iter().map(|&p| tree.link_at[p].map(|x| x.0).unwrap_or(geo[p].centre)).collect();
    let parents: Vec<Option<usize>> = order.iter().map(|&p| tree.parent[p].and_then(joint_of_part)).collect();
    let kids = |j: usize| (0..order.len()).filter(|&k| parents[k] == Some(j)).collect::<Vec<_>>();
    // Each bone's end point (leaves) and bind direction.
    let mut ends: Vec<Option<Vec3>> = Vec::with_capacity(order.len());
    let mut dirs: Vec<Vec3> = Vec::with_capacity(order.len());
    for (j, &p) in order.iter().enumerate() {
        let ch = kids(j);
        let pos = positions[j];
        // A leaf's bone runs from its joint through its part's centre to the far end of the part
        // along that line (the top of the head, the tip of a hand).
        let end = if ch.is_empty() && j != 0 {
            let d = (geo[p].centre - pos).try_normalize().unwrap_or(Vec3::Y);
            let reach = model.parts[p].positions.iter().map(|v| (*v - pos).dot(d)).fold(0.0f32, f32::max);
            Some(pos + d * reach)
        } else {
            None
        };
        let distal = if !ch.is_empty() {
            crate::geom::mean(&ch.iter().map(|&k| positions[k]).collect::<Vec<_>>())
        } else {
            end.unwrap_or(geo[p].centre)
        };
        let mut dir = (distal - pos).try_normalize().unwrap_or(Vec3::Y);
        if naming.kinds[j] == JointKind::Ankle {
            // A foot's bone is the line of its sole (its lowest quarter), not ankle to toe tip, so
            // a foot flat on the ground is neutral (90°).
            let pts = &model.parts[p].positions;
            let b = &geo[p].bounds;
            let sole: Vec<Vec3> = pts.iter().copied().filter(|v| v.y <= b.min.y + 0.25 * b.size().y).collect();
            let a = principal_axis(if sole.len() >= 2 { &sole } else { pts });
            dir = if a.dot(dir) < 0.0 { -a } else { a };
        }
        ends.push(end);
        dirs.push(dir);
    }

    let mut joints: Vec<Joint> = Vec::with_capacity(order.len());
    let mut world: Vec<Quat> = Vec::with_capacity(order.len());
    for (j, &p) in order.iter().enumerate() {
        let kind = naming.kinds[j];
        let side = naming.sides[j];
        let limits = profile.limits(kind);
        let up = parents[j].map(|q| world[q]).unwrap_or(Quat::IDENTITY);
        let local = up.inverse() * dirs[j];
        let (frame, mut rest) = if j == 0 {
            (Frame::neutral(JointKind::Root, Side::Center, Vec3::Y), Angles::default())
        } else if matches!(kind, JointKind::Generic | JointKind::Root) {
            (Frame::neutral(kind, side, local), Angles::default())
        } else {
            let f = Frame::neutral(kind, side, local);
            let r = f.angles_to(f.bone(kind, side), local);
            (f, r)
        };
        // A hinge (elbow, knee) bends in one plane only, so the bone above it must be rolled to
        // put a bent hinge in that plane: the roll is the bind pose's, not the hinge's.
        // Generic pieces between them (a sleeve, a collar) are looked through.
        if matches!(kind, JointKind::Shoulder | JointKind::Hip) {
            let mut k = j;
            while let [c] = kids(k)[..] {
                k = c;
                if naming.kinds[k] != JointKind::Generic {
                    break;
                }
            }
            if matches!(naming.kinds[k], JointKind::Elbow | JointKind::Knee) {
                let v = (up * frame.rotation(rest)).inverse() * dirs[k];
                let hinge = Frame::neutral(naming.kinds[k], naming.sides[k], v);
                let n = hinge.bone(naming.kinds[k], naming.sides[k]);
                if let Some(r) = hinge_roll(frame.roll, hinge.bend.cross(n), v) {
                    rest.roll = r;
                }
            }
        }
        let w = up * frame.rotation(rest);
        world.push(w);
        let name = naming.names[j].clone();
        for (axis, range, value, zero) in [
            ("bend", limits.bend, rest.bend.to_degrees() + limits.bend_zero, limits.bend_zero),
            ("askew", limits.askew, rest.askew.to_degrees(), 0.0),
            ("roll", limits.roll, rest.roll.to_degrees(), 0.0),
        ] {
            let outside = match range {
                Some([lo, hi]) => value < lo - 0.5 || value > hi + 0.5,
                None => (value - zero).abs() > 0.5,
            };
            if outside && j != 0 {
                warnings.push(format!(
                    "joint \"{name}\": the model's rest pose has {axis} {value:.1}°, outside its limits"
                ));
            }
        }
        joints.push(Joint {
            name,
            kind,
            side,
            parent: parents[j],
            part: p,
            position: positions[j],
            found_by: if j == 0 { FoundBy::Centre } else { tree.link_at[p].map(|x| x.1).unwrap_or(FoundBy::Contact) },
            end: ends[j],
            frame,
            limits,
            rest,
            rest_world: w,
        });
    }

    let parts: Vec<PartInfo> = (0..n)
        .map(|i| {
            let role = if scenery[i] {
                Role::Scenery
            } else if tree.host[i].is_some() {
                Role::Accessory
            } else {
                Role::Body
            };
            let joint = match role {
                Role::Scenery => None,
                Role::Accessory => tree.host[i].and_then(joint_of_part),
                Role::Body => joint_of_part(i),
            };
            PartInfo {
                name: model.parts[i].name.clone(),
                object: model.parts[i].object.clone(),
                triangles: model.parts[i].triangles.len(),
                open_loops: geo[i].loops.len(),
                role,
                joint,
                centre: geo[i].centre,
            }
        })
        .collect();

    if parts.iter().filter(|p| p.role == Role::Body).count() == 1 {
        warnings.insert(0, "the model is a single part: the method needs a model made of separate chunks, so the skeleton is the root alone".into());
    }
    for (i, g) in geo.iter().enumerate() {
        if g.non_manifold > 0 {
            warnings.push(format!(
                "part \"{}\" has {} non-manifold edges (used by three or more faces)",
                model.parts[i].name, g.non_manifold
            ));
        }
    }
    // Compare with the file's own hierarchy, object by object: a split object's pieces (and the
    // objects one bone moves) hang from one another, so the comparison starts at the first joint
    // above that the file moves by another node.
    // Two parts agree when they are the same object or the file moves them by the same node.
    let same_node = |a: usize, b: usize| {
        let (pa, pb) = (&model.parts[a], &model.parts[b]);
        pa.object == pb.object || matches!((&pa.anchor_hint, &pb.anchor_hint), (Some(x), Some(y)) if x.0 == y.0)
    };
    let mut compared = std::collections::HashSet::new();
    for jt in joints.iter().skip(1) {
        let part = &model.parts[jt.part];
        let Some(h) = part.parent_hint.as_deref() else { continue };
        let Some(hp) = (0..n).find(|&i| model.parts[i].object == h || model.parts[i].name == h) else { continue };
        if !compared.insert(part.object.clone()) {
            continue;
        }
        let mut up = jt.parent;
        while let Some(q) = up {
            if !same_node(joints[q].part, jt.part) {
                break;
            }
            up = joints[q].parent;
        }
        let Some(q) = up else { continue };
        let ours = joints[q].part;
        let host = parts[hp].joint.map(|k| joints[k].part);
        if !same_node(ours, hp) && host.is_none_or(|hj| !same_node(ours, hj)) {
            warnings.push(format!(
                "the file puts \"{}\" under \"{}\"; the geometry puts it under \"{}\"",
                part.object, h, model.parts[ours].object
            ));
        }
    }
    let _ = tree.root;
    Ok(Rig {
        model,
        skeleton: Skeleton { joints },
        parts,
        height,
        facing,
        humanoid: naming.humanoid,
        warnings,
        profile: profile.name,
    })
}

/// How firmly a link holds two parts together: coinciding loops most; a contact by the share of
/// the surfaces in it, weakened by any gap (0 at the edge of reach).
fn strength(l: &Link, reach: f32) -> f32 {
    match &l.contact {
        None => 10.0,
        // The smaller share of surface in contact (a fingertip pressed into a shin is most of the
        // fingertip but almost none of the shin), plus how deep one part sits in the other (a
        // socket half sunk into the chest is one body with it), weakened by any gap and by lying
        // mid-side rather than at the ends of the parts.
        Some(c) => {
            let hold = c.share[0].min(c.share[1]) + c.inside[0].max(c.inside[1]);
            hold * (1.0 - c.gap / reach.max(1e-12)).max(0.0) * (0.1 + 0.9 * l.ends) + 1e-6
        }
    }
}

/// A part's principal axis, the range of its vertices along it, and whether it is elongated (its
/// length along the axis at least 1.5 times its width across).
fn long_axis(points: &[Vec3]) -> (Vec3, f32, f32, bool) {
    let a = principal_axis(points);
    let c = crate::geom::mean(points);
    let (mut lo, mut hi, mut across) = (f32::INFINITY, f32::NEG_INFINITY, 0.0f32);
    for p in points {
        let t = p.dot(a);
        lo = lo.min(t);
        hi = hi.max(t);
        let d = *p - c;
        across = across.max((d - a * d.dot(a)).length());
    }
    (a, lo, hi, hi - lo >= 1.5 * 2.0 * across)
}

/// 1 when `p` lies at either end of the part along its axis, 0 at its middle; 1 for a part that
/// is not elongated (a ball has no ends to prefer).
fn endness((a, lo, hi, elongated): (Vec3, f32, f32, bool), p: Vec3) -> f32 {
    if !elongated || hi - lo <= 0.0 {
        return 1.0;
    }
    let t = ((p.dot(a) - lo) / (hi - lo)).clamp(0.0, 1.0);
    (2.0 * t - 1.0).abs()
}

fn link_between(a: usize, b: usize, links: &[Link]) -> Option<&Link> {
    links
        .iter()
        .filter(|l| (l.a == a && l.b == b) || (l.a == b && l.b == a))
        .max_by(|x, y| x.cost.total_cmp(&y.cost).reverse())
}

fn neighbours(i: usize, links: &[Link]) -> Vec<usize> {
    let mut nb: Vec<usize> = links
        .iter()
        .filter_map(|l| {
            if l.a == i {
                Some(l.b)
            } else if l.b == i {
                Some(l.a)
            } else {
                None
            }
        })
        .collect();
    nb.sort();
    nb.dedup();
    nb
}

/// Decides which parts are accessories and the part each rides on. Smallest parts first, so an
/// accessory's own accessories are settled before it. A part is an accessory of a larger part it
/// touches when removing it leaves its other neighbours connected to that host, and either
///  - most of it lies inside the host (eyes in a head), or on it (glasses: half its surface within
///    the contact tolerance), or
///  - it is a thin leaf whose contact spans most of its size (a crest of hair along the scalp), or
///  - it is a small leaf pushed into its host (fangs in a head).
/// The last two never apply to parts on the body's core (the chunk with most links): what is
/// attached to the chest is a limb unless it lies on or in it (the legs of an insect stay legs).
fn find_accessories(
    model: &Model,
    geo: &[Geo],
    body: &[usize],
    links: &[Link],
    loop_used: &std::collections::HashSet<(usize, usize)>,
    reach: f32,
) -> Vec<Option<usize>> {
    let n = model.parts.len();
    // A hairline gap (2 % of the smaller part's size) still counts as touching.
    let touch = |l: &Link| {
        l.contact.as_ref().is_none_or(|c| c.gap <= 0.02 * geo[l.a].bounds.diagonal().min(geo[l.b].bounds.diagonal()))
    };
    let core = body.iter().copied().max_by(|&a, &b| {
        neighbours(a, links).len().cmp(&neighbours(b, links).len()).then(geo[a].area.total_cmp(&geo[b].area))
    });
    let mut host: Vec<Option<usize>> = vec![None; n];
    let mut order: Vec<usize> = body
        .iter()
        .copied()
        .filter(|&i| !geo[i].loops.iter().enumerate().any(|(k, _)| loop_used.contains(&(i, k))))
        .collect();
    order.sort_by(|&a, &b| geo[a].area.total_cmp(&geo[b].area));
    for i in order {
        let live: Vec<&Link> = links.iter().filter(|l| host[l.a].is_none() && host[l.b].is_none()).collect();
        let live_owned: Vec<Link> = live.iter().map(|l| (*l).clone()).collect();
        let nbrs = neighbours(i, &live_owned);
        // Touching neighbours: a boundary link or a contact with at most a hairline gap.
        let touching: Vec<usize> = live_owned
            .iter()
            .filter(|l| (l.a == i || l.b == i) && touch(l))
            .map(|l| if l.a == i { l.b } else { l.a })
            .collect();
        let mut best: Option<(f32, usize)> = None;
        for l in &live {
            let Some(c) = &l.contact else { continue };
            let (h, k) = if l.a == i {
                (l.b, 0)
            } else if l.b == i {
                (l.a, 1)
            } else {
                continue;
            };
            if geo[i].area >= geo[h].area {
                continue;
            }
            let leaf = touching.iter().all(|&t| t == h);
            let diag = geo[i].bounds.diagonal();
            let contained = c.inside[k] >= 0.8;
            let covered = c.share[k] >= 0.5;
            let size = geo[i].bounds.size();
            let thin = size.min_element() < 0.25 * size.max_element();
            let sits = leaf
                && thin
                && touch(l)
                && c.extent[k] >= 0.6 * diag
                && geo[i].area < 0.7 * geo[h].area
                && Some(h) != core;
            let detail = leaf
                && touch(l)
                && c.inside[k] > 0.0
                && geo[i].area < 0.35 * geo[h].area
                && diag < 0.75 * geo[h].bounds.diagonal()
                && Some(h) != core;
            // Removing the part must not cut anything loose: every other neighbour must hold to the
            // host at least as firmly as to this part (an arm holds to its shoulder ball, not the chest).
            let anchors_other = nbrs.iter().any(|&o| {
                o != h && {
                    let via_me =
                        link_between(i, o, &live_owned).filter(|l| touch(l)).map(|l| strength(l, reach)).unwrap_or(0.0);
                    let via_host = link_between(h, o, &live_owned).map(|l| strength(l, reach)).unwrap_or(0.0);
                    via_me > via_host
                }
            });
            if !(contained || covered || sits || detail) || anchors_other || !still_connected(i, h, &nbrs, &live_owned)
            {
                continue;
            }
            if best.is_none_or(|b| c.share[k] > b.0) {
                best = Some((c.share[k], h));
            }
        }
        host[i] = best.map(|b| b.1);
    }
    host
}

/// Whether every part in `nbrs` still reaches `host` through the links when part `gone` is removed.
fn still_connected(gone: usize, host: usize, nbrs: &[usize], links: &[Link]) -> bool {
    let mut seen = vec![host];
    let mut k = 0;
    while k < seen.len() {
        let x = seen[k];
        for y in neighbours(x, links) {
            if y != gone && !seen.contains(&y) {
                seen.push(y);
            }
        }
        k += 1;
    }
    nbrs.iter().all(|v| seen.contains(v))
}

/// The roll about `axis` that brings a bent child bone `v` into its hinge's plane of flexion
/// (towards `flex`, the way positive bend moves it). None when the child is almost straight
/// (under 15°), where the plane is not defined by the pose.
fn hinge_roll(axis: Vec3, flex: Vec3, v: Vec3) -> Option<f32> {
    let v = v.try_normalize()?;
    let p = v - axis * v.dot(axis);
    if p.length() < 15f32.to_radians().sin() {
        return None;
    }
    let t = (flex - axis * flex.dot(axis)).try_normalize()?;
    Some(t.cross(p).dot(axis).atan2(t.dot(p)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use anatomy::{Frame, JointKind, Side};

    #[test]
    fn a_t_pose_arm_with_a_hanging_forearm_is_rolled_into_the_elbows_plane() {
        // Left upper arm along +X (askew 90°), forearm hanging down.
        let shoulder = Frame::neutral(JointKind::Shoulder, Side::Left, Vec3::X);
        let mut rest = shoulder.angles_to(shoulder.bone(JointKind::Shoulder, Side::Left), Vec3::X);
        let v = shoulder.rotation(rest).inverse() * Vec3::NEG_Y;
        let elbow = Frame::neutral(JointKind::Elbow, Side::Left, v);
        let n = elbow.bone(JointKind::Elbow, Side::Left);
        rest.roll = hinge_roll(shoulder.roll, elbow.bend.cross(n), v).expect("bent 90°");
        // Forearm down from a T-pose is 90° of internal rotation (positive roll).
        assert!((rest.roll.to_degrees() - 90.0).abs() < 1e-3, "{}", rest.roll.to_degrees());
        let local = shoulder.rotation(rest).inverse() * Vec3::NEG_Y;
        let a = elbow.angles_to(n, local);
        assert!((a.bend.to_degrees() - 90.0).abs() < 1e-3 && a.askew.abs() < 1e-4, "{a:?}");
        // A straight arm says nothing about roll.
        assert!(hinge_roll(shoulder.roll, elbow.bend.cross(n), n).is_none());
    }

    #[test]
    fn endness_is_one_at_the_ends_and_zero_mid_way() {
        let pts = [Vec3::ZERO, Vec3::new(0.0, 1.0, 0.0), Vec3::new(0.1, 0.0, 0.0), Vec3::new(0.1, 1.0, 0.0)];
        let ax = long_axis(&pts);
        assert!(ax.3, "a 1 × 0.1 part is elongated");
        assert!((endness(ax, Vec3::new(0.05, 0.0, 0.0)) - 1.0).abs() < 1e-5);
        assert!(endness(ax, Vec3::new(0.05, 0.5, 0.0)) < 1e-5);
        let ball = long_axis(&[Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z]);
        assert!(!ball.3);
        assert_eq!(endness(ball, Vec3::splat(0.3)), 1.0);
    }
}
