//! Skin weights: which joints move each vertex, and by how much. A part moved by one joint is
//! rigid (weight 1 on it). The pieces of a whole-limb chunk cut at inferred joints (`infer`)
//! blend over a band around each cut: across cut k the distal share rises smoothly from 0 to 1
//! within `BAND` of the joint, measured along the bone that ends there, and a vertex's weights
//! are the products along the limb (hip: 1 − s₁, knee: s₁(1 − s₂), ankle: s₁s₂). The weights
//! depend on the position only, so the two copies of a cut vertex (one in each piece) move
//! together and the limb bends without a crack (linear blend skinning, at most 4 influences).

use super::{FoundBy, Rig};
use glam::Vec3;

/// Half-width of the blend band around an inferred joint, as a share of the shorter of the two
/// bones that meet there (wide enough for a smooth knee, narrow enough that bands never meet).
const BAND: f32 = 0.4;

/// Up to four (joint, weight) pairs per vertex; unused slots have weight 0. Weights sum to 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Influence {
    pub joints: [u16; 4],
    pub weights: [f32; 4],
}

impl Influence {
    pub fn rigid(joint: usize) -> Influence {
        Influence { joints: [joint as u16, 0, 0, 0], weights: [1.0, 0.0, 0.0, 0.0] }
    }
}

/// One seam of a limb: the inferred joint's position, the bone direction into it, the band.
struct Seam {
    at: Vec3,
    axis: Vec3,
    band: f32,
}

impl Seam {
    /// The distal share at `v`: 0 well before the joint, 1 well past it, smooth between.
    fn share(&self, v: Vec3) -> f32 {
        let x = (((v - self.at).dot(self.axis) + self.band) / (2.0 * self.band)).clamp(0.0, 1.0);
        x * x * (3.0 - 2.0 * x)
    }
}

/// The limb a joint belongs to when its chunk was cut: the joints from the chunk's own joint down
/// through the inferred ones, in order. Empty for a joint of an uncut chunk.
fn limb(rig: &Rig, joint: usize) -> Vec<usize> {
    let joints = &rig.skeleton.joints;
    let inferred = |j: usize| joints[j].found_by == FoundBy::Inferred;
    let mut top = joint;
    while inferred(top) {
        match joints[top].parent {
            Some(p) => top = p,
            None => break,
        }
    }
    let mut chain = vec![top];
    while let Some(next) = (0..joints.len()).find(|&k| joints[k].parent == Some(*chain.last().unwrap()) && inferred(k))
    {
        chain.push(next);
    }
    if chain.len() < 2 {
        Vec::new()
    } else {
        chain
    }
}

/// Weights for every vertex of `part`, or None when the part is rigid (one joint, or none).
pub fn part_weights(rig: &Rig, part: usize) -> Option<Vec<Influence>> {
    let joint = rig.parts.get(part)?.joint?;
    let chain = limb(rig, joint);
    if chain.is_empty() || rig.parts[part].role != super::Role::Body {
        return None;
    }
    let joints = &rig.skeleton.joints;
    let pos = |k: usize| joints[chain[k]].position;
    let seams: Vec<Seam> = (1..chain.len())
        .map(|k| {
            let before = pos(k).distance(pos(k - 1));
            let after = if k + 1 < chain.len() {
                pos(k + 1).distance(pos(k))
            } else {
                joints[chain[k]].end.map(|e| e.distance(pos(k))).unwrap_or(before)
            };
            Seam {
                at: pos(k),
                axis: (pos(k) - pos(k - 1)).normalize_or_zero(),
                band: BAND * before.min(after).max(1e-9),
            }
        })
        .collect();
    let weights = rig.model.parts[part]
        .positions
        .iter()
        .map(|&v| {
            // Weight of chain joint k: the product of the distal shares up to it, times the
            // proximal share of the next seam.
            let s: Vec<f32> = seams.iter().map(|x| x.share(v)).collect();
            let mut w: Vec<(f32, usize)> = Vec::with_capacity(chain.len());
            let mut reach = 1.0;
            for k in 0..chain.len() {
                let next = s.get(k).copied().unwrap_or(0.0);
                w.push((reach * (1.0 - next), chain[k]));
                reach *= next;
            }
            w.sort_by(|a, b| b.0.total_cmp(&a.0));
            w.truncate(4);
            let total: f32 = w.iter().map(|x| x.0).sum();
            let mut out = Influence { joints: [0; 4], weights: [0.0; 4] };
            for (i, (wt, j)) in w.into_iter().enumerate() {
                let wt = if total > 0.0 {
                    wt / total
                } else if i == 0 {
                    1.0
                } else {
                    0.0
                };
                // An unused slot names joint 0 (glTF: a zero weight's joint index must be 0).
                out.joints[i] = if wt > 0.0 { j as u16 } else { 0 };
                out.weights[i] = wt;
            }
            out
        })
        .collect();
    Some(weights)
}
