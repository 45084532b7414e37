//! What a capture's skeleton says when its names do not (issue #14: joints named `j12`, or in a
//! language the name table does not know): the segments found by the hierarchy and the rest
//! pose's geometry. The legs are the two chains that reach lowest, apart above the knees; the
//! spine is the chain that climbs highest from the root, its top the head; the arms are the
//! chains off the spine, one each side, that end farthest from where they leave it. In a limb, the thigh and shin (upper arm
//! and forearm) are the two consecutive bones longest together — a short hip or collarbone bone
//! before them, a foot and toes (a hand and fingers) after. The side comes from where the feet
//! point: the actor's left is up × forward, +X when it faces +Z (Y up, as BVH files are).

use super::capture_names::{read_name, Segment};
use crate::import::motion::Motion;
use glam::Vec3;

/// A segment and side (`Some(0)` left, `Some(1)` right) for each joint, as `read_name` gives.
pub type Labels = Vec<Option<(Segment, Option<usize>)>>;

/// A capture's skeleton at rest: each joint's parent, world position and end point (its End
/// Site, for a leaf that has one).
pub struct Rest<'a> {
    pub names: &'a [String],
    pub parent: &'a [Option<usize>],
    pub at: &'a [Vec3],
    pub end: &'a [Option<Vec3>],
}

/// The joints' labels by name when the names give both legs (thigh, shin, foot a side), else
/// by the skeleton's shape (when that finds two legs).
pub fn labels(rest: &Rest) -> Labels {
    let by_name: Labels = rest.names.iter().map(|n| read_name(n)).collect();
    if has_legs(&by_name) {
        return by_name;
    }
    let by_shape = by_shape(rest);
    if has_legs(&by_shape) {
        by_shape
    } else {
        by_name
    }
}

/// [`labels`] of a capture, its skeleton as it stands in its first frame (a BVH's offsets alone
/// need not be a pose: exporters may leave their rest rotations out of them), else at bind.
pub fn labels_of_motion(m: &Motion) -> Labels {
    in_first_frame(m, labels)
}

/// [`by_shape`] of a capture, as [`labels_of_motion`] stands it.
pub fn shape_of_motion(m: &Motion) -> Labels {
    in_first_frame(m, by_shape)
}

/// `read` of the capture's skeleton in its first frame: joints where they stand, each end turned
/// with its joint.
fn in_first_frame(m: &Motion, read: fn(&Rest) -> Labels) -> Labels {
    let (Some(at), Some(rot)) = (m.world.first(), m.rot.first()) else {
        return read(&Rest { names: &m.names, parent: &m.parent, at: &m.bind, end: &m.end });
    };
    let end: Vec<Option<Vec3>> =
        (0..m.names.len()).map(|j| Some(at[j] + rot[j] * (m.end.get(j).copied().flatten()? - m.bind[j]))).collect();
    read(&Rest { names: &m.names, parent: &m.parent, at, end: &end })
}

fn has_legs(l: &Labels) -> bool {
    let has = |seg: Segment, side: usize| l.iter().any(|x| *x == Some((seg, Some(side))));
    (0..2).all(|s| has(Segment::Thigh, s) && has(Segment::Shin, s) && has(Segment::Foot, s))
}

