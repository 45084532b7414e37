//! Rig step 2, links: where two parts meet. Loops of two parts whose centres coincide are the
//! paper's joints (§2.1); groups the loops leave apart meet where their surfaces touch or
//! interpenetrate (`contact`). Each link gets a strength for the spanning forest of step 4.

use super::contact::{contact, Contact, Surface};
use super::parts::Geo;
use super::tuning::TUNING;
use super::FoundBy;
use crate::geom::principal_axis;
use crate::model::Model;
use glam::Vec3;
use std::collections::{HashMap, HashSet};

/// Contacts already measured, by part pair (smaller index first): a rig that turns the model a
/// quarter turn or cuts a few chunks measures again only what changed.
#[derive(Debug, Default)]
pub(super) struct ContactCache {
    pairs: HashMap<(usize, usize), Option<Contact>>,
}

impl ContactCache {
    /// Forgets every contact of `part` (its geometry changed).
    pub fn forget(&mut self, part: usize) {
        self.pairs.retain(|k, _| k.0 != part && k.1 != part);
    }
    /// Turns the contacts with the model (`Model::turn_y`): quarter turns are exact, so a turned
    /// contact is the one the turned parts would give.
    pub fn turn(&mut self, quarters: i32) {
        for c in self.pairs.values_mut().flatten() {
            c.centre = crate::model::turned_y(c.centre, quarters);
        }
    }
}

/// One candidate link between two parts.
#[derive(Debug, Clone)]
pub(super) struct Link {
    pub a: usize,
    pub b: usize,
    pub at: Vec3,
    /// Lower is tighter: loop-centre distance, or the contact gap.
    pub cost: f32,
    pub found_by: FoundBy,
    pub contact: Option<Contact>,
    /// How near the ends of both parts the link lies (1 = at an end of each, 0 = mid-side of one):
    /// joints sit at the ends of chunks, a hand resting on a thigh touches its side.
    pub ends: f32,
}

/// The links of step 2 and the loops they used (part, loop index).
pub(super) struct Links {
    pub links: Vec<Link>,
    pub loop_used: HashSet<(usize, usize)>,
}

/// Union-find root with path halving (`c[x] == x` at a root).
pub(super) fn root_of(c: &mut [usize], mut x: usize) -> usize {
    while c[x] != x {
        c[x] = c[c[x]];
        x = c[x];
    }
    x
}

/// All links among the `body` parts: coinciding loops first, then contacts between the groups
/// they leave apart. `height` sets the reach and the sampling.
pub(super) fn find_links(model: &Model, geo: &[Geo], body: &[usize], height: f32, cache: &mut ContactCache) -> Links {
    let mut comp: Vec<usize> = (0..model.parts.len()).collect();
    let (mut links, loop_used) = loop_links(geo, body, height, &mut comp);
    links.extend(contact_links(model, geo, body, height, &mut comp, cache));
    Links { links, loop_used }
}

/// Coinciding loops (paper §2.1), greedily from the closest pair; each loop joins at most once.
/// Joins the linked parts in `comp`.
fn loop_links(geo: &[Geo], body: &[usize], height: f32, comp: &mut [usize]) -> (Vec<Link>, HashSet<(usize, usize)>) {
    let mut cands = Vec::new();
    for (ai, &a) in body.iter().enumerate() {
        for &b in &body[ai + 1..] {
            for (la, x) in geo[a].loops.iter().enumerate() {
                for (lb, y) in geo[b].loops.iter().enumerate() {
                    let d = x.centre.distance(y.centre);
                    let r = x.radius.max(y.radius);
                    let ratio = x.radius.min(y.radius) / r.max(1e-12);
                    if d <= TUNING.loop_match_radius * r + TUNING.loop_match_slack * height
                        && ratio > TUNING.loop_match_ratio
                    {
                        cands.push((d, a, la, b, lb));
                    }
                }
            }
        }
    }
    cands.sort_by(|p, q| p.0.total_cmp(&q.0));
    let mut loop_used = HashSet::new();
    let mut links = Vec::new();
    for (d, a, la, b, lb) in cands {
        if loop_used.contains(&(a, la)) || loop_used.contains(&(b, lb)) {
            continue;
        }
        loop_used.insert((a, la));
        loop_used.insert((b, lb));
        let at = (geo[a].loops[la].centre + geo[b].loops[lb].centre) * 0.5;
        links.push(Link { a, b, at, cost: d, found_by: FoundBy::Boundary, contact: None, ends: 1.0 });
        let (ra, rb) = (root_of(comp, a), root_of(comp, b));
        comp[ra] = rb;
    }
    (links, loop_used)
}

