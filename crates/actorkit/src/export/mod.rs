//! Export: Rig (+ baked clips) → standard files: glTF 2.0 binary, BVH.

pub mod bvh;
pub mod gltf;
