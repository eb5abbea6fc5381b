//! The collision model of MODEL.md, shared by the event-driven and time-driven schemes: the
//! restitution laws, the collision operators, the plate's motion and its contact prediction, and the one dispatch that
//! turns a scene's effects into concrete types for either scheme (`effects`).

pub mod boundary;
pub mod collide;
pub mod drive;
pub mod effects;
pub mod energy;
pub mod restitution;
pub mod surfaces;
pub mod tangential;