/// Labels from the skeleton's shape alone (the names unread).
pub fn by_shape(rest: &Rest) -> Labels {
    let n = rest.parent.len();
    let mut labels: Labels = vec![None; n];
    let Some(s) = Shape::new(rest) else { return labels };
    let root = 0;
    let Some(legs) = s.legs(root) else { return labels };
    // Forward: where the feet point (foot to its end); the left is up × forward.
    let forward = legs.iter().map(|l| s.reach(l[l.len() - 1]) - rest.at[l[l.len() - 1]]).sum::<Vec3>();
    let forward = Vec3::new(forward.x, 0.0, forward.z).try_normalize().unwrap_or(Vec3::Z);
    let left = Vec3::Y.cross(forward);
    let side = |chain: &[usize]| {
        let mean = chain.iter().map(|&j| rest.at[j]).sum::<Vec3>() / chain.len() as f32;
        usize::from((mean - rest.at[root]).dot(left) < 0.0)
    };
    let sides = [side(&legs[0]), side(&legs[1])];
    if sides[0] == sides[1] {
        return labels;
    }
    labels[root] = Some((Segment::Pelvis, None));
    for (chain, side) in legs.iter().zip(sides) {
        s.label_limb(chain, &[Segment::Thigh, Segment::Shin, Segment::Foot, Segment::Toe], side, &mut labels);
    }
    let spine = s.spine(root, &legs);
    let arms = s.arms(&spine, left);
    for (side, chain) in arms.iter().enumerate() {
        if let Some(chain) = chain {
            s.label_limb(chain, &[Segment::UpperArm, Segment::Forearm, Segment::Hand], side, &mut labels);
        }
    }
    // Up the spine: spine joints to the chest (where the arms part), then the neck, and the
    // head: the first joint past the neck where the skull's parts branch (jaw, eyes), else the top.
    let chest = arms.iter().flatten().filter_map(|a| spine.iter().position(|&j| Some(j) == rest.parent[a[0]])).max();
    let chest = chest.unwrap_or(spine.len().saturating_sub(3));
    let Some(top) = spine.len().checked_sub(1) else { return labels };
    let head = (chest + 2..spine.len()).find(|&k| s.children[spine[k]].len() > 1).unwrap_or(top);
    for (k, &j) in spine.iter().enumerate().take(head + 1) {
        labels[j] = Some(if k == head {
            (Segment::Head, None)
        } else if k <= chest {
            (Segment::Spine, None)
        } else {
            (Segment::Neck, None)
        });
    }
    labels
}

/// The skeleton's children, and each subtree's lowest and highest leaf (by where its bone ends).
struct Shape<'a> {
    rest: &'a Rest<'a>,
    children: Vec<Vec<usize>>,
    lowest: Vec<usize>,
    highest: Vec<usize>,
}

impl<'a> Shape<'a> {
    /// `None` unless joint 0 is the only root and parents come before their children (as a
    /// BVH lists them): then every subtree's answers come in one pass, children first.
    fn new(rest: &'a Rest<'a>) -> Option<Self> {
        let n = rest.parent.len();
        let mut children = vec![Vec::new(); n];
        for (j, p) in rest.parent.iter().enumerate() {
            match *p {
                Some(p) if p < j => children[p].push(j),
                None if j == 0 => {}
                _ => return None,
            }
        }
        let mut s = Shape { rest, children, lowest: (0..n).collect(), highest: (0..n).collect() };
        for j in (0..n).rev() {
            for k in 0..s.children[j].len() {
                let c = s.children[j][k];
                let (lo, hi) = (s.lowest[c], s.highest[c]);
                if k == 0 || s.reach(lo).y < s.reach(s.lowest[j]).y {
                    s.lowest[j] = lo;
                }
                if k == 0 || s.reach(hi).y > s.reach(s.highest[j]).y {
                    s.highest[j] = hi;
                }
            }
        }
        Some(s)
    }

    /// Where a joint's bone ends: its End Site, else its first child, else itself.
    fn reach(&self, j: usize) -> Vec3 {
        self.rest.end[j].or_else(|| self.children[j].first().map(|&c| self.rest.at[c])).unwrap_or(self.rest.at[j])
    }

    fn low(&self, j: usize) -> f32 {
        self.reach(self.lowest[j]).y
    }

    /// Joints from `from` (exclusive) down to `leaf`.
    fn path(&self, from: usize, leaf: usize) -> Vec<usize> {
        let mut path = vec![leaf];
        let mut j = leaf;
        while let Some(p) = self.rest.parent[j].filter(|&p| p != from) {
            path.push(p);
            j = p;
        }
        path.reverse();
        path
    }

