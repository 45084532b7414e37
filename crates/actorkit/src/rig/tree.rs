//! Rig step 4, the tree: a maximum spanning forest of the links by strength, rooted at the
//! chest-like part (paper §2.2: the children grow outward from the root); parts that meet nothing
//! hang from the parent the file names, else the nearest part. Then step 5 names it.

use super::accessories::find_accessories;
use super::anatomy::JointKind;
use super::humanoid;
use super::links::{find_links, neighbours, root_of, strength, ContactCache, Link};
use super::nodes;
use super::parts::Geo;
use super::tuning::TUNING;
use super::{FoundBy, RigOptions};
use crate::error::{Error, Result};
use crate::model::Model;
use glam::Vec3;

/// What a piece cut from a whole-limb chunk is: its joint's kind and, for all pieces but the
/// first, where on the limb's axis its joint lies (the loop of a slanted cut is off the axis).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piece {
    pub kind: JointKind,
    pub at: Option<Vec3>,
    /// A middle joint's share of the way from the joint above to the joint below.
    pub share: Option<f32>,
}

pub(super) struct Tree {
    /// Body parts in parent-before-child order.
    pub order: Vec<usize>,
    pub parent: Vec<Option<usize>>,
    pub link_at: Vec<Option<(Vec3, FoundBy)>>,
    pub host: Vec<Option<usize>>,
    pub naming: nodes::Naming,
    pub warnings: Vec<String>,
}

/// Links, accessories, forest, root, hanging, names: steps 2–5 over the non-scenery parts.
pub(super) fn build_tree(
    model: &Model,
    geo: &[Geo],
    scenery: &[bool],
    height: f32,
    opts: &RigOptions,
    hints: &[Option<Piece>],
    cache: &mut ContactCache,
) -> Result<Tree> {
    let n = model.parts.len();
    let body: Vec<usize> = (0..n).filter(|&i| !scenery[i]).collect();
    let reach = TUNING.contact_reach * height;
    let found = find_links(model, geo, &body, height, cache);
    let host = find_accessories(geo, &body, &found.links, &found.loop_used, reach);
    let members: Vec<usize> = body.iter().copied().filter(|&i| host[i].is_none()).collect();
    let mut links = found.links;
    links.retain(|l| host[l.a].is_none() && host[l.b].is_none());
    let tree_links = spanning_forest(model, &links, reach);
    let root = pick_root(model, geo, scenery, &members, &tree_links, height, opts)?;
    let mut hung = hang(model, geo, &members, &host, &tree_links, root);
    mark_inferred(model, hints, &mut hung);
    let naming = name(model, geo, &hung, &host, hints, height);
    Ok(Tree { order: hung.order, parent: hung.parent, link_at: hung.link_at, host, naming, warnings: hung.warnings })
}

/// The strongest links that join the parts without a cycle (a maximum spanning forest), so a
/// finger brushing a thigh never beats the wrist that holds the hand. Where geometry is ambiguous
/// (a hand resting on a thigh), a link the file's own hierarchy also draws counts double.
fn spanning_forest(model: &Model, links: &[Link], reach: f32) -> Vec<Link> {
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
    let mut forest: Vec<usize> = (0..model.parts.len()).collect();
    let mut tree_links: Vec<Link> = Vec::new();
    for l in by_strength {
        let (ra, rb) = (root_of(&mut forest, l.a), root_of(&mut forest, l.b));
        if ra != rb {
            forest[ra] = rb;
            tree_links.push(l.clone());
        }
    }
    tree_links
}

