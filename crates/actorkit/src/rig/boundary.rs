//! Open boundaries (paper §2.1): an edge used by exactly one triangle is on the boundary; boundary
//! edges chain into loops, and a loop's centre (the mean of its vertices) is where a joint sits.

use glam::{DVec3, Vec3};

/// Edge-use counts of a triangle mesh.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct EdgeCounts {
    /// Edges used by exactly one triangle, as `[a, b]` in that triangle's winding.
    pub boundary: Vec<[u32; 2]>,
    /// Edges used by two triangles.
    pub interior: usize,
    /// Edges used by three or more triangles (reported, not fatal).
    pub non_manifold: usize,
    /// Face uses of those edges, summed.
    pub non_manifold_uses: usize,
}

/// Counts how many triangles use each edge. Cost: O(triangles), two passes.
///
/// The first pass finds every vertex that has an edge used an odd number of times (each vertex
/// XORs a hash of each neighbour per use: even uses cancel), so only the few triangles there — at
/// the boundary, the rare non-manifold fin — go through exact per-vertex bucketing; every other
/// edge is used an even number of times and counts as interior. Limit: an edge used by four or
/// six faces away from any odd edge is counted as interior, not non-manifold.
pub fn count_edges(vertex_count: usize, triangles: &[[u32; 3]]) -> EdgeCounts {
    let mix = |v: u32| {
        // splitmix64's finaliser: distinct vertices get unrelated 64-bit codes.
        let mut z = (v as u64).wrapping_add(0x9E37_79B9_7F4A_7C15);
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    };
    let mut odd = vec![0u64; vertex_count];
    for t in triangles {
        for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            odd[a as usize] ^= mix(b);
            odd[b as usize] ^= mix(a);
        }
    }
    let flagged = |v: u32| odd[v as usize] != 0;
    let near: Vec<[u32; 3]> = triangles.iter().copied().filter(|t| t.iter().any(|&v| flagged(v))).collect();
    let mut out = exact_counts(vertex_count, &near, |a, b| flagged(a) || flagged(b));
    // Every edge use not counted exactly belongs to an edge with no odd endpoint: interior.
    let counted = out.boundary.len() + 2 * out.interior + out.non_manifold_uses;
    out.interior += (3 * triangles.len() - counted) / 2;
    out
}

/// Exact edge-use counts over `triangles`, for the edges `keep` selects (every triangle using a
/// kept edge must be in the list): bucket each edge under its smaller vertex (a counting sort),
/// then count runs in each bucket.
fn exact_counts(vertex_count: usize, triangles: &[[u32; 3]], keep: impl Fn(u32, u32) -> bool) -> EdgeCounts {
    let mut end = vec![0u32; vertex_count + 1];
    for t in triangles {
        for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            if keep(a, b) {
                end[a.min(b) as usize + 1] += 1;
            }
        }
    }
    for i in 0..vertex_count {
        end[i + 1] += end[i];
    }
    // After filling, `end[v]` has moved up to where bucket v ends; bucket v starts at `end[v - 1]`.
    let mut entries = vec![0u32; end[vertex_count] as usize];
    for t in triangles {
        for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            if keep(a, b) {
                let slot = &mut end[a.min(b) as usize];
                entries[*slot as usize] = (a.max(b) << 1) | (a < b) as u32;
                *slot += 1;
            }
        }
    }
    let mut out = EdgeCounts::default();
    let mut begin = 0usize;
    for lo in 0..vertex_count {
        if end[lo] as usize == begin {
            continue;
        }
        let list = &mut entries[begin..end[lo] as usize];
        begin = end[lo] as usize;
        insertion_sort_by_vertex(list);
        let mut i = 0;
        while i < list.len() {
            let hi = list[i] >> 1;
            let mut j = i + 1;
            while j < list.len() && list[j] >> 1 == hi {
                j += 1;
            }
            match j - i {
                1 => {
                    let forward = list[i] & 1 == 1;
                    let lo = lo as u32;
                    out.boundary.push(if forward { [lo, hi] } else { [hi, lo] });
                }
                2 => out.interior += 1,
                k => {
                    out.non_manifold += 1;
                    out.non_manifold_uses += k;
                }
            }
            i = j;
        }
    }
    out
}

/// Buckets hold a handful of entries (about six on a closed mesh): insertion sort beats a general
/// sort there.
fn insertion_sort_by_vertex(list: &mut [u32]) {
    for i in 1..list.len() {
        let x = list[i];
        let mut j = i;
        while j > 0 && list[j - 1] >> 1 > x >> 1 {
            list[j] = list[j - 1];
            j -= 1;
        }
        list[j] = x;
    }
}

/// One closed chain of boundary edges.
#[derive(Debug, Clone, PartialEq)]
pub struct Loop {
    pub vertices: Vec<u32>,
    /// Mean of the loop's vertices (paper §2.1).
    pub centre: Vec3,
    /// Mean distance of the vertices from the centre.
    pub radius: f32,
    /// Unit normal of the loop's plane (Newell's method); zero for a degenerate loop.
    pub normal: Vec3,
}

