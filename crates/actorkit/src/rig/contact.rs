//! Where closed parts meet (our extension of paper §2.2): a part with no matching boundary loop
//! is joined where its surface touches or passes into another's. Both surfaces are sampled evenly;
//! the contact region is every sample inside the other part or within a small distance of it
//! (measured from the closest approach, so parts with a small gap still meet), and the joint is the
//! region's centre.

use crate::geom::Aabb;
use crate::spatial::{Gathered, TriangleTree};
use glam::{DVec3, Vec3};

/// A part's surface for contact queries.
#[derive(Debug, Clone)]
pub struct Surface<'a> {
    pub bounds: Aabb,
    /// Evenly spread points, each standing for the same area.
    pub samples: Vec<Vec3>,
    /// Closest distances and inside tests.
    pub tree: TriangleTree<'a>,
}

impl<'a> Surface<'a> {
    pub fn new(positions: &'a [Vec3], triangles: &'a [[u32; 3]], spacing: f32, max_samples: usize) -> Self {
        let bounds = Aabb::of(positions.iter().copied());
        let samples = sample_surface(positions, triangles, spacing, max_samples);
        Surface { bounds, samples, tree: TriangleTree::new(positions, triangles) }
    }
}

/// Samples a triangle surface at about `spacing`: each triangle is cut into k² similar pieces
/// (k from its longest edge) and each piece contributes its centroid, so every sample covers the
/// same share of its triangle. The spacing grows when the count would pass `max_samples`; a part
/// with more triangles than that gives the centroids of `max_samples` triangles spread evenly
/// through its list (meshes list neighbours together), as does one whose coordinates would
/// still give too many (a corrupted vertex far away). So a part never has more than
/// `max_samples` samples, whatever its size or its numbers: time O(triangles), memory O(budget).
pub fn sample_surface(positions: &[Vec3], triangles: &[[u32; 3]], spacing: f32, max_samples: usize) -> Vec<Vec3> {
    let budget = max_samples.max(1);
    if triangles.len() > budget {
        let centroid = |t: &[u32; 3]| t.map(|i| positions[i as usize]).iter().sum::<Vec3>() / 3.0;
        let n = triangles.len();
        return (0..budget).map(|k| centroid(&triangles[(k * n + n / 2) / budget])).collect();
    }
    let longest = |t: &[u32; 3]| {
        let [a, b, c] = t.map(|i| positions[i as usize]);
        a.distance(b).max(b.distance(c)).max(c.distance(a))
    };
    let mut s = spacing.max(1e-9);
    // Counted in f64: a corrupted coordinate must not overflow the count.
    let count = |s: f32| triangles.iter().map(|t| ((longest(t) / s) as f64).ceil().max(1.0).powi(2)).sum::<f64>();
    let limit = budget.max(triangles.len());
    let mut guard = 0;
    while count(s) > limit as f64 && guard < 60 {
        s *= 1.25;
        guard += 1;
    }
    let one_each = !(count(s) <= limit as f64);
    let mut out = Vec::with_capacity(if one_each { triangles.len() } else { count(s) as usize });
    for t in triangles {
        let [a, b, c] = t.map(|i| positions[i as usize]);
        let k = if one_each { 1 } else { (longest(t) / s).ceil().max(1.0) as usize };
        let kf = k as f32;
        let (u, v) = ((b - a) / kf, (c - a) / kf);
        for i in 0..k {
            for j in 0..k - i {
                let (fi, fj) = (i as f32, j as f32);
                out.push(a + u * (fi + 1.0 / 3.0) + v * (fj + 1.0 / 3.0));
                if i + j + 1 < k {
                    out.push(a + u * (fi + 2.0 / 3.0) + v * (fj + 2.0 / 3.0));
                }
            }
        }
    }
    out
}

/// Samples asking the other part's tree together: consecutive samples of a surface lie close
/// together, so one walk gathers the leaves near all of them.
const GROUP: usize = 16;

/// The closest approach of `samples` to `to`, under `most` (else `most`): each group of samples
/// gathers the leaves within the closest approach found so far, so groups apart cost a few box
/// tests and the rest look at a few leaves.
fn closest(samples: &[(Vec3, bool)], to: &Surface, most: f32) -> f32 {
    let mut near = Gathered::default();
    samples.chunks(GROUP).fold(most, |best, group| {
        to.tree.gather(&Aabb::of(group.iter().map(|x| x.0)), best, &mut near);
        group.iter().fold(best, |best, (p, _)| best.min(to.tree.distance_within_gathered(*p, best, &near)))
    })
}

