//! A bounding-volume hierarchy over one triangle surface, for the rig's closest-point and inside
//! tests: the closest distance by branch and bound, and the fast winding number of Barill,
//! Dickson, Schmidt, Levin & Jacobson, "Fast Winding Numbers for Soups and Clouds" (SIGGRAPH
//! 2018) — far clusters of triangles count as one dipole (their area-weighted normal at their
//! centre), near ones exactly (`geom::solid_angle`). Building is O(n log n) in the triangles; a
//! query visits O(log n) nodes on well-spread surfaces.

use crate::four::{Four, SolidAngles};
use crate::geom::Aabb;
use glam::{DVec3, Vec3};

/// Triangles per leaf: at most the four lanes of a [`Four`].
const LEAF: usize = 4;
const _: () = assert!(LEAF <= 4);

/// A winding-number query evaluates at most this many triangles exactly; well-formed surfaces
/// need far fewer (every model in ../shared/assets rigs the same with it), a degenerate soup
/// could ask for all of them (a fuzzed cow: 1.4 s → 0.43 s).
const EXACT_BUDGET: usize = 512;

/// Room for the traversal stack: median splits keep the tree log₂(n / LEAF) + 1 deep, and a
/// depth-first walk holds at most one pending sibling per level.
const STACK: usize = 64;

/// A small fixed stack for traversals (no allocation per query).
struct Stack {
    items: [u32; STACK],
    len: usize,
}

impl Stack {
    fn new(root: usize) -> Stack {
        let mut s = Stack { items: [0; STACK], len: 0 };
        s.push(root);
        s
    }
    fn push(&mut self, i: usize) {
        // Depth is bounded by the median splits; a full stack would mean a broken tree.
        if self.len < STACK {
            self.items[self.len] = i as u32;
            self.len += 1;
        }
    }
    fn pop(&mut self) -> Option<usize> {
        self.len = self.len.checked_sub(1)?;
        Some(self.items[self.len] as usize)
    }
}

/// A cluster counts as one dipole when the query point is this many cluster radii away (Barill
/// et al. use β = 2 for a first-order expansion: errors well under the 0.5 the inside test needs).
const FAR: f64 = 2.0;

/// The inside test's first look: dipoles from this many cluster radii, and how far from ½ its
/// answer must be to stand (nearer, the number is taken again at [`FAR`]). Set so that every model
/// in ../shared/assets rigs exactly as with [`FAR`] alone (the flamingo in 74 ms instead of 128;
/// 1.0 saves little more), and tested against the exact number near a box's faces and edges.
const QUICK_FAR: f64 = 1.2;
const QUICK_MARGIN: f64 = 0.3;

/// At most this many leaves are gathered for a group of points ([`TriangleTree::gather`]); past
/// it each point searches the tree on its own.
const GATHER: usize = 64;

/// The leaves of a tree near a group of query points (a box around them): the group walks the
/// tree once, then each point looks at these leaves only.
#[derive(Debug, Default)]
pub struct Gathered {
    leaves: Vec<u32>,
    /// More than [`GATHER`] leaves were near: each point searches the whole tree.
    overflow: bool,
}

#[derive(Debug, Clone)]
struct Node {
    bounds: Aabb,
    /// Leaf: `tris[start..start + count]`; inner: children at `start` and `start + 1`.
    start: u32,
    count: u32,
    /// Half the sum of the triangles' (b − a) × (c − a): the cluster's area vector.
    area: DVec3,
    /// Area-weighted centre of the triangles and the largest distance from it to a corner of
    /// their box.
    centre: DVec3,
    radius: f64,
    /// A leaf's corners in `packs`.
    pack: u32,
}

/// The hierarchy over a surface it borrows.
#[derive(Debug, Clone)]
pub struct TriangleTree<'a> {
    positions: &'a [Vec3],
    triangles: &'a [[u32; 3]],
    nodes: Vec<Node>,
    tris: Vec<u32>,
    /// Each leaf's corners four lanes wide, for the winding number's exact triangles.
    packs: Vec<Four>,
}