    /// The two legs: from the root down to where two branches both reach the ground (within a
    /// tenth of the height they part at), the chains down each to its lowest leaf.
    fn legs(&self, root: usize) -> Option<[Vec<usize>; 2]> {
        let ground = self.low(root);
        let mut at = root;
        loop {
            let height = self.rest.at[at].y - ground;
            let mut down: Vec<usize> =
                self.children[at].iter().copied().filter(|&c| self.low(c) - ground <= 0.1 * height).collect();
            down.sort_by(|&a, &b| self.low(a).total_cmp(&self.low(b)));
            match down.as_slice() {
                [only] => at = *only,
                [a, b, ..] if height > 0.0 => {
                    return Some([self.path(at, self.lowest[*a]), self.path(at, self.lowest[*b])]);
                }
                _ => return None,
            }
        }
    }

    /// From the root up: at each joint the child (not a leg) whose subtree climbs highest, to a
    /// leaf (the head).
    fn spine(&self, root: usize, legs: &[Vec<usize>; 2]) -> Vec<usize> {
        let high = |j: usize| self.reach(self.highest[j]).y;
        let in_leg = self.members(legs.iter().flatten());
        let mut path = Vec::new();
        let mut at = root;
        while let Some(&up) =
            self.children[at].iter().filter(|&&c| !in_leg[c]).max_by(|&&a, &&b| high(a).total_cmp(&high(b)))
        {
            path.push(up);
            at = up;
        }
        path
    }

    /// The arms, left and right: off the spine, on each side, the chain down to the leaf that
    /// lies farthest from where it leaves the spine (a hand's fingers, in any pose; twist bones
    /// and collarbones end nearer).
    fn arms(&self, spine: &[usize], left: Vec3) -> [Option<Vec<usize>>; 2] {
        let mut arms = [None, None];
        let Some(&base) = spine.first() else { return arms };
        let mut best = [0.0f32; 2];
        let on_spine = self.members(spine.iter());
        for &j in spine {
            for &c in self.children[j].iter().filter(|&&c| !on_spine[c]) {
                let s = usize::from((self.rest.at[c] - self.rest.at[base]).dot(left) < 0.0);
                let mut stack = vec![c];
                while let Some(k) = stack.pop() {
                    stack.extend(&self.children[k]);
                    let far = self.reach(k).distance(self.rest.at[j]);
                    if self.children[k].is_empty() && far > best[s] {
                        best[s] = far;
                        arms[s] = Some(self.path(j, k));
                    }
                }
            }
        }
        arms
    }

