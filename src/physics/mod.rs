//! The collision model of MODEL.md, shared by the event-driven and time-driven schemes: the
//! restitution laws, the collision operators and the plate's motion. Knows neither scheme.

pub mod collide;
pub mod drive;
pub mod energy;
pub mod restitution;
pub mod tangential;
