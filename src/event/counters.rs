//! Counts of what the engine did, by event kind.

use serde::{Deserialize, Serialize};

/// Events processed, by kind. `total` counts every calendar entry handled.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Counters {
    /// Disk–disk collisions.
    pub disk_disk: u64,
    /// Collisions with the left or right wall.
    pub side_wall: u64,
    /// Collisions with the plate (the bottom).
    pub plate: u64,
    /// Collisions with the lid.
    pub lid: u64,
    /// Collisions with a bump's top (structured bottom; its gap floors count as `plate`).
    pub structure_top: u64,
    /// Collisions with a vertical face of the structured bottom.
    pub structure_face: u64,
    /// Collisions with a convex corner of the structured bottom.
    pub structure_corner: u64,
    /// A disk's centre moved to a neighbouring cell.
    pub cell_crossing: u64,
    /// Frames taken.
    pub sample: u64,
    /// Calendar entries found out of date when they came up (the partner had changed).
    pub stale: u64,
    /// Plans remade because they saw nothing within one drive cycle.
    pub replan: u64,
    /// Landings on the bottom slow enough to rest on it (resting contact begins).
    pub landing: u64,
    /// Slow contacts with the lid while the container pulls down faster than gravity
    /// (acceleration below −g): the disk rests against the lid (resting contact begins).
    pub lid_landing: u64,
    /// Slow landings on a resting disk from above (from below on one pressed against the lid):
    /// the disk comes to rest on it (a stack).
    pub stacking: u64,
    /// Free disks striking a resting disk from above while the container pushes up (from below
    /// while it presses the disk against the lid): the struck disk's stack stays resting and
    /// takes the horizontal part of the impulse.
    pub pressed: u64,
    /// Collisions with a surface of a disk touching another surface too (a corner), given no
    /// tangential impulse.
    pub corner: u64,
    /// Resting disks stopped sliding (slower than the resting speed on landing or at a wall).
    pub halt: u64,
    /// Resting disks leaving the bottom as its acceleration falls below −g (or the lid as it
    /// rises above −g), or sliding off the end of a bump's top fast enough to leave its corner.
    pub takeoff: u64,
    /// Disks resting on a disk that left its support, set free with it.
    pub release: u64,
    /// Predicted contacts found receding when they came up (round-off at grazing incidence);
    /// no impulse is applied.
    pub receding: u64,
    /// Every event handled.
    pub total: u64,
}

impl Counters {
    /// Collisions of every kind.
    pub fn collisions(&self) -> u64 {
        self.disk_disk
            + self.side_wall
            + self.plate
            + self.lid
            + self.structure_top
            + self.structure_face
            + self.structure_corner
    }
}
