//! Export: Rig (+ baked clips) → standard files: glTF 2.0 binary, BVH; objects → 3DS.

pub mod bvh;
pub mod gltf;
pub mod tds;
