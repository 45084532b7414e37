//! Motion: gaits synthesised for a rig, baked with planted feet, edited, measured.

pub mod bake;
pub mod body;
pub mod check;
pub mod edit;
pub mod gait;
pub mod locomotion;
pub mod measure;
pub mod spec;
