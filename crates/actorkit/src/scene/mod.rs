//! Scenes: actors on path points (paper §4.2.2) on one timeline, props, cameras, labels; the
//! schedule of each actor and the time–position report.

pub mod animate;
mod cycle;
pub mod format;
pub mod legged;
pub mod live;
pub mod path;
pub mod props;
pub mod report;
pub mod schedule;
pub mod segment;
pub mod sight;
mod speeds;
pub mod stage;
pub mod state;
