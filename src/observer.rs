//! What a simulation (either scheme) tells the outside world: every collision (an outcome record) and every frame.
//! Observers only read; they never change the simulation.

use crate::math::{Real, Vec2};

/// What a disk collided with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CollisionKind {
    /// Disks i and j (i's prediction triggered the collision).
    Pair(usize, usize),
    /// A disk and the left wall.
    LeftWall(usize),
    /// A disk and the right wall.
    RightWall(usize),
    /// A disk and the bottom.
    Bottom(usize),
    /// A disk and the lid.
    Lid(usize),
}

/// One collision as it happened.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CollisionEvent {
    /// Simulated time in s.
    pub time: Real,
    /// Who collided.
    pub kind: CollisionKind,
    /// Normal approach speed before the collision, in m/s.
    pub normal_speed: Real,
    /// Energy dissipated, in J.
    pub dissipated: Real,
    /// Work done by the moving container, in J.
    pub work: Real,
}

/// The state of every disk at one exact time.
#[derive(Debug, Clone, Copy)]
pub struct Frame<'a> {
    /// Simulated time in s.
    pub time: Real,
    /// Height of the plate above its mean position, in m.
    pub plate_height: Real,
    /// Vertical velocity of the plate, in m/s.
    pub plate_velocity: Real,
    /// Centre of each disk (lab frame), in m.
    pub positions: &'a [Vec2],
    /// Velocity of each disk, in m/s.
    pub velocities: &'a [Vec2],
    /// Spin of each disk, in rad/s.
    pub spins: &'a [Real],
}

impl Frame<'_> {
    /// Copies the disks' positions, velocities and spins into buffers an observer keeps (their
    /// allocations reused).
    pub fn copy_disks_into(&self, positions: &mut Vec<Vec2>, velocities: &mut Vec<Vec2>, spins: &mut Vec<Real>) {
        positions.clear();
        positions.extend_from_slice(self.positions);
        velocities.clear();
        velocities.extend_from_slice(self.velocities);
        spins.clear();
        spins.extend_from_slice(self.spins);
    }
}

/// Receives collisions and frames; both default to doing nothing.
pub trait Observer {
    /// Called after each collision.
    fn collision(&mut self, _event: &CollisionEvent) {}
    /// Called at each sample time.
    fn frame(&mut self, _frame: &Frame<'_>) {}
    /// Called when a disk resting on the bottom leaves it (at `time`, in s).
    fn takeoff(&mut self, _disk: usize, _time: Real) {}
}

/// An observer that ignores everything.
pub struct Silent;

impl Observer for Silent {}

/// Two observers fed the same collisions and frames, in order.
pub struct Tee<'a, A: Observer + ?Sized, B: Observer + ?Sized>(pub &'a mut A, pub &'a mut B);

impl<A: Observer + ?Sized, B: Observer + ?Sized> Observer for Tee<'_, A, B> {
    fn collision(&mut self, event: &CollisionEvent) {
        self.0.collision(event);
        self.1.collision(event);
    }
    fn frame(&mut self, frame: &Frame<'_>) {
        self.0.frame(frame);
        self.1.frame(frame);
    }
    fn takeoff(&mut self, disk: usize, time: Real) {
        self.0.takeoff(disk, time);
        self.1.takeoff(disk, time);
    }
}