impl<'a> TriangleTree<'a> {
    pub fn new(positions: &'a [Vec3], triangles: &'a [[u32; 3]]) -> Self {
        let mut t = TriangleTree { positions, triangles, nodes: Vec::new(), tris: Vec::new(), packs: Vec::new() };
        if !triangles.is_empty() {
            let mut items: Vec<Item> = (0..triangles.len() as u32).map(|i| t.item(i)).collect();
            t.nodes.push(node_over(&items, 0, items.len()));
            t.split(0, &mut items);
            t.tris = items.iter().map(|it| it.t).collect();
            t.dipoles();
            t.pack_leaves();
        }
        t
    }

    fn item(&self, t: u32) -> Item {
        let corners = self.corners(&self.triangles[t as usize]);
        Item { t, centroid: corners.iter().sum::<Vec3>() / 3.0, bounds: Aabb::of(corners) }
    }

    /// Fills `packs`, one for each leaf, and points the leaf at it.
    fn pack_leaves(&mut self) {
        self.packs.reserve(self.nodes.len() / 2 + 1);
        for i in 0..self.nodes.len() {
            let n = &self.nodes[i];
            if Self::is_leaf(n) {
                let tris = &self.tris[n.start as usize..(n.start + n.count) as usize];
                let mut corners = [[Vec3::ZERO; 3]; LEAF];
                for (c, &t) in corners.iter_mut().zip(tris) {
                    *c = self.corners(&self.triangles[t as usize]);
                }
                self.nodes[i].pack = self.packs.len() as u32;
                self.packs.push(Four::new(&corners[..tris.len()]));
            }
        }
    }

    fn corners(&self, t: &[u32; 3]) -> [Vec3; 3] {
        t.map(|i| self.positions[i as usize])
    }

    /// Every node's dipole, leaves from their triangles and inner nodes from their children
    /// (children come after their parent in `nodes`, so a backward pass has them ready): each
    /// triangle's area is computed once, not once a level.
    fn dipoles(&mut self) {
        // Per node: the area-weighted sum of triangle centres and the total area.
        let mut sums = vec![(DVec3::ZERO, 0.0f64); self.nodes.len()];
        for i in (0..self.nodes.len()).rev() {
            let n = &self.nodes[i];
            let (area, weighted, total) = if Self::is_leaf(n) {
                let (mut area, mut weighted, mut total) = (DVec3::ZERO, DVec3::ZERO, 0.0f64);
                for &t in &self.tris[n.start as usize..(n.start + n.count) as usize] {
                    let [a, b, c] = self.corners(&self.triangles[t as usize]);
                    let n = (b - a).as_dvec3().cross((c - a).as_dvec3()) * 0.5;
                    let w = n.length();
                    area += n;
                    weighted += (a + b + c).as_dvec3() / 3.0 * w;
                    total += w;
                }
                (area, weighted, total)
            } else {
                let (l, r) = (n.start as usize, n.start as usize + 1);
                (self.nodes[l].area + self.nodes[r].area, sums[l].0 + sums[r].0, sums[l].1 + sums[r].1)
            };
            sums[i] = (weighted, total);
            let bounds = n.bounds;
            let centre = if total > 0.0 { weighted / total } else { bounds.center().as_dvec3() };
            let (lo, hi) = (bounds.min, bounds.max);
            let radius = (0..8)
                .map(|k| Vec3::new([lo.x, hi.x][k & 1], [lo.y, hi.y][(k >> 1) & 1], [lo.z, hi.z][k >> 2]))
                .map(|c| c.as_dvec3().distance(centre))
                .fold(0.0, f64::max);
            let n = &mut self.nodes[i];
            (n.area, n.centre, n.radius) = (area, centre, radius);
        }
    }