/// Root: `--root` if given, else the chest-like part — most links among the parts near the
/// centre of mass, then the nearest; a plain chain (a robot arm) takes the file's own root.
fn pick_root(
    model: &Model,
    geo: &[Geo],
    scenery: &[bool],
    members: &[usize],
    tree_links: &[Link],
    height: f32,
    opts: &RigOptions,
) -> Result<usize> {
    if let Some(want) = &opts.root {
        return named_root(model, scenery, members, want);
    }
    let mass: Vec3 = {
        let w: f64 = members.iter().map(|&i| geo[i].area).sum();
        if w > 0.0 {
            (members.iter().map(|&i| geo[i].centre.as_dvec3() * geo[i].area).sum::<glam::DVec3>() / w).as_vec3()
        } else {
            crate::geom::mean(&members.iter().map(|&i| geo[i].centre).collect::<Vec<_>>())
        }
    };
    let degree = |i: usize| neighbours(i, tree_links).len();
    // Only parts near the centre of mass qualify, so a head crowded with small pieces does not.
    let near: Vec<usize> =
        members.iter().copied().filter(|&i| geo[i].centre.distance(mass) < TUNING.root_near_mass * height).collect();
    let pool = if near.is_empty() { members } else { &near };
    let best = pool
        .iter()
        .copied()
        .max_by(|&x, &y| {
            degree(x).cmp(&degree(y)).then(geo[y].centre.distance(mass).total_cmp(&geo[x].centre.distance(mass)))
        })
        .unwrap_or(0);
    let chain = members.iter().all(|&i| degree(i) <= 2);
    let hint_root = members.iter().copied().find(|&i| {
        let p = &model.parts[i];
        p.parent_hint.is_none()
            && members.iter().any(|&j| model.parts[j].parent_hint.as_deref() == Some(p.object.as_str()))
    });
    Ok(match hint_root {
        Some(h) if chain => h,
        _ => best,
    })
}

/// The part `--root` names (part name first, then object name), which must be a body part.
fn named_root(model: &Model, scenery: &[bool], members: &[usize], want: &str) -> Result<usize> {
    let n = model.parts.len();
    let w = want.trim().to_lowercase();
    let found = (0..n)
        .find(|&i| model.parts[i].name.trim().to_lowercase() == w)
        .or_else(|| (0..n).find(|&i| model.parts[i].object.trim().to_lowercase() == w));
    match found {
        Some(i) if members.contains(&i) => Ok(i),
        Some(i) => Err(Error::Input(format!(
            "--root \"{want}\": part \"{}\" is {}, not a body part",
            model.parts[i].name,
            if scenery[i] { "scenery" } else { "an accessory" }
        ))),
        None => {
            let names: Vec<&str> = members.iter().map(|&i| model.parts[i].name.as_str()).collect();
            Err(Error::Input(format!(
                "--root \"{want}\": no part of that name; the body parts are: {}",
                names.join(", ")
            )))
        }
    }
}

/// The tree hung from its root.
struct Hung {
    order: Vec<usize>,
    parent: Vec<Option<usize>>,
    link_at: Vec<Option<(Vec3, FoundBy)>>,
    warnings: Vec<String>,
}

