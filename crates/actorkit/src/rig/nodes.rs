//! The tree as naming sees it (design step 5): each joint's node, the body plan, the names,
//! kinds and sides given, and the name-reading helpers the biped and many-legged namings share.

use super::anatomy::{JointKind, Side};
use glam::Vec3;

/// What naming needs to know of one joint of the tree.
#[derive(Debug, Clone)]
pub struct Node {
    pub parent: Option<usize>,
    pub part_name: String,
    /// Where the joint is (the root: its part's centre).
    pub joint: Vec3,
    pub centre: Vec3,
    /// Lowest point of the part.
    pub low: f32,
    /// Length of the part from its joint to its far end.
    pub length: f32,
    /// Centre of the accessories riding on this part, if any (eyes, glasses).
    pub accessories: Option<Vec3>,
    /// The kind this part must take (a piece cut from a whole-limb chunk), if any.
    pub kind: Option<JointKind>,
    /// A plate rather than a rod (its middle extent near its largest, its smallest far less):
    /// a wing, not an arm.
    pub flat: bool,
}

/// How many legs carry the body.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum BodyPlan {
    Biped,
    Quadruped,
    Hexapod,
    Octopod,
    /// Another number of legs.
    Multiped,
    #[default]
    None,
}

impl BodyPlan {
    pub fn of_legs(n: usize) -> BodyPlan {
        match n {
            0 => BodyPlan::None,
            2 => BodyPlan::Biped,
            4 => BodyPlan::Quadruped,
            6 => BodyPlan::Hexapod,
            8 => BodyPlan::Octopod,
            _ => BodyPlan::Multiped,
        }
    }
    pub fn as_str(self) -> &'static str {
        match self {
            BodyPlan::Biped => "biped",
            BodyPlan::Quadruped => "quadruped",
            BodyPlan::Hexapod => "hexapod",
            BodyPlan::Octopod => "octopod",
            BodyPlan::Multiped => "multiped",
            BodyPlan::None => "none",
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Naming {
    pub kinds: Vec<JointKind>,
    pub sides: Vec<Side>,
    pub names: Vec<String>,
    pub humanoid: bool,
    pub plan: BodyPlan,
    /// Each leg's nodes, from the body down to the foot.
    pub legs: Vec<Vec<usize>>,
    /// Forward direction found (snapped to ±X/±Z) and the cue that gave it.
    pub facing: Option<(Vec3, String)>,
}

/// Side named by a part name, from its words: "Bein1Li" → Li, "upper_arm_L" → L, "LeftFoot" → Left.
pub fn side_from_name(name: &str) -> Option<Side> {
    let mut words: Vec<String> = Vec::new();
    let mut cur = String::new();
    let mut prev: Option<char> = None;
    for c in name.chars() {
        let split = match prev {
            None => false,
            Some(p) => {
                !c.is_alphanumeric()
                    || (c.is_uppercase() && p.is_lowercase())
                    || (c.is_ascii_digit() != p.is_ascii_digit())
            }
        };
        if split && !cur.is_empty() {
            words.push(std::mem::take(&mut cur));
        }
        if c.is_alphanumeric() {
            cur.push(c);
        }
        prev = Some(c);
    }
    if !cur.is_empty() {
        words.push(cur);
    }
    let mut found = None;
    for w in &words {
        let s = match w.to_lowercase().as_str() {
            "l" | "le" | "li" | "left" | "links" | "lft" => Some(Side::Left),
            "r" | "ri" | "re" | "right" | "rechts" | "rt" | "rgt" => Some(Side::Right),
            _ => None,
        };
        if let Some(s) = s {
            if found.is_some_and(|f| f != s) {
                return None; // contradictory words: no hint
            }
            found = Some(s);
        }
    }
    found
}

/// Makes a joint name from a part name: lower case, words joined by '_'.
pub fn slug(name: &str) -> String {
    let mut s = String::new();
    for c in name.trim().chars() {
        if c.is_alphanumeric() {
            s.extend(c.to_lowercase());
        } else if !s.ends_with('_') && !s.is_empty() {
            s.push('_');
        }
    }
    let s = s.trim_end_matches('_').to_string();
    if s.is_empty() {
        "part".into()
    } else {
        s
    }
}

pub(super) fn children(nodes: &[Node], i: usize) -> Vec<usize> {
    (0..nodes.len()).filter(|&j| nodes[j].parent == Some(i)).collect()
}

pub(super) fn subtree(nodes: &[Node], i: usize) -> Vec<usize> {
    let mut out = vec![i];
    let mut k = 0;
    while k < out.len() {
        out.extend(children(nodes, out[k]));
        k += 1;
    }
    out
}
