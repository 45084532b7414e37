//! actorkit core: virtual actors from chunked surface models.
//!
//! Pure data in, data out: no file system, no clock. Stages (see ARCHITECTURE.md):
//! [`import`] bytes → [`Model`]; [`rig`] Model → [`Rig`]; [`export`] Rig → glTF bytes.

pub mod clip;
pub mod error;
pub mod export;
pub mod four;
pub mod geom;
pub mod import;
pub mod mannequin;
pub mod model;
pub mod motion;
pub mod playback;
pub mod pose;
pub mod project;
pub mod rig;
pub mod scene;
pub mod spatial;

pub use error::{Error, Result};
pub use glam;
pub use model::{Model, Part};
pub use rig::{Rig, RigOptions};
