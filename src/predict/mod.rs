//! Predictors: pure functions giving the time until a contact or crossing, in relative
//! coordinates, or `None` if it never happens (within the horizon, where one is given).
//!
//! One file per pair kind. Event sources choose the arguments; no one else solves roots.

pub mod cell_crossing;
pub mod disk_corner;
pub mod disk_disk;
pub mod disk_face;
pub mod disk_line;
pub mod disk_plate;
pub mod disk_rider;
pub mod profile;
pub mod quadratic;
pub mod roots;
