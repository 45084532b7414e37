//! The rig's tuned thresholds, in one table. Lengths are shares of the actor's height unless a
//! line says otherwise; each was set on the assets named beside it and checked on the whole of
//! `../shared/assets` (`make corpus`).

/// Every threshold the rig's steps use. [`TUNING`] holds the values in use.
#[derive(Debug, Clone, Copy)]
pub struct Tuning {
    // Step 1: per part.
    /// A part flatter than this share of its width is a candidate floor (knight's FLOOR, robot_arm).
    pub scenery_flatness: f32,
    /// ...and is scenery when wider than this many times the rest of the model.
    pub scenery_width: f32,

    // Step 2: links.
    /// Two loops coincide when their centres are within this share of the larger radius (paper §2.1)...
    pub loop_match_radius: f32,
    /// ...plus this share of the height (loops of a few vertices on a large model)...
    pub loop_match_slack: f32,
    /// ...and their radii differ by less than this ratio (smaller / larger).
    pub loop_match_ratio: f32,
    /// Parts up to this far apart still meet (models with small gaps between chunks).
    pub contact_reach: f32,
    /// A sample within this of the closest approach is in the contact region.
    pub contact_tolerance: f32,
    /// Surface samples are this far apart (the spacing grows past `sample_budget`).
    pub sample_spacing: f32,
    /// At most this many samples per part (a fixed budget, whatever the part's area).
    pub sample_budget: usize,
    /// A part is elongated (has ends where joints sit) when its length is this many times its width.
    pub elongated: f32,
    /// Strength of a coinciding-loop link: above any contact's (at most 2).
    pub boundary_strength: f32,
    /// A contact mid-side of an elongated part keeps this share of its strength.
    pub mid_side_strength: f32,

    // Step 3: accessories.
    /// A gap under this share of the smaller part's diagonal still counts as touching.
    pub hairline_gap: f32,
    /// A part with this share of its samples inside a larger part lies in it (eyes in a head).
    pub contained: f32,
    /// A part with this share of its samples in the contact region lies on it (glasses).
    pub covered: f32,
    /// A thin leaf: smallest extent under this share of its largest (a crest of hair).
    pub thin: f32,
    /// ...whose contact spans this share of its diagonal...
    pub thin_contact_extent: f32,
    /// ...and whose area is under this share of its host's.
    pub thin_area: f64,
    /// A small leaf pushed into its host (fangs): area under this share of the host's...
    pub detail_area: f64,
    /// ...and diagonal under this share of the host's.
    pub detail_size: f32,

    // Step 4: tree.
    /// Only parts whose centre is this near the centre of mass may be the root.
    pub root_near_mass: f32,

    // Step 5: names.
    /// A chain reaches the ground when its lowest point is this near the lowest point of all.
    pub ground_band: f32,
    /// A root child leaves sideways (an arm) when this far from the root's mid-plane.
    pub lateral: f32,
    /// An arm's upper bone is the first link at least this long.
    pub arm_long_link: f32,
    /// A leg's upper bone is the first link at least this long.
    pub leg_long_link: f32,
    /// At most this many waist pieces between the chest and the legs' fork.
    pub spine_pieces: usize,
    /// Legs reach at least this much lower than the trunk they carry.
    pub legs_lift: f32,
    /// A lateral limb is a wing, not an arm, when it is a plate: its middle extent at least this
    /// share of its largest (kenney parrot wing 0.95, a rod-like arm under 0.6)...
    pub plate_breadth: f32,
    /// ...and its smallest under this share of its middle (the parrot's wing 0.33).
    pub plate_thinness: f32,

    // Step 6: anatomy.
    /// A child bone bent less than this (degrees) says nothing about its hinge's roll.
    pub hinge_roll_min_deg: f32,
    /// An insect's or spider's leg folds in the plane of its modelled bend when it is bent more
    /// than this (degrees); straighter, it folds with the knee up.
    pub leg_bent_deg: f32,
    /// A rest angle further than this (degrees) outside its limits is warned about.
    pub rest_warning_deg: f32,
}

pub const TUNING: Tuning = Tuning {
    scenery_flatness: 0.05,
    scenery_width: 2.0,
    loop_match_radius: 0.25,
    loop_match_slack: 1e-4,
    loop_match_ratio: 0.5,
    contact_reach: 0.04,
    contact_tolerance: 0.01,
    sample_spacing: 1.0 / 150.0,
    sample_budget: 1000,
    elongated: 1.5,
    boundary_strength: 10.0,
    mid_side_strength: 0.1,
    hairline_gap: 0.02,
    contained: 0.8,
    covered: 0.5,
    thin: 0.25,
    thin_contact_extent: 0.6,
    thin_area: 0.7,
    detail_area: 0.35,
    detail_size: 0.75,
    root_near_mass: 0.25,
    ground_band: 0.08,
    lateral: 0.06,
    arm_long_link: 0.1,
    leg_long_link: 0.12,
    spine_pieces: 4,
    legs_lift: 0.01,
    plate_breadth: 0.7,
    plate_thinness: 0.45,
    hinge_roll_min_deg: 15.0,
    leg_bent_deg: 15.0,
    rest_warning_deg: 0.5,
};