/// Chains boundary edges into loops. Edges are walked as undirected so that faces wound the wrong
/// way do not break a loop; at a vertex shared by two loops the walk takes any unused edge.
pub fn loops(positions: &[Vec3], boundary: &[[u32; 2]]) -> Vec<Loop> {
    if boundary.is_empty() {
        return Vec::new();
    }
    // Compact the boundary vertices so the incidence table is sized by the boundary, not the mesh.
    let mut ids: Vec<u32> = boundary.iter().flatten().copied().collect();
    ids.sort_unstable();
    ids.dedup();
    let local = |v: u32| ids.binary_search(&v).unwrap_or(0);
    let mut start = vec![0usize; ids.len() + 1];
    for e in boundary {
        start[local(e[0]) + 1] += 1;
        start[local(e[1]) + 1] += 1;
    }
    for i in 0..ids.len() {
        start[i + 1] += start[i];
    }
    let mut fill = start.clone();
    let mut incident = vec![0usize; boundary.len() * 2];
    for (k, e) in boundary.iter().enumerate() {
        for &v in e {
            let l = local(v);
            incident[fill[l]] = k;
            fill[l] += 1;
        }
    }
    let mut used = vec![false; boundary.len()];
    let mut out = Vec::new();
    for first in 0..boundary.len() {
        if used[first] {
            continue;
        }
        used[first] = true;
        let [a, b] = boundary[first];
        let mut verts = vec![a];
        let mut cur = b;
        while cur != a {
            verts.push(cur);
            let l = local(cur);
            let next = incident[start[l]..start[l + 1]].iter().copied().find(|&e| !used[e]);
            let Some(e) = next else { break };
            used[e] = true;
            let [x, y] = boundary[e];
            cur = if x == cur { y } else { x };
        }
        out.push(describe(positions, verts));
    }
    out
}

fn describe(positions: &[Vec3], vertices: Vec<u32>) -> Loop {
    let pts: Vec<DVec3> = vertices.iter().map(|&v| positions[v as usize].as_dvec3()).collect();
    let centre = pts.iter().sum::<DVec3>() / pts.len() as f64;
    let radius = pts.iter().map(|p| (*p - centre).length()).sum::<f64>() / pts.len() as f64;
    let mut n = DVec3::ZERO;
    for i in 0..pts.len() {
        let (p, q) = (pts[i], pts[(i + 1) % pts.len()]);
        n += DVec3::new((p.y - q.y) * (p.z + q.z), (p.z - q.z) * (p.x + q.x), (p.x - q.x) * (p.y + q.y));
    }
    Loop { vertices, centre: centre.as_vec3(), radius: radius as f32, normal: n.normalize_or_zero().as_vec3() }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An open cylinder of `n` sides between y=0 and y=h, radius r.
    pub(crate) fn tube(n: u32, r: f32, h: f32) -> (Vec<Vec3>, Vec<[u32; 3]>) {
        let mut p = Vec::new();
        for ring in 0..2 {
            for i in 0..n {
                let a = i as f32 / n as f32 * std::f32::consts::TAU;
                p.push(Vec3::new(r * crate::geom::cos(a), ring as f32 * h, r * crate::geom::sin(a)));
            }
        }
        let mut t = Vec::new();
        for i in 0..n {
            let j = (i + 1) % n;
            t.push([i, j, n + j]);
            t.push([i, n + j, n + i]);
        }
        (p, t)
    }

    #[test]
    fn a_tube_has_two_loops_at_its_rings() {
        let (p, t) = tube(12, 0.5, 2.0);
        let c = count_edges(p.len(), &t);
        assert_eq!(c.boundary.len(), 24);
        assert_eq!(c.interior, 12 * 3 - 12);
        assert_eq!(c.non_manifold, 0);
        let mut l = loops(&p, &c.boundary);
        l.sort_by(|a, b| a.centre.y.total_cmp(&b.centre.y));
        assert_eq!(l.len(), 2);
        assert!(l[0].centre.distance(Vec3::ZERO) < 1e-6);
        assert!(l[1].centre.distance(Vec3::new(0.0, 2.0, 0.0)) < 1e-6);
        assert!((l[0].radius - 0.5).abs() < 1e-6);
        assert!(l[0].normal.y.abs() > 0.999);
        assert_eq!(l[0].vertices.len(), 12);
    }

    #[test]
    fn a_closed_tetrahedron_has_no_boundary() {
        let t = [[0, 2, 1], [0, 1, 3], [1, 2, 3], [2, 0, 3]];
        let c = count_edges(4, &t);
        assert!(c.boundary.is_empty());
        assert_eq!(c.interior, 6);
    }

    #[test]
    fn a_fin_makes_a_non_manifold_edge() {
        // Three triangles share edge 0–1: a "fin". Each other edge is used once.
        let t = [[0, 1, 2], [1, 0, 3], [0, 1, 4]];
        let c = count_edges(5, &t);
        assert_eq!(c.non_manifold, 1);
        assert_eq!(c.interior, 0);
        assert_eq!(c.boundary.len(), 6);
    }

    #[test]
    fn the_fast_count_agrees_with_the_exact_one() {
        // A subdivided tube with a fin glued on: boundary, interior and non-manifold edges.
        let (mut p, mut t) = tube(16, 1.0, 3.0);
        for _ in 0..3 {
            let s = crate::geom::subdivide(&p, &t);
            p = s.0;
            t = s.1;
        }
        // A third face on an interior edge (a fin), and a lone face on a boundary edge.
        let [_, m0, m2] = t[0];
        t.push([m0, m2, p.len() as u32]);
        p.push(Vec3::new(5.0, 0.0, 0.0));
        let fast = count_edges(p.len(), &t);
        let exact = exact_counts(p.len(), &t, |_, _| true);
        let mut fb = fast.boundary.clone();
        let mut eb = exact.boundary.clone();
        fb.sort();
        eb.sort();
        assert_eq!(fb, eb);
        assert_eq!(fast.interior, exact.interior);
        assert_eq!(fast.non_manifold, 1);
        assert_eq!(exact.non_manifold, 1);
    }

    #[test]
    fn boundary_edges_keep_the_triangle_winding() {
        let c = count_edges(3, &[[0, 1, 2]]);
        let mut b = c.boundary.clone();
        b.sort();
        assert_eq!(b, vec![[0, 1], [1, 2], [2, 0]]);
    }
}
