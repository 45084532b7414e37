//! Motion: gaits synthesised for a rig, baked with planted feet, edited, measured.

pub mod bake;
mod capture_contacts;
mod capture_ground;
pub mod capture_names;
pub mod capture_shape;
pub mod check;
pub mod curves;
pub mod edit;
pub mod footfalls;
mod footsteps;
pub mod gait;
pub mod humanoid;
pub mod legged;
pub mod locomotion;
pub mod measure;
pub mod measure_legs;
pub mod retarget;
mod root_travel;
mod shape;
pub mod spec;
mod swing;
