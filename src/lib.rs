//! vibrobed: event-driven molecular dynamics of inelastic, rotating hard disks in a vertically
//! vibrated container (Huang et al.), exact collision by collision.
#![warn(missing_docs)]

pub mod math;
pub mod physics;
pub mod predict;
pub mod scene;