    /// Splits node `i` at the median centroid along its longest axis until leaves are small.
    /// Iterative (an explicit stack), so a degenerate surface cannot overflow the call stack.
    /// Works on `items` (the triangles with their centroids and boxes, in tree order), so each
    /// level reads them in sequence rather than through the vertex indices.
    fn split(&mut self, root: usize, items: &mut [Item]) {
        let mut stack = vec![root];
        while let Some(i) = stack.pop() {
            let (start, count) = (self.nodes[i].start as usize, self.nodes[i].count as usize);
            if count <= LEAF {
                continue;
            }
            let size = self.nodes[i].bounds.size();
            let axis = if size.x >= size.y && size.x >= size.z {
                0
            } else if size.y >= size.z {
                1
            } else {
                2
            };
            let half = count / 2;
            items[start..start + count]
                .select_nth_unstable_by(half, |a, b| a.centroid[axis].total_cmp(&b.centroid[axis]));
            let left = self.nodes.len();
            let (l, r) = (node_over(items, start, half), node_over(items, start + half, count - half));
            self.nodes.push(l);
            self.nodes.push(r);
            self.nodes[i].start = left as u32;
            self.nodes[i].count = 0;
            stack.push(left);
            stack.push(left + 1);
        }
    }

    fn is_leaf(n: &Node) -> bool {
        n.count > 0
    }

    /// Distance from `p` to the surface (∞ for an empty one).
    pub fn distance(&self, p: Vec3) -> f32 {
        self.distance_within(p, f32::INFINITY)
    }

    /// Distance from `p` to the surface if it is under `most`, else ∞: only the part of the
    /// hierarchy within `most` is searched, so far points cost a few box tests.
    pub fn distance_within(&self, p: Vec3, most: f32) -> f32 {
        let mut best = most * most;
        self.search(p, &mut best, |_, d2, best| {
            *best = best.min(d2);
            false
        });
        if best < most * most {
            best.sqrt()
        } else {
            f32::INFINITY
        }
    }

    /// Whether any of the surface lies within `most` of `p` (strictly): the search stops at the
    /// first triangle that does, so near a surface it costs less than the closest distance.
    pub fn within(&self, p: Vec3, most: f32) -> bool {
        let mut no_hint = u32::MAX;
        self.within_from(p, most, &mut no_hint)
    }

    /// [`TriangleTree::within`] trying the leaf `hint` first (the one that answered for a point
    /// nearby, as consecutive samples of a surface are; `u32::MAX` for none); `hint` becomes the
    /// one that answers this time.
    pub fn within_from(&self, p: Vec3, most: f32, hint: &mut u32) -> bool {
        let mut r2 = most * most;
        if self.hint_within(p, r2, *hint) {
            return true;
        }
        self.search(p, &mut r2, |leaf, d2, r2| {
            let near = d2 < *r2;
            if near {
                *hint = leaf as u32;
            }
            near
        })
    }

    /// Whether leaf `hint` (if one) holds a triangle nearer `p` than √`r2`.
    fn hint_within(&self, p: Vec3, r2: f32, hint: u32) -> bool {
        let Some(n) = self.nodes.get(hint as usize).filter(|n| Self::is_leaf(n)) else { return false };
        self.leaf_distance2(p, n) < r2
    }

    /// Squared distance from `p` to the nearest triangle of leaf `n`.
    fn leaf_distance2(&self, p: Vec3, n: &Node) -> f32 {
        self.packs[n.pack as usize].distance2(p).min_element()
    }

