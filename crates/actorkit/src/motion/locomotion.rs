//! The locomotion numbers, in one home: the schedule, the bodies and live control all read them,
//! and the studio gets them from the core (`actorkit-wasm`'s `locomotion()`), so a speed means the
//! same everywhere. Speeds are for the reference leg and scale with [`froude_scale`].

/// The leg length (hip to sole, m) the speeds below are for: a 1.7 m adult's.
pub const REFERENCE_LEG: f32 = 0.9;

/// Speeds scale by dynamic similarity: equal Froude numbers v²/(g·leg) make v grow with √leg.
pub fn froude_scale(leg_length: f32) -> f32 {
    (leg_length / REFERENCE_LEG).sqrt()
}

/// How fast an actor speeds up setting off and slows down stopping (m/s²): about what a person does.
pub const ACCEL: f32 = 3.0;

/// A schedule's ramp may be steeper than [`ACCEL`] so that it cruises at most this many times its
/// average (a short sprint from standing starts harder than a stroll).
pub const CRUISE_OVER_AVERAGE: f32 = 1.15;

/// Path speeds (reference leg, m/s): walking covers `WALK`, running `RUN`; between them a
/// schedule reports a blend.
pub const WALK: [f32; 2] = [0.3, 1.7];
pub const RUN: [f32; 2] = [2.4, 6.5];
/// Above this speed (reference leg, m/s) a body along a path takes the running stride.
pub const RUN_STRIDE_ABOVE: f32 = 1.9;

/// Corners of a path turn at most this fast (degrees per second): walking, running.
pub const PATH_TURN_DEG_S: [f32; 2] = [120.0, 90.0];

/// Live control: the controller's fixed step (Hz).
pub const LIVE_HZ: f32 = 120.0;
/// Live control: normal walking and running speeds (reference leg, m/s).
pub const LIVE_SPEEDS: [f32; 2] = [1.2, 3.2];
/// Live control: speed-up / slow-down multiply the pace by this, between `LIVE_PACE`.
pub const LIVE_PACE_STEP: f32 = 1.15;
pub const LIVE_PACE: [f32; 2] = [0.5, 1.4];
/// Live control: turning rates (degrees per second), standing or walking, and running.
pub const LIVE_TURN_DEG_S: [f32; 2] = [90.0, 60.0];
/// Live control: how long a jump lasts (s).
pub const LIVE_JUMP_S: f32 = 1.2;

/// A foot is on the ground (a stance, for the bake's holding and for the measurements) when its
/// lowest sole point is within this height of the ground (m, reference leg)...
pub const STANCE_HEIGHT: f32 = 0.02;
/// ...and a swinging foot is lifted this much above that (m, reference leg).
pub const SWING_CLEARANCE: f32 = 0.005;

/// Heights near the ground shrink with legs shorter than the reference leg (a figurine's 2 cm is
/// a person's 10) and stay as they are for longer legs.
pub fn ground_scale(leg_length: f32) -> f32 {
    if leg_length > 0.0 && leg_length.is_finite() {
        (leg_length / REFERENCE_LEG).min(1.0)
    } else {
        1.0
    }
}

/// [`STANCE_HEIGHT`] for legs `leg_length` long.
pub fn stance_height(leg_length: f32) -> f32 {
    STANCE_HEIGHT * ground_scale(leg_length)
}

/// How high a swinging foot's lowest point is lifted for legs `leg_length` long: just clear of
/// the stance threshold.
pub fn swing_clearance(leg_length: f32) -> f32 {
    (STANCE_HEIGHT + SWING_CLEARANCE) * ground_scale(leg_length)
}

/// Walking and running speed ranges (m/s) for legs `leg_length` long.
pub fn speed_ranges(leg_length: f32) -> ([f32; 2], [f32; 2]) {
    let s = froude_scale(leg_length);
    (WALK.map(|v| v * s), RUN.map(|v| v * s))
}

/// Every number above as JSON, for the studio.
pub fn to_json() -> serde_json::Value {
    serde_json::json!({
        "reference_leg_m": REFERENCE_LEG,
        "accel_mps2": ACCEL,
        "walk_mps": WALK,
        "run_mps": RUN,
        "run_stride_above_mps": RUN_STRIDE_ABOVE,
        "path_turn_deg_s": PATH_TURN_DEG_S,
        "live_hz": LIVE_HZ,
        "live_speeds_mps": LIVE_SPEEDS,
        "live_pace": LIVE_PACE,
        "live_turn_deg_s": LIVE_TURN_DEG_S,
        "longest_seconds": crate::clip::MAX_FRAMES as f32 / 30.0,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn speeds_scale_with_the_root_of_the_leg() {
        assert_eq!(froude_scale(REFERENCE_LEG), 1.0);
        let (w, r) = speed_ranges(4.0 * REFERENCE_LEG);
        assert_eq!(w, [0.6, 3.4]);
        assert_eq!(r, [4.8, 13.0]);
        assert!(WALK[1] < RUN_STRIDE_ABOVE && RUN_STRIDE_ABOVE < RUN[0]);
    }
}
