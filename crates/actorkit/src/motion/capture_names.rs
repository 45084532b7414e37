//! What a motion capture's joint names say: the body segment a joint starts and its side, for
//! the common skeletons (CMU/ASF, Mixamo, iClone `CC_Base_*`, Biovision, 3ds Max Biped). The
//! retargeting matches joints by it; the measuring code finds a capture's legs by it.

/// A segment of the body a capture's joint starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Segment {
    Pelvis,
    Spine,
    Neck,
    Head,
    UpperArm,
    Forearm,
    Hand,
    Thigh,
    Shin,
    Foot,
    Toe,
}

/// Name words that say a segment, most specific first (`forearm` before `arm`, `upleg` before `leg`).
const WORDS: [(&str, Segment); 31] = [
    ("toe", Segment::Toe),
    ("forearm", Segment::Forearm),
    ("lowerarm", Segment::Forearm),
    ("radius", Segment::Forearm),
    ("elbow", Segment::Forearm),
    ("upperarm", Segment::UpperArm),
    ("humerus", Segment::UpperArm),
    ("uparm", Segment::UpperArm),
    ("hand", Segment::Hand),
    ("wrist", Segment::Hand),
    ("upleg", Segment::Thigh),
    ("upperleg", Segment::Thigh),
    ("thigh", Segment::Thigh),
    ("femur", Segment::Thigh),
    ("calf", Segment::Shin),
    ("shin", Segment::Shin),
    ("tibia", Segment::Shin),
    ("lowerleg", Segment::Shin),
    ("knee", Segment::Shin),
    ("foot", Segment::Foot),
    ("ankle", Segment::Foot),
    ("head", Segment::Head),
    ("neck", Segment::Neck),
    ("chest", Segment::Spine),
    ("spine", Segment::Spine),
    ("thorax", Segment::Spine),
    ("waist", Segment::Spine),
    ("pelvis", Segment::Pelvis),
    ("hips", Segment::Pelvis),
    ("leg", Segment::Shin),
    ("arm", Segment::UpperArm),
];

/// The segment and side (`Some(0)` left, `Some(1)` right) a capture's joint name says.
pub fn read_name(name: &str) -> Option<(Segment, Option<usize>)> {
    let lower = name.to_ascii_lowercase();
    let bare = lower.rsplit([':', '|']).next().unwrap_or(&lower);
    let bare = bare.strip_prefix("cc_base_").or_else(|| bare.strip_prefix("bip01")).unwrap_or(bare);
    let bare = bare.trim_start_matches([' ', '_']);
    let (side, rest) = if let Some(r) = bare.strip_prefix("left") {
        (Some(0), r)
    } else if let Some(r) = bare.strip_prefix("right") {
        (Some(1), r)
    } else if let Some(r) = bare.strip_prefix("l_").or_else(|| bare.strip_prefix("l ")) {
        (Some(0), r)
    } else if let Some(r) = bare.strip_prefix("r_").or_else(|| bare.strip_prefix("r ")) {
        (Some(1), r)
    } else if bare.len() > 3 && (bare.starts_with('l') || bare.starts_with('r')) && !bare.starts_with("leg") {
        // CMU/ASF: lfemur, rtibia, lhumerus.
        (Some(if bare.starts_with('l') { 0 } else { 1 }), &bare[1..])
    } else {
        (None, bare)
    };
    let seg = WORDS.iter().find(|(w, _)| rest.contains(w)).map(|(_, s)| *s)?;
    // A limb needs a side; the trunk has none (CMU's `lhipjoint` is a limb's root: no segment).
    match (seg, side) {
        (Segment::Pelvis | Segment::Spine | Segment::Neck | Segment::Head, _) => Some((seg, None)),
        (_, Some(s)) => Some((seg, Some(s))),
        (_, None) => None,
    }
}
