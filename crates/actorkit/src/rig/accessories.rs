//! Rig step 3, accessories: small parts that sit on or inside a larger part (eyes, glasses, a
//! crest of hair, fangs) ride on it instead of hanging from it as bones.

use super::links::{strength, Link};
use super::parts::Geo;
use super::tuning::TUNING;
use std::collections::HashSet;

/// Decides which parts are accessories and the part each rides on (its final host: an accessory
/// on an accessory rides on the host below both). Smallest parts first, so an accessory's own
/// accessories are settled before it. A part is an accessory of a larger part it touches when
/// removing it leaves its other neighbours connected to that host, and either
///  - most of it lies inside the host (eyes in a head), or on it (glasses: half its surface within
///    the contact tolerance), or
///  - it is a thin leaf whose contact spans most of its size (a crest of hair along the scalp), or
///  - it is a small leaf pushed into its host (fangs in a head).
/// The last two never apply to parts on the body's core (the chunk with most links): what is
/// attached to the chest is a limb unless it lies on or in it (the legs of an insect stay legs).
/// Parts with a loop that joined another part are never accessories.
pub(super) fn find_accessories(
    geo: &[Geo],
    body: &[usize],
    links: &[Link],
    loop_used: &HashSet<(usize, usize)>,
    reach: f32,
) -> Vec<Option<usize>> {
    let n = geo.len();
    let by_part = links_by_part(links, n);
    let all = Live { links, by_part: &by_part, host: &[] };
    let core = body.iter().copied().max_by(|&a, &b| {
        all.neighbours(a).len().cmp(&all.neighbours(b).len()).then(geo[a].area.total_cmp(&geo[b].area))
    });
    let mut host: Vec<Option<usize>> = vec![None; n];
    let mut order: Vec<usize> = body
        .iter()
        .copied()
        .filter(|&i| !geo[i].loops.iter().enumerate().any(|(k, _)| loop_used.contains(&(i, k))))
        .collect();
    order.sort_by(|&a, &b| geo[a].area.total_cmp(&geo[b].area));
    for i in order {
        host[i] = best_host(i, geo, &Live { links, by_part: &by_part, host: &host }, core, reach);
    }
    settle(&mut host);
    host
}

/// The links still live — neither end an accessory yet — part by part: each part's links in the
/// order of the whole list, so ties fall as they would over it. (A list of all live links for
/// every part and every question took a mutated model of 80 parts within reach of each other
/// 0.3 s.)
struct Live<'a> {
    links: &'a [Link],
    /// Each part's links, as indices into `links`.
    by_part: &'a [Vec<usize>],
    /// Accessories so far (none: every link is live).
    host: &'a [Option<usize>],
}

fn links_by_part(links: &[Link], parts: usize) -> Vec<Vec<usize>> {
    let mut by_part = vec![Vec::new(); parts];
    for (k, l) in links.iter().enumerate() {
        by_part[l.a].push(k);
        if l.b != l.a {
            by_part[l.b].push(k);
        }
    }
    by_part
}

impl<'a> Live<'a> {
    /// Part `i`'s live links.
    fn of(&self, i: usize) -> impl Iterator<Item = &'a Link> + '_ {
        let links = self.links;
        let live = |l: &&Link| {
            self.host.get(l.a).is_none_or(|h| h.is_none()) && self.host.get(l.b).is_none_or(|h| h.is_none())
        };
        self.by_part[i].iter().map(move |&k| &links[k]).filter(live)
    }

    /// The parts linked to `i`, sorted, each once.
    fn neighbours(&self, i: usize) -> Vec<usize> {
        let mut nb: Vec<usize> = self.of(i).map(|l| if l.a == i { l.b } else { l.a }).collect();
        nb.sort();
        nb.dedup();
        nb
    }

    /// The tightest live link between `a` and `b`.
    fn between(&self, a: usize, b: usize) -> Option<&'a Link> {
        self.of(a)
            .filter(|l| (l.a == a && l.b == b) || (l.a == b && l.b == a))
            .max_by(|x, y| x.cost.total_cmp(&y.cost).reverse())
    }
}

/// A hairline gap (a share of the smaller part's size) still counts as touching.
fn touch(geo: &[Geo], l: &Link) -> bool {
    l.contact
        .as_ref()
        .is_none_or(|c| c.gap <= TUNING.hairline_gap * geo[l.a].bounds.diagonal().min(geo[l.b].bounds.diagonal()))
}

/// The host part `i` is an accessory of among the `live` links (the one it covers most), if any.
fn best_host(i: usize, geo: &[Geo], live: &Live, core: Option<usize>, reach: f32) -> Option<usize> {
    let nbrs = live.neighbours(i);
    // Touching neighbours: a boundary link or a contact with at most a hairline gap.
    let touching: Vec<usize> = live.of(i).filter(|l| touch(geo, l)).map(|l| if l.a == i { l.b } else { l.a }).collect();
    let mut best: Option<(f32, usize)> = None;
    for l in live.of(i) {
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
        let contained = c.inside[k] >= TUNING.contained;
        let covered = c.share[k] >= TUNING.covered;
        let size = geo[i].bounds.size();
        let thin = size.min_element() < TUNING.thin * size.max_element();
        let sits = leaf
            && thin
            && touch(geo, l)
            && c.extent[k] >= TUNING.thin_contact_extent * diag
            && geo[i].area < TUNING.thin_area * geo[h].area
            && Some(h) != core;
        let detail = leaf
            && touch(geo, l)
            && c.inside[k] > 0.0
            && geo[i].area < TUNING.detail_area * geo[h].area
            && diag < TUNING.detail_size * geo[h].bounds.diagonal()
            && Some(h) != core;
        // Only a better share than the best so far can change the answer: the checks below
        // (a search through the links) are for those.
        if best.is_some_and(|b| c.share[k] <= b.0) || !(contained || covered || sits || detail) {
            continue;
        }
        // Removing the part must not cut anything loose: every other neighbour must hold to the
        // host at least as firmly as to this part (an arm holds to its shoulder ball, not the chest).
        let anchors_other = nbrs.iter().any(|&o| {
            o != h && {
                let via_me = live.between(i, o).filter(|l| touch(geo, l)).map(|l| strength(l, reach)).unwrap_or(0.0);
                let via_host = live.between(h, o).map(|l| strength(l, reach)).unwrap_or(0.0);
                via_me > via_host
            }
        });
        if !(contained || covered || sits || detail) || anchors_other || !still_connected(i, h, &nbrs, live) {
            continue;
        }
        if best.is_none_or(|b| c.share[k] > b.0) {
            best = Some((c.share[k], h));
        }
    }
    best.map(|b| b.1)
}

/// An accessory on an accessory rides on the final host.
fn settle(host: &mut [Option<usize>]) {
    let n = host.len();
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
}

/// Whether every part in `nbrs` still reaches `host` through the live links when part `gone` is
/// removed.
fn still_connected(gone: usize, host: usize, nbrs: &[usize], live: &Live) -> bool {
    let mut seen = vec![false; live.by_part.len()];
    let mut queue = vec![host];
    seen[host] = true;
    // Done as soon as every neighbour is reached (usually through the host's own links).
    let mut missing = nbrs.iter().filter(|&&v| v != host).count();
    while let Some(x) = queue.pop() {
        if missing == 0 {
            return true;
        }
        for y in live.of(x).map(|l| if l.a == x { l.b } else { l.a }) {
            if y != gone && !seen[y] {
                seen[y] = true;
                missing -= usize::from(nbrs.contains(&y));
                queue.push(y);
            }
        }
    }
    missing == 0
}