    /// Gathers into `near` the leaves nearer the box `around` than `most` (every leaf that can
    /// hold a triangle within `most` of a point in the box).
    pub fn gather(&self, around: &Aabb, most: f32, near: &mut Gathered) {
        near.leaves.clear();
        near.overflow = false;
        if self.nodes.is_empty() {
            return;
        }
        let bound = most * most;
        let mut stack = Stack::new(0);
        while let Some(i) = stack.pop() {
            let n = &self.nodes[i];
            let gap = (n.bounds.min - around.max).max(around.min - n.bounds.max).max(Vec3::ZERO);
            if gap.length_squared() >= bound {
                continue;
            }
            if !Self::is_leaf(n) {
                stack.push(n.start as usize);
                stack.push(n.start as usize + 1);
            } else if near.leaves.len() == GATHER {
                near.overflow = true;
                return;
            } else {
                near.leaves.push(i as u32);
            }
        }
    }

    /// [`TriangleTree::distance_within`] for a point inside the box `near` was gathered around
    /// (with a `most` no larger than the gathering's): the same answer from the gathered leaves.
    pub fn distance_within_gathered(&self, p: Vec3, most: f32, near: &Gathered) -> f32 {
        if near.overflow {
            return self.distance_within(p, most);
        }
        let mut best = most * most;
        for &leaf in &near.leaves {
            let n = &self.nodes[leaf as usize];
            if box_distance2(&n.bounds, p) < best {
                best = best.min(self.leaf_distance2(p, n));
            }
        }
        if best < most * most {
            best.sqrt()
        } else {
            f32::INFINITY
        }
    }

    /// [`TriangleTree::within_from`] for a point inside the box `near` was gathered around (with
    /// a `most` no larger than the gathering's): the same answer from the gathered leaves.
    pub fn within_gathered(&self, p: Vec3, most: f32, near: &Gathered, hint: &mut u32) -> bool {
        if near.overflow {
            return self.within_from(p, most, hint);
        }
        let r2 = most * most;
        if self.hint_within(p, r2, *hint) {
            return true;
        }
        for &leaf in &near.leaves {
            let n = &self.nodes[leaf as usize];
            if box_distance2(&n.bounds, p) < r2 && self.leaf_distance2(p, n) < r2 {
                *hint = leaf;
                return true;
            }
        }
        false
    }

    /// Branch and bound over the nodes nearer `p` than √`bound`, the nearer child first: `visit`
    /// sees each leaf reached with the squared distance to its nearest triangle, may lower the
    /// bound, and ends the search by answering true (then so does this).
    fn search(&self, p: Vec3, bound: &mut f32, mut visit: impl FnMut(usize, f32, &mut f32) -> bool) -> bool {
        if self.nodes.is_empty() {
            return false;
        }
        let box_d2 = |b: &Aabb| box_distance2(b, p);
        let mut stack = Stack::new(0);
        while let Some(i) = stack.pop() {
            let n = &self.nodes[i];
            if box_d2(&n.bounds) >= *bound {
                continue;
            }
            if Self::is_leaf(n) {
                if visit(i, self.leaf_distance2(p, n), bound) {
                    return true;
                }
            } else {
                // Nearer child last, so it is searched first.
                let (l, r) = (n.start as usize, n.start as usize + 1);
                let (dl, dr) = (box_d2(&self.nodes[l].bounds), box_d2(&self.nodes[r].bounds));
                let (far, near) = if dl < dr { (r, l) } else { (l, r) };
                stack.push(far);
                stack.push(near);
            }
        }
        false
    }

    /// Whether `p` is inside the surface (winding number over ½). A first look takes clusters as
    /// dipoles nearer in ([`QUICK_FAR`] radii), which costs fewer exact triangles; only when it
    /// comes out within [`QUICK_MARGIN`] of ½ is the number taken again at [`FAR`]. `budget` is
    /// the exact triangles left to the caller's whole task (see [`TriangleTree::winding_number`]).
    pub fn encloses(&self, p: Vec3, budget: &mut usize) -> bool {
        let w = self.winding_number_at(p, QUICK_FAR, budget);
        if (w - 0.5).abs() > QUICK_MARGIN {
            return w > 0.5;
        }
        self.winding_number_at(p, FAR, budget) > 0.5
    }