/// The exact triangles the contacts' inside tests may take, all pairs together: this many per
/// triangle of the body, and at least the floor. The models of ../shared/assets use at most a
/// third of it (RobotExpressive: 0.66 M of 1.9 M); a degenerate soup (every cluster near every sample: a fuzzed cow
/// took 16 M, 0.6 s) then gets dipoles only, and its time stays bounded by its size.
const INSIDE_WORK_PER_TRIANGLE: usize = 256;
const INSIDE_WORK_FLOOR: usize = 1 << 20;

/// All parts' surface samples together: at most this many per triangle of the body, or the floor
/// (each part keeps its own `sample_budget` below it; the floor holds every part's full budget
/// up to a thousand parts, and the assets have at most 46 body parts). A model of many tiny parts
/// (10 000 one-triangle chunks) would otherwise hold a thousand samples for each triangle.
const SAMPLES_PER_TRIANGLE: usize = 64;
const SAMPLES_FLOOR: usize = 1 << 20;

/// The samples all contacts may visit together (a pair visits both parts' samples at most): per
/// triangle of the body, or the floor (4 M; the assets' pairs, 208 at most, visit under 2000
/// samples each). When parts crowd within
/// reach of each other — a corrupted vertex far away makes the reach as large as the model —
/// the pairs past it are left unlinked, and the rig's time stays bounded by its size.
const CONTACT_WORK_PER_TRIANGLE: usize = 16;
const CONTACT_WORK_FLOOR: usize = 1 << 22;
/// A pair costs at least this many visits: a link and its contact take about 100 bytes, so the
/// links stay within the memory allowed per triangle however few samples tiny parts have.
const PAIR_VISITS: usize = 64;

/// A pair is measured only when each part is among the other's this-many nearest within reach
/// (by their boxes): a real part meets a handful (RobotExpressive's most crowded has 31 within reach);
/// a crowd of thousands of chunks would otherwise meet every other, and the steps after the
/// contacts (accessories, the tree) weigh every link.
const NEAREST: usize = 64;

/// Contacts between parts in different groups of `comp` whose bounds lie within reach.
fn contact_links(
    model: &Model,
    geo: &[Geo],
    body: &[usize],
    height: f32,
    comp: &mut [usize],
    cache: &mut ContactCache,
) -> Vec<Link> {
    let n = model.parts.len();
    let reach = TUNING.contact_reach * height;
    let spacing = TUNING.sample_spacing * height;
    let mut surfaces: Vec<Option<Surface>> = (0..n).map(|_| None).collect();
    let mut axes: Vec<Option<LongAxis>> = vec![None; n];
    let mut links = Vec::new();
    let triangles: usize = body.iter().map(|&i| model.parts[i].triangles.len()).sum();
    let mut budget = INSIDE_WORK_PER_TRIANGLE.saturating_mul(triangles).saturating_add(INSIDE_WORK_FLOOR);
    let mut work = CONTACT_WORK_PER_TRIANGLE.saturating_mul(triangles).saturating_add(CONTACT_WORK_FLOOR);
    let samples = SAMPLES_PER_TRIANGLE.saturating_mul(triangles).max(SAMPLES_FLOOR);
    let per_part = TUNING.sample_budget.min(samples / body.len().max(1)).max(1);
    let near = nearest_within(geo, body, reach);
    for (ai, &a) in body.iter().enumerate() {
        for &b in &body[ai + 1..] {
            if root_of(comp, a) == root_of(comp, b)
                || near[a].binary_search(&b).is_err()
                || near[b].binary_search(&a).is_err()
            {
                continue;
            }
            let key = (a.min(b), a.max(b));
            if !cache.pairs.contains_key(&key) {
                for i in [a, b] {
                    if surfaces[i].is_none() {
                        let p = &model.parts[i];
                        surfaces[i] = Some(Surface::new(&p.positions, &p.triangles, spacing, per_part));
                    }
                }
                let (Some(sa), Some(sb)) = (&surfaces[a], &surfaces[b]) else {
                    continue;
                };
                let visits = (sa.samples.len() + sb.samples.len()).max(PAIR_VISITS);
                if visits > work {
                    continue; // past the work allowed (not kept: the cache stays one entry a pair measured)
                }
                work -= visits;
                cache.pairs.insert(key, contact(sa, sb, reach, TUNING.contact_tolerance * height, &mut budget));
            }
            let Some(Some(c)) = cache.pairs.get(&key).cloned() else { continue };
            for i in [a, b] {
                if axes[i].is_none() {
                    axes[i] = Some(long_axis(&model.parts[i].positions));
                }
            }
            let end = |i: usize| axes[i].map(|ax| endness(ax, c.centre)).unwrap_or(1.0);
            let ends = end(a).min(end(b));
            links.push(Link { a, b, at: c.centre, cost: c.gap, found_by: FoundBy::Contact, contact: Some(c), ends });
        }
    }
    links
}