/// Hangs the forest from the root (breadth first); parts that meet nothing hang from the file's
/// named parent, else the nearest part (with a warning); whatever hangs on such a part comes along.
fn hang(
    model: &Model,
    geo: &[Geo],
    members: &[usize],
    host: &[Option<usize>],
    tree_links: &[Link],
    root: usize,
) -> Hung {
    let n = model.parts.len();
    let mut h = Hung { order: Vec::new(), parent: vec![None; n], link_at: vec![None; n], warnings: Vec::new() };
    let mut in_tree = vec![false; n];
    grow(root, tree_links, &mut h, &mut in_tree);
    loop {
        let rest: Vec<usize> = members.iter().copied().filter(|&i| !in_tree[i]).collect();
        if rest.is_empty() {
            break;
        }
        let by_hint = rest.iter().find_map(|&i| {
            let hint = model.parts[i].parent_hint.as_deref()?;
            let p = (0..n).find(|&j| in_tree[j] && (model.parts[j].object == hint || model.parts[j].name == hint))?;
            let p = host[p].unwrap_or(p);
            Some((i, p, FoundBy::File))
        });
        let (i, p, how) = by_hint.unwrap_or_else(|| {
            let mut best = (f32::INFINITY, rest[0], root);
            for &i in &rest {
                for &j in &h.order {
                    let d = geo[i].bounds.distance(&geo[j].bounds);
                    if d < best.0 {
                        best = (d, i, j);
                    }
                }
            }
            h.warnings.push(format!(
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
        grow(i, tree_links, &mut h, &mut in_tree);
        h.parent[i] = Some(p);
        h.link_at[i] = Some((at, how));
    }
    h
}

/// Adds `start` and everything the links reach from it to the tree, breadth first.
fn grow(start: usize, tree_links: &[Link], h: &mut Hung, in_tree: &mut [bool]) {
    in_tree[start] = true;
    h.order.push(start);
    let mut k = h.order.len() - 1;
    while k < h.order.len() {
        let x = h.order[k];
        for l in tree_links {
            let y = if l.a == x {
                l.b
            } else if l.b == x {
                l.a
            } else {
                continue;
            };
            if !in_tree[y] {
                in_tree[y] = true;
                h.parent[y] = Some(x);
                h.link_at[y] = Some((l.at, l.found_by));
                h.order.push(y);
            }
        }
        k += 1;
    }
}

/// A piece cut from a whole-limb chunk hangs from the piece before it by an inferred joint, on
/// the limb's axis where it was cut.
fn mark_inferred(model: &Model, hints: &[Option<Piece>], hung: &mut Hung) {
    for i in 0..model.parts.len() {
        let (Some(p), Some(Some(Piece { at: Some(at), .. }))) = (hung.parent[i], hints.get(i)) else { continue };
        if model.parts[p].object == model.parts[i].object && hints.get(p).is_some_and(|h| h.is_some()) {
            hung.link_at[i] = Some((*at, FoundBy::Inferred));
        }
    }
    // A middle joint (knee, elbow) lies at its share of the line from the joint above to the
    // joint below, so a straight limb stays straight whatever the contact above found.
    let n = model.parts.len();
    for i in 0..n {
        let (Some((_, FoundBy::Inferred)), Some(Some(Piece { share: Some(share), .. }))) =
            (hung.link_at[i], hints.get(i))
        else {
            continue;
        };
        let Some(child) =
            (0..n).find(|&c| hung.parent[c] == Some(i) && matches!(hung.link_at[c], Some((_, FoundBy::Inferred))))
        else {
            continue;
        };
        let (Some(p), Some((below, _))) = (hung.parent[i], hung.link_at[child]) else { continue };
        let Some((above, _)) = hung.link_at[p] else { continue };
        hung.link_at[i] = Some((above + (below - above) * *share, FoundBy::Inferred));
    }
}

/// Step 5: names, kinds and sides of the hung tree (`humanoid::name`); `hints` are the kinds of
/// pieces cut from whole-limb chunks.
fn name(
    model: &Model,
    geo: &[Geo],
    hung: &Hung,
    host: &[Option<usize>],
    hints: &[Option<Piece>],
    height: f32,
) -> nodes::Naming {
    let n = model.parts.len();
    let index_of = |part: usize| hung.order.iter().position(|&x| x == part);
    let nodes: Vec<nodes::Node> = hung
        .order
        .iter()
        .map(|&i| {
            let joint = hung.link_at[i].map(|x| x.0).unwrap_or(geo[i].centre);
            let far = model.parts[i].positions.iter().map(|p| p.distance(joint)).fold(0.0f32, f32::max);
            let acc: Vec<Vec3> = (0..n).filter(|&a| host[a] == Some(i)).map(|a| geo[a].centre).collect();
            nodes::Node {
                parent: hung.parent[i].and_then(index_of),
                part_name: model.parts[i].name.clone(),
                joint,
                centre: geo[i].centre,
                low: geo[i].bounds.min.y,
                length: far,
                accessories: if acc.is_empty() { None } else { Some(crate::geom::mean(&acc)) },
                kind: hints.get(i).copied().flatten().map(|h| h.kind),
                flat: is_plate(&model.parts[i].positions),
            }
        })
        .collect();
    humanoid::name(&nodes, 0, height)
}

/// A plate: its two larger extents alike, its smallest well under them (a wing, a fin).
fn is_plate(points: &[Vec3]) -> bool {
    let [a, b, c] = crate::geom::extents(points);
    b >= TUNING.plate_breadth * a && c < TUNING.plate_thinness * b
}