    /// Generalised winding number of the surface around `p` (≈1 inside a closed surface, ≈0
    /// outside), with far clusters as dipoles.
    pub fn winding_number(&self, p: Vec3) -> f64 {
        let mut unlimited = usize::MAX;
        self.winding_number_at(p, FAR, &mut unlimited)
    }

    /// [`TriangleTree::winding_number`] with clusters `far` radii away taken as dipoles, and at
    /// most `budget` triangles counted exactly (taken off it): past it every cluster is its
    /// dipole, so a task of many queries on a degenerate soup (every cluster near every point)
    /// stays bounded as a whole, not only per query.
    fn winding_number_at(&self, p: Vec3, far_radii: f64, budget: &mut usize) -> f64 {
        if self.nodes.is_empty() {
            return 0.0;
        }
        let q = p.as_dvec3();
        let (mut w, mut angles) = (0.0, SolidAngles::default());
        let mut exact = 0usize;
        let mut stack = Stack::new(0);
        while let Some(i) = stack.pop() {
            let n = &self.nodes[i];
            let d = n.centre - q;
            let r2 = d.length_squared();
            // Past the budget of exact triangles (a degenerate soup where every cluster is
            // near), every cluster counts as its dipole: the cost stays bounded.
            let far = r2 > far_radii * far_radii * n.radius * n.radius || exact >= EXACT_BUDGET.min(*budget);
            if far && r2 > 0.0 {
                w += n.area.dot(d) / (r2 * r2.sqrt());
            } else if Self::is_leaf(n) {
                angles.add_four(p, &self.packs[n.pack as usize]);
                exact += n.count as usize;
            } else {
                stack.push(n.start as usize);
                stack.push(n.start as usize + 1);
            }
        }
        *budget -= exact.min(*budget);
        (w + angles.total()) / (4.0 * std::f64::consts::PI)
    }
}

/// A triangle while the tree is built: its index, centroid and box.
struct Item {
    t: u32,
    centroid: Vec3,
    bounds: Aabb,
}

/// A node over `items[start..start + count]` with its bounds (its dipole comes later, from
/// [`TriangleTree::dipoles`]).
fn node_over(items: &[Item], start: usize, count: usize) -> Node {
    let bounds = items[start..start + count].iter().fold(Aabb::EMPTY, |b, it| b.union(&it.bounds));
    let (area, centre, radius) = (DVec3::ZERO, DVec3::ZERO, 0.0);
    Node { bounds, start: start as u32, count: count as u32, area, centre, radius, pack: u32::MAX }
}