/// The samples inside the other part (marked) or within `limit` of it, by groups as in
/// [`closest`].
fn near_or_inside(samples: &[(Vec3, bool)], to: &Surface, limit: f32) -> Vec<Vec3> {
    let (mut hint, mut near, mut out) = (u32::MAX, Gathered::default(), Vec::new());
    for group in samples.chunks(GROUP) {
        if group.iter().any(|x| !x.1) {
            to.tree.gather(&Aabb::of(group.iter().map(|x| x.0)), limit, &mut near);
        }
        out.extend(
            group.iter().filter(|(p, i)| *i || to.tree.within_gathered(*p, limit, &near, &mut hint)).map(|x| x.0),
        );
    }
    out
}

/// How two parts meet.
#[derive(Debug, Clone, PartialEq)]
pub struct Contact {
    /// Closest approach of the surfaces (0 when they touch or overlap).
    pub gap: f32,
    /// Centre of the contact region: where the joint goes.
    pub centre: Vec3,
    /// Share of each part's samples that lie in the region.
    pub share: [f32; 2],
    /// Share of each part's samples that lie inside the other part.
    pub inside: [f32; 2],
    /// Diagonal of the region's extent on each part.
    pub extent: [f32; 2],
}

/// Finds the contact between two surfaces if they come within `reach` of each other.
/// `tolerance` is how far past the closest approach a sample may lie and still count as touching;
/// `budget` bounds the exact triangles the inside tests may still take (the rig's, all pairs).
/// Cost: the samples near the overlap, each one inside test and one nearness test through the
/// other part's [`TriangleTree`] (logarithmic in its triangles); parts apart first find their
/// gap, each sample searching only as far as the closest approach found so far.
pub fn contact(a: &Surface, b: &Surface, reach: f32, tolerance: f32, budget: &mut usize) -> Option<Contact> {
    let zone = a.bounds.intersection(&b.bounds).expand(reach);
    if zone.is_empty() {
        return None;
    }
    // Which samples near the zone lie inside the other part; if any do, the gap is 0.
    let mut inside = |from: &Surface, to: &Surface| -> Vec<(Vec3, bool)> {
        (from.samples.iter().filter(|p| zone.contains(**p)))
            .map(|&p| (p, to.bounds.contains(p) && to.tree.encloses(p, budget)))
            .collect()
    };
    let (ia, ib) = (inside(a, b), inside(b, a));
    let touching = ia.iter().chain(&ib).any(|x| x.1);
    let gap = if touching { 0.0 } else { closest(&ib, a, closest(&ia, b, reach + tolerance)) };
    if gap > reach {
        return None;
    }
    // The region: samples inside the other part or within the tolerance past the gap.
    let limit = gap + tolerance;
    let (ra, rb) = (near_or_inside(&ia, b, limit), near_or_inside(&ib, a, limit));
    let all: Vec<Vec3> = ra.iter().chain(rb.iter()).copied().collect();
    if all.is_empty() {
        return None;
    }
    let centre = (all.iter().map(|p| p.as_dvec3()).sum::<DVec3>() / all.len() as f64).as_vec3();
    let share = |r: &[Vec3], s: &Surface| r.len() as f32 / s.samples.len().max(1) as f32;
    let inside =
        |d: &[(Vec3, bool)], s: &Surface| d.iter().filter(|x| x.1).count() as f32 / s.samples.len().max(1) as f32;
    let extent = |r: &[Vec3]| Aabb::of(r.iter().copied()).diagonal();
    Some(Contact {
        gap,
        centre,
        share: [share(&ra, a), share(&rb, b)],
        inside: [inside(&ia, b), inside(&ib, a)],
        extent: [extent(&ra), extent(&rb)],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::geom::box_mesh as cube;

    #[test]
    fn samples_cover_the_area_evenly() {
        let (p, t) = cube(Vec3::ZERO, Vec3::ONE);
        let s = sample_surface(&p, &t, 0.1, 100_000);
        // Each unit-square face is two triangles with longest edge √2 → k = 15, 225 samples each.
        assert_eq!(s.len(), 12 * 225);
        let c = crate::geom::mean(&s);
        assert!(c.distance(Vec3::splat(0.5)) < 1e-4, "{c}");
    }

    #[test]
    fn the_budget_holds_whatever_the_triangles_say() {
        let (p, t) = cube(Vec3::ZERO, Vec3::ONE);
        assert!(sample_surface(&p, &t, 1e-6, 500).len() <= 500);
        // One corner a billion metres out (a corrupted number): still the budget, in bounded time.
        let mut far = p.clone();
        far[0] = Vec3::splat(-1e9);
        assert!(sample_surface(&far, &t, 0.01, 500).len() <= 500);
        assert!(sample_surface(&p, &[], 0.1, 500).is_empty());
        far[0] = Vec3::splat(f32::MAX);
        assert!(sample_surface(&far, &t, 0.1, 500).len() <= 500);
        // Found by fuzzing (3DS): a corner at 1e38 made the count overflow; one sample a triangle.
        far[0] = Vec3::new(3e38, -3e38, 3e38);
        assert!(sample_surface(&far, &t, 1e-3, 500).len() <= 500);
    }

    #[test]
    fn touching_boxes_meet_at_the_centre_of_their_shared_face() {
        // A 1 m box on the ground and a 0.4 m box standing on its top, off centre.
        let (pa, ta) = cube(Vec3::ZERO, Vec3::ONE);
        let (pb, tb) = cube(Vec3::new(0.5, 1.0, 0.2), Vec3::new(0.9, 1.4, 0.6));
        let a = Surface::new(&pa, &ta, 0.02, 1_000_000);
        let b = Surface::new(&pb, &tb, 0.02, 1_000_000);
        let c = contact(&a, &b, 0.05, 0.01, &mut { usize::MAX }).expect("they touch");
        assert!(c.gap < 1e-6);
        assert!(c.centre.distance(Vec3::new(0.7, 1.0, 0.4)) < 0.01, "{}", c.centre);
        // The small box touches with one of its six faces.
        assert!((c.share[1] - 1.0 / 6.0).abs() < 0.03, "{:?}", c.share);
    }

    #[test]
    fn overlapping_boxes_meet_at_the_centre_of_the_overlap() {
        let (pa, ta) = cube(Vec3::ZERO, Vec3::ONE);
        let (pb, tb) = cube(Vec3::new(0.8, 0.3, 0.3), Vec3::new(1.6, 0.7, 0.7));
        let a = Surface::new(&pa, &ta, 0.02, 1_000_000);
        let b = Surface::new(&pb, &tb, 0.02, 1_000_000);
        let c = contact(&a, &b, 0.05, 0.01, &mut { usize::MAX }).expect("they overlap");
        assert_eq!(c.gap, 0.0);
        // The overlap is x 0.8..1.0, y and z 0.3..0.7: its centre (0.9, 0.5, 0.5).
        assert!(c.centre.distance(Vec3::new(0.9, 0.5, 0.5)) < 0.02, "{}", c.centre);
        assert!(c.inside[1] > 0.0);
    }

    #[test]
    fn boxes_apart_do_not_meet_beyond_reach() {
        let (pa, ta) = cube(Vec3::ZERO, Vec3::ONE);
        let (pb, tb) = cube(Vec3::new(1.2, 0.0, 0.0), Vec3::new(2.0, 1.0, 1.0));
        let a = Surface::new(&pa, &ta, 0.05, 1_000_000);
        let b = Surface::new(&pb, &tb, 0.05, 1_000_000);
        assert!(contact(&a, &b, 0.1, 0.01, &mut { usize::MAX }).is_none());
        let near = contact(&a, &b, 0.3, 0.01, &mut { usize::MAX }).expect("within reach");
        assert!((near.gap - 0.2).abs() < 0.03, "{}", near.gap);
        assert!((near.centre.x - 1.1).abs() < 0.03, "{}", near.centre);
    }

    #[test]
    fn a_degenerate_soup_spends_its_budget_and_no_more() {
        // Found by fuzzing (OBJ): a cow's parts made into overlapping soups of long slivers,
        // where every cluster is near every sample, took 16 M exact triangles (0.6 s). Two such
        // soups here: the contact still comes out, within the budget given.
        let soup = |seed: f32| -> (Vec<Vec3>, Vec<[u32; 3]>) {
            let p: Vec<Vec3> = (0..600)
                .map(|i| {
                    let f = i as f32 + seed;
                    Vec3::new((f * 0.37).sin(), (f * 1.91).cos(), (f * 0.73).sin()) * 0.5 + Vec3::splat(0.5)
                })
                .collect();
            (p, (0..200u32).map(|t| [3 * t, 3 * t + 1, 3 * t + 2]).collect())
        };
        let ((pa, ta), (pb, tb)) = (soup(0.0), soup(0.5));
        let (a, b) = (Surface::new(&pa, &ta, 0.02, 1000), Surface::new(&pb, &tb, 0.02, 1000));
        let mut budget = 20_000;
        let c = contact(&a, &b, 0.05, 0.01, &mut budget).expect("the soups overlap");
        assert_eq!(budget, 0, "they would take more");
        assert!(c.share[0] > 0.0 && c.share[1] > 0.0, "{c:?}");
    }
}
