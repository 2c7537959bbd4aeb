//! Output files for people and tools. Nothing in the library depends on this module.
//!
//! [`mcap`] (feature `mcap`) writes simulations as MCAP files that open in Foxglove: JSON
//! channels with JSON schemas for the state, contact forces and inputs, and the Foxglove
//! well-known `foxglove.FrameTransforms` (`/tf`) and `foxglove.SceneUpdate` (`/scene`) so the
//! bicycle animates in the 3D panel.

#[cfg(feature = "mcap")]
pub mod mcap;
