//! Rig step 1, per part: open boundary loops (edge-use counting, paper §2.1), the area-weighted
//! centre and the bounds; flat parts far wider than the body are scenery.

use super::boundary::{self, Loop};
use super::tuning::TUNING;
use crate::geom::{surface_centroid, Aabb};
use crate::model::{Model, Part};
use glam::Vec3;

/// Per-part geometry that every later step reads.
pub(super) struct Geo {
    pub bounds: Aabb,
    pub centre: Vec3,
    pub area: f64,
    pub loops: Vec<Loop>,
    pub non_manifold: usize,
}

/// One [`Geo`] per part of `model`; linear in its triangles.
pub(super) fn analyse(model: &Model) -> Vec<Geo> {
    model.parts.iter().map(analyse_part).collect()
}

/// One part's [`Geo`].
pub(super) fn analyse_part(p: &Part) -> Geo {
    let counts = boundary::count_edges(p.positions.len(), &p.triangles);
    let loops = boundary::loops(&p.positions, &counts.boundary);
    let (centre, area) = surface_centroid(&p.positions, &p.triangles);
    Geo { bounds: Aabb::of(p.positions.iter().copied()), centre, area, loops, non_manifold: counts.non_manifold }
}

/// A flat part much wider than everything else together (a floor) is scenery.
pub(super) fn find_scenery(geo: &[Geo]) -> Vec<bool> {
    (0..geo.len())
        .map(|i| {
            let s = geo[i].bounds.size();
            let wide = s.x.max(s.z);
            let others =
                geo.iter().enumerate().filter(|(j, _)| *j != i).fold(Aabb::EMPTY, |b, (_, g)| b.union(&g.bounds));
            let o = others.size();
            geo.len() > 1 && s.y < TUNING.scenery_flatness * wide && wide > TUNING.scenery_width * o.max_element()
        })
        .collect()
}

pub(super) fn body_bounds(geo: &[Geo], scenery: &[bool]) -> Aabb {
    geo.iter().zip(scenery).filter(|(_, s)| !**s).fold(Aabb::EMPTY, |b, (g, _)| b.union(&g.bounds))
}
