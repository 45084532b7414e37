//! Rig step 3, accessories: small parts that sit on or inside a larger part (eyes, glasses, a
//! crest of hair, fangs) ride on it instead of hanging from it as bones.

use super::links::{link_between, neighbours, strength, Link};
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
        let live: Vec<Link> = links.iter().filter(|l| host[l.a].is_none() && host[l.b].is_none()).cloned().collect();
        host[i] = best_host(i, geo, &live, core, reach);
    }
    settle(&mut host);
    host
}

/// A hairline gap (a share of the smaller part's size) still counts as touching.
fn touch(geo: &[Geo], l: &Link) -> bool {
    l.contact
        .as_ref()
        .is_none_or(|c| c.gap <= TUNING.hairline_gap * geo[l.a].bounds.diagonal().min(geo[l.b].bounds.diagonal()))
}

/// The host part `i` is an accessory of among the `live` links (the one it covers most), if any.
fn best_host(i: usize, geo: &[Geo], live: &[Link], core: Option<usize>, reach: f32) -> Option<usize> {
    let nbrs = neighbours(i, live);
    // Touching neighbours: a boundary link or a contact with at most a hairline gap.
    let touching: Vec<usize> = live
        .iter()
        .filter(|l| (l.a == i || l.b == i) && touch(geo, l))
        .map(|l| if l.a == i { l.b } else { l.a })
        .collect();
    let mut best: Option<(f32, usize)> = None;
    for l in live {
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
        // Removing the part must not cut anything loose: every other neighbour must hold to the
        // host at least as firmly as to this part (an arm holds to its shoulder ball, not the chest).
        let anchors_other = nbrs.iter().any(|&o| {
            o != h && {
                let via_me =
                    link_between(i, o, live).filter(|l| touch(geo, l)).map(|l| strength(l, reach)).unwrap_or(0.0);
                let via_host = link_between(h, o, live).map(|l| strength(l, reach)).unwrap_or(0.0);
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