/// For each body part, the (at most [`NEAREST`]) other body parts whose boxes lie within reach of
/// its own, nearest first; sorted by index for lookups.
fn nearest_within(geo: &[Geo], body: &[usize], reach: f32) -> Vec<Vec<usize>> {
    let mut near = vec![Vec::new(); geo.len()];
    for &a in body {
        let mut within: Vec<(f32, usize)> = body
            .iter()
            .filter(|&&b| b != a)
            .map(|&b| (geo[a].bounds.distance(&geo[b].bounds), b))
            .filter(|(d, _)| *d <= reach)
            .collect();
        within.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
        // From a borrowed slice: collected from `within` itself, each list would keep its
        // whole allocation (a part's every candidate, for each part).
        near[a] = within[..within.len().min(NEAREST)].iter().map(|x| x.1).collect();
        near[a].sort_unstable();
    }
    near
}

/// How firmly a link holds two parts together: coinciding loops most; a contact by the share of
/// the surfaces in it, weakened by any gap (0 at the edge of reach).
pub(super) fn strength(l: &Link, reach: f32) -> f32 {
    match &l.contact {
        None => TUNING.boundary_strength,
        // The smaller share of surface in contact (a fingertip pressed into a shin is most of the
        // fingertip but almost none of the shin), plus how deep one part sits in the other (a
        // socket half sunk into the chest is one body with it), weakened by any gap and by lying
        // mid-side rather than at the ends of the parts.
        Some(c) => {
            let hold = c.share[0].min(c.share[1]) + c.inside[0].max(c.inside[1]);
            let mid = TUNING.mid_side_strength;
            hold * (1.0 - c.gap / reach.max(1e-12)).max(0.0) * (mid + (1.0 - mid) * l.ends) + 1e-6
        }
    }
}

/// A part's principal axis, the range of its vertices along it, and whether it is elongated.
pub(super) type LongAxis = (Vec3, f32, f32, bool);

/// The [`LongAxis`] of a part's points: elongated when its length along the axis is
/// `TUNING.elongated` times its width across.
pub(super) fn long_axis(points: &[Vec3]) -> LongAxis {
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
    (a, lo, hi, hi - lo >= TUNING.elongated * 2.0 * across)
}

/// 1 when `p` lies at either end of the part along its axis, 0 at its middle; 1 for a part that
/// is not elongated (a ball has no ends to prefer).
pub(super) fn endness((a, lo, hi, elongated): LongAxis, p: Vec3) -> f32 {
    if !elongated || hi - lo <= 0.0 {
        return 1.0;
    }
    let t = ((p.dot(a) - lo) / (hi - lo)).clamp(0.0, 1.0);
    (2.0 * t - 1.0).abs()
}

/// The parts linked to `i`, sorted, each once.
pub(super) fn neighbours(i: usize, links: &[Link]) -> Vec<usize> {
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

#[cfg(test)]
mod tests {
    use super::*;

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
