//! Output files for people and tools. Nothing in the library depends on this module.
//!
//! [`output`] writes files whole or not at all, through symbolic links, and to standard
//! output, FIFOs and devices without replacing them.
//!
//! `mcap` (feature `mcap`) writes simulations as MCAP files that open in Foxglove: JSON
//! channels with JSON schemas for the state, contact forces and inputs, and the Foxglove
//! well-known `foxglove.FrameTransforms` (`/tf`) and `foxglove.SceneUpdate` (`/scene`) so the
//! bicycle animates in the 3D panel.

#[cfg(feature = "mcap")]
#[cfg_attr(docsrs, doc(cfg(feature = "mcap")))]
pub mod mcap;
pub mod output;
