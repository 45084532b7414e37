//! Export: Rig → standard files (bytes). glTF 2.0 binary now; BVH and CSV follow with motion.

pub mod gltf;