/// Squared distance from `p` to the box `b` (0 inside it).
fn box_distance2(b: &Aabb, p: Vec3) -> f32 {
    (b.min - p).max(p - b.max).max(Vec3::ZERO).length_squared()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::{box_mesh, closest_on_triangle, subdivide, winding_number};

    fn sphere(level: usize) -> (Vec<Vec3>, Vec<[u32; 3]>) {
        let (mut p, mut t) = box_mesh(Vec3::splat(-1.0), Vec3::ONE);
        for _ in 0..level {
            (p, t) = subdivide(&p, &t);
        }
        (p.iter().map(|v| v.normalize()).collect(), t)
    }

    #[test]
    fn distances_match_the_brute_force_answer() {
        let (p, t) = sphere(3);
        let tree = TriangleTree::new(&p, &t);
        for q in [Vec3::new(0.0, 0.0, 3.0), Vec3::new(0.2, -0.1, 0.3), Vec3::new(-2.0, 1.0, 0.5), Vec3::ZERO] {
            let brute = t
                .iter()
                .map(|tri| {
                    let [a, b, c] = tri.map(|i| p[i as usize]);
                    closest_on_triangle(q, a, b, c).distance(q)
                })
                .fold(f32::INFINITY, f32::min);
            assert!((tree.distance(q) - brute).abs() < 1e-6, "{q}: {} vs {brute}", tree.distance(q));
        }
    }

    #[test]
    fn the_fast_winding_number_tells_inside_from_outside_like_the_exact_one() {
        let (p, t) = sphere(3);
        let tree = TriangleTree::new(&p, &t);
        for q in [
            Vec3::ZERO,
            Vec3::new(0.5, 0.3, -0.2),
            Vec3::new(0.0, 0.0, 0.95),
            Vec3::new(1.5, 0.0, 0.0),
            Vec3::splat(3.0),
        ] {
            let (fast, exact) = (tree.winding_number(q), winding_number(q, &p, &t));
            assert!((fast - exact).abs() < 0.05, "{q}: fast {fast} exact {exact}");
            assert_eq!(fast > 0.5, exact > 0.5, "{q}");
        }
        assert!((tree.winding_number(Vec3::ZERO) - 1.0).abs() < 0.05, "{}", tree.winding_number(Vec3::ZERO));
    }

    #[test]
    fn nearness_and_inside_answer_as_distance_and_the_exact_winding_number_do() {
        let (p, t) = sphere(3);
        let tree = TriangleTree::new(&p, &t);
        // Points on rays out of the centre, from deep inside to well outside, some a hair off
        // the surface (where the quick look is least sure).
        for k in 0..200 {
            let dir = Vec3::new((k as f32 * 0.7).sin(), (k as f32 * 1.3).cos(), (k as f32 * 0.37).sin()).normalize();
            let q = dir * (0.2 + 0.01 * k as f32);
            let d = tree.distance(q);
            for r in [0.01, 0.05, 0.3] {
                assert_eq!(tree.within(q, r), d < r, "{q} at {d} within {r}");
            }
            assert_eq!(tree.encloses(q, &mut { usize::MAX }), winding_number(q, &p, &t) > 0.5, "{q}");
        }
        // A box subdivided into long flat faces (where dipoles are least like their triangles),
        // sampled just inside and outside its faces, edges and corners.
        let (bp, bt) = box_mesh(Vec3::ZERO, Vec3::new(2.0, 0.5, 1.0));
        let (bp, bt) = subdivide(&bp, &bt);
        let (bp, bt) = subdivide(&bp, &bt);
        let boxed = TriangleTree::new(&bp, &bt);
        for k in 0..2000 {
            let f = |m: f32| ((k as f32 * m).sin() * 0.5 + 0.5) * 1.2 - 0.1;
            let q = Vec3::new(f(0.731) * 2.0, f(1.173) * 0.5, f(0.377));
            assert_eq!(boxed.encloses(q, &mut { usize::MAX }), winding_number(q, &bp, &bt) > 0.5, "{q}");
        }
        assert!(!TriangleTree::new(&[], &[]).within(Vec3::ZERO, 1.0));
    }

    #[test]
    fn a_task_s_budget_of_exact_triangles_bounds_its_inside_tests() {
        let (p, t) = sphere(3);
        let tree = TriangleTree::new(&p, &t);
        // Points just off the surface ask for many exact triangles each; 100 in all are allowed.
        let mut budget = 100;
        for k in 0..50 {
            let q = Vec3::new((k as f32 * 0.7).sin(), (k as f32 * 1.3).cos(), 0.3).normalize() * 1.02;
            assert!(!tree.encloses(q, &mut budget), "{q} is outside");
        }
        assert_eq!(budget, 0, "the budget is spent, not overdrawn");
        // Past it every cluster is a dipole: rough near the surface, still right far from it.
        assert!(!tree.encloses(Vec3::splat(3.0), &mut budget));
        assert_eq!(budget, 0);
    }

    #[test]
    fn an_empty_surface_is_far_and_never_around() {
        let tree = TriangleTree::new(&[], &[]);
        assert_eq!(tree.distance(Vec3::ZERO), f32::INFINITY);
        assert_eq!(tree.winding_number(Vec3::ZERO), 0.0);
    }
}