    /// Which joints are among `joints`.
    fn members<'j>(&self, joints: impl Iterator<Item = &'j usize>) -> Vec<bool> {
        let mut is = vec![false; self.children.len()];
        joints.for_each(|&j| is[j] = true);
        is
    }

    /// Labels a limb's chain: the two consecutive bones longest together start `segments[0]`
    /// and `[1]`, the joints after them the rest in order.
    fn label_limb(&self, chain: &[usize], segments: &[Segment], side: usize, labels: &mut Labels) {
        // A bone ends at the next joint of the chain (not a twist bone beside it), the last at its end.
        let length = |k: usize| {
            let end = chain.get(k + 1).map_or_else(|| self.reach(chain[k]), |&n| self.rest.at[n]);
            end.distance(self.rest.at[chain[k]])
        };
        let pair = |k: usize| length(k) + length(k + 1);
        let Some(k) = (0..chain.len().saturating_sub(1)).max_by(|&a, &b| pair(a).total_cmp(&pair(b))) else {
            return;
        };
        for (seg, &j) in segments.iter().zip(&chain[k..]) {
            labels[j] = Some((*seg, Some(side)));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use Segment::*;

    /// A skeleton named j0, j1, … standing in a T-pose facing +Z (its left at +X), turned by
    /// `turn` about Y: (parents, positions, end points).
    fn skeleton(turn: f32) -> (Vec<Option<usize>>, Vec<Vec3>, Vec<Option<Vec3>>) {
        let mut parent = vec![None, Some(0), Some(1), Some(2), Some(3)];
        let mut at = vec![Vec3::new(0.0, 1.0, 0.0), Vec3::new(0.0, 1.2, 0.0), Vec3::new(0.0, 1.4, 0.0)];
        at.extend([Vec3::new(0.0, 1.55, 0.0), Vec3::new(0.0, 1.65, 0.0)]);
        let mut end = vec![None, None, None, None, Some(Vec3::new(0.0, 1.85, 0.0))];
        for x in [1.0f32, -1.0] {
            // Collarbone, upper arm, forearm, hand off the chest.
            let arm = at.len();
            parent.extend([Some(2), Some(arm), Some(arm + 1), Some(arm + 2)]);
            at.extend([0.05, 0.15, 0.45, 0.7].map(|d| Vec3::new(x * d, 1.5, 0.0)));
            end.extend([None, None, None, Some(Vec3::new(x * 0.85, 1.5, 0.0))]);
            // Thigh, shin, foot, toe off the hips.
            let leg = at.len();
            parent.extend([Some(0), Some(leg), Some(leg + 1), Some(leg + 2)]);
            at.extend([(0.95, 0.0), (0.5, 0.0), (0.08, 0.0), (0.02, 0.12)].map(|(y, z)| Vec3::new(x * 0.1, y, z)));
            end.extend([None, None, None, Some(Vec3::new(x * 0.1, 0.02, 0.2))]);
        }
        let q = glam::Quat::from_rotation_y(turn);
        (parent, at.into_iter().map(|p| q * p).collect(), end.into_iter().map(|e| e.map(|p| q * p)).collect())
    }

    #[test]
    fn a_skeleton_named_nothing_is_read_by_its_shape_whichever_way_it_faces() {
        for turn in [0.0, std::f32::consts::PI, 1.0] {
            let (parent, at, end) = skeleton(turn);
            let names: Vec<String> = (0..parent.len()).map(|i| format!("j{i}")).collect();
            let l = labels(&Rest { names: &names, parent: &parent, at: &at, end: &end });
            let trunk = [Some((Pelvis, None)), Some((Spine, None)), Some((Spine, None)), Some((Neck, None))];
            assert_eq!(&l[..4], &trunk, "turned {turn}");
            assert_eq!(l[4], Some((Head, None)));
            // The +X side is the left whichever way the skeleton is turned (its feet say where
            // it faces): the collarbone is no segment, the hip's first bone the thigh.
            let left = [None, Some((UpperArm, Some(0))), Some((Forearm, Some(0))), Some((Hand, Some(0)))];
            assert_eq!(&l[5..9], &left, "turned {turn}");
            let leg = [Some((Thigh, Some(0))), Some((Shin, Some(0))), Some((Foot, Some(0))), Some((Toe, Some(0)))];
            assert_eq!(&l[9..13], &leg, "turned {turn}");
            assert_eq!(l[15], Some((Forearm, Some(1))));
            assert_eq!(l[18], Some((Shin, Some(1))));
        }
        // Names that say the legs win over the shape.
        let (parent, at, end) = skeleton(0.0);
        let mut names: Vec<String> = (0..parent.len()).map(|i| format!("j{i}")).collect();
        for (i, n) in [
            (9, "LeftUpLeg"),
            (10, "LeftLeg"),
            (11, "LeftFoot"),
            (17, "RightUpLeg"),
            (18, "RightLeg"),
            (19, "RightFoot"),
        ] {
            names[i] = n.into();
        }
        let l = labels(&Rest { names: &names, parent: &parent, at: &at, end: &end });
        assert_eq!(l[9], Some((Thigh, Some(0))));
        assert_eq!(l[5], None, "by name only");
        // A skeleton with one leg: none found by shape.
        let one = &parent[..13];
        let l = by_shape(&Rest { names: &names[..13], parent: one, at: &at[..13], end: &end[..13] });
        assert!(l.iter().all(|x| x.is_none()), "{l:?}");
    }
}
