//! Contacts that persist through an instant: a cluster of touching bodies settled at once by
//! the perfectly plastic simultaneous impact (frictionless normal impulses λ ≥ 0 at every
//! contact, after which no contact approaches, and no impulse where a contact separates).
//!
//! Why: a collapse that reaches one instant (a disk hit again at the instant of its previous
//! collision while still touching that partner) is the limit in which the disks of a cluster
//! move together; resolving it pair by pair would trade the last bits of their velocities
//! for ever. The plastic impulses are the minimum of the cluster's kinetic energy (relative to
//! the surfaces that bound it) over the velocities no contact approaches with: a convex
//! problem, solved here by symmetric projected Gauss–Seidel on the impulses.

use crate::math::{Real, Vec2};
use nalgebra::{DMatrix, DVector};

/// Gauss–Seidel sweeps (forward and back) at most.
const MAX_SWEEPS: u32 = 20_000;
/// Sweeps between two direct solves of the links that carry an impulse.
const SWEEPS_PER_SOLVE: u32 = 8;
/// Links with an impulse that a direct solve takes at most (its cost grows as their cube).
const MAX_DIRECT: usize = 600;
/// Direct solves in a row, each after an impulse reached zero, before the sweeps go on.
const MAX_BLOCKED: usize = 16;
/// Rounds of iterative refinement of one direct solve.
const REFINEMENTS: usize = 3;

/// How near to no approach a settled cluster must come.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// A normal speed counted as zero: the round-off of the cluster's speeds.
    pub speed: Real,
    /// An overlap counted as none: the round-off of the cluster's positions.
    pub depth: Real,
    /// The contact distance of two disks (their diameter).
    pub sigma: Real,
}

/// The deepest overlap two free disks touching at contact distance `sigma` reach if left
/// alone, closing at `approach` (> 0) with relative velocity `relative`: their relative motion
/// is straight, so the centres come within σ √(1 − (approach/|relative|)²) before separating.
pub fn grazing_depth(approach: Real, relative: Vec2, sigma: Real) -> Real {
    let sine = (approach / relative.norm()).min(1.0);
    sigma * sine * sine / (1.0 + (1.0 - sine * sine).sqrt())
}

/// One body of a cluster.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Body {
    /// A disk in free flight: both velocity components respond.
    Free {
        /// Its mass, in kg.
        mass: Real,
        /// Its velocity now, in m/s.
        velocity: Vec2,
    },
    /// A stack of resting disks: it slides as one along x; its vertical velocity is the
    /// bottom's, which absorbs every vertical impulse.
    Slider {
        /// The mass of its disks, in kg.
        mass: Real,
        /// Its sliding velocity and the bottom's vertical velocity now, in m/s.
        velocity: Vec2,
    },
    /// A surface of the container (wall, bottom, lid, a piece of the structure) or anything
    /// else that moves as prescribed whatever it meets.
    Fixed {
        /// Its velocity now, in m/s.
        velocity: Vec2,
    },
}

impl Body {
    /// Its velocity (a slider's: its sliding speed and the bottom's vertical speed).
    pub fn velocity(&self) -> Vec2 {
        match *self {
            Body::Free { velocity, .. } | Body::Slider { velocity, .. } | Body::Fixed { velocity } => velocity,
        }
    }

    /// Its kinetic energy in the motion the impulses can change (a slider's sliding only; a
    /// fixed body has none to change).
    pub fn kinetic_energy(&self) -> Real {
        match *self {
            Body::Free { mass, velocity } => 0.5 * mass * velocity.norm_squared(),
            Body::Slider { mass, velocity } => 0.5 * mass * velocity.x * velocity.x,
            Body::Fixed { .. } => 0.0,
        }
    }

    /// The velocity change along `n` per unit impulse along `m` (its inverse mass along `n`
    /// when `m` is `n`).
    fn inverse_mass(&self, n: Vec2, m: Vec2) -> Real {
        match *self {
            Body::Free { mass, .. } => n.dot(&m) / mass,
            Body::Slider { mass, .. } => n.x * m.x / mass,
            Body::Fixed { .. } => 0.0,
        }
    }

    /// Receives the impulse `p`.
    fn receive(&mut self, p: Vec2) {
        match self {
            Body::Free { mass, velocity } => *velocity += p / *mass,
            Body::Slider { mass, velocity } => velocity.x += p.x / *mass,
            Body::Fixed { .. } => {}
        }
    }
}

/// A contact between bodies `a` and `b`; `normal` is the unit vector from `a` towards `b`
/// (it approaches while `(v_b − v_a)·normal < 0`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Link {
    /// The body the normal points away from.
    pub a: usize,
    /// The body the normal points towards.
    pub b: usize,
    /// Unit normal, from `a` to `b`.
    pub normal: Vec2,
}

/// What settling a cluster did.
#[derive(Debug, Clone, PartialEq)]
pub struct Settled {
    /// The impulse at each link (≥ 0, along its normal on `b`).
    pub impulses: Vec<Real>,
    /// Sweeps taken.
    pub sweeps: u32,
    /// Whether every link ended within the tolerance (not approaching; separating only
    /// where its impulse is zero). Otherwise the sweep limit was reached.
    pub converged: bool,
}

/// Relative normal velocity of `link` (negative: approaching).
fn normal_speed(bodies: &[Body], link: &Link) -> Real {
    (bodies[link.b].velocity() - bodies[link.a].velocity()).dot(&link.normal)
}

/// Whether `link`, at normal speed `u`, approaches to working precision: faster than the
/// round-off of the speeds, and, between two free disks, not so nearly tangentially that left
/// alone they would overlap by less than the round-off of the positions (a row of disks
/// filling a slot between parallel faces, its contacts tilted by 1e-7 as the disks slide past
/// each other vertically, closes so at 1e-10 m/s; holding it would take impulses 1e5 times the
/// disks' momentum, and the contacts turn away within 1e-8 s).
fn approaching(bodies: &[Body], link: &Link, u: Real, tolerance: Tolerance) -> bool {
    if u >= -tolerance.speed {
        return false;
    }
    let (Body::Free { velocity: va, .. }, Body::Free { velocity: vb, .. }) = (bodies[link.a], bodies[link.b]) else {
        return true;
    };
    grazing_depth(-u, vb - va, tolerance.sigma) > tolerance.depth
}

/// Settles `bodies` through `links` (in the order given, which should follow the cluster's
/// growth so that a sweep carries an impact along it): afterwards no link approaches (see
/// [`approaching`]) and a link with an impulse separates no faster than `tolerance.speed`.
/// Gauss–Seidel sweeps find the links that carry impulses; a direct solve of those every few
/// sweeps finishes.
pub fn settle(bodies: &mut [Body], links: &[Link], tolerance: Tolerance) -> Settled {
    let effective: Vec<Real> = links
        .iter()
        .map(|l| {
            let k = bodies[l.a].inverse_mass(l.normal, l.normal) + bodies[l.b].inverse_mass(l.normal, l.normal);
            if k > 0.0 { 1.0 / k } else { 0.0 }
        })
        .collect();
    let mut impulses = vec![0.0; links.len()];
    let update = |bodies: &mut [Body], impulses: &mut [Real], k: usize| {
        let link = &links[k];
        let change = (impulses[k] - effective[k] * target_speed(bodies, link, tolerance)).max(0.0) - impulses[k];
        if change != 0.0 {
            impulses[k] += change;
            bodies[link.b].receive(link.normal * change);
            bodies[link.a].receive(-link.normal * change);
        }
    };
    let within = |bodies: &[Body], impulses: &[Real]| {
        links
            .iter()
            .zip(impulses)
            .zip(&effective)
            .all(|((link, &impulse), &m)| m == 0.0 || link_within(bodies, link, impulse, tolerance))
    };
    for sweep in 1..=MAX_SWEEPS {
        for k in 0..links.len() {
            update(bodies, &mut impulses, k);
        }
        for k in (0..links.len()).rev() {
            update(bodies, &mut impulses, k);
        }
        let mut done = within(bodies, &impulses);
        if !done && sweep % SWEEPS_PER_SOLVE == 0 {
            let mut direct = Direct::Blocked;
            for _ in 0..MAX_BLOCKED {
                direct = solve_active(bodies, links, &mut impulses, tolerance);
                if direct != Direct::Blocked {
                    break;
                }
            }
            match direct {
                Direct::Stuck => return Settled { impulses, sweeps: sweep, converged: false },
                Direct::Solved => done = within(bodies, &impulses),
                Direct::Blocked | Direct::Skipped => {}
            }
        }
        if done {
            align_with_surfaces(bodies, links, &mut impulses);
            return Settled { impulses, sweeps: sweep, converged: true };
        }
    }
    Settled { impulses, sweeps: MAX_SWEEPS, converged: false }
}

/// What a direct solve of the active links achieved.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Direct {
    /// Every active link is within the tolerance.
    Solved,
    /// An impulse reached zero on the way: the active set changes, the sweeps go on.
    Blocked,
    /// The active links cannot be brought within the tolerance in double precision (a disk
    /// wedged in a slot whose walls are parallel to ~1e-7: the impulses that would hold it
    /// exceed its momentum by as much); sweeps cannot do better either.
    Stuck,
    /// Too many active links for a direct solve.
    Skipped,
}

/// The direct step that Gauss–Seidel alone takes thousands of sweeps for when heavy sliders
/// and light disks alternate: the links that now carry an impulse (the active set) are made
/// exactly non-approaching at once, by solving D Δλ = −u for them (D: the Delassus matrix of
/// those links, u: their normal speeds; D may be singular where contacts are redundant, so
/// through its SVD, least squares), with iterative refinement. An impulse that the step would
/// make negative stops it at that bound; that link leaves the active set.
fn solve_active(bodies: &mut [Body], links: &[Link], impulses: &mut [Real], tolerance: Tolerance) -> Direct {
    let active: Vec<usize> = (0..links.len()).filter(|&k| impulses[k] > 0.0).collect();
    let n = active.len();
    if n == 0 || n > MAX_DIRECT {
        return Direct::Skipped;
    }
    // For each body, the active links that touch it and the sign of their impulse on it.
    let mut touching: Vec<Vec<(usize, Real)>> = vec![Vec::new(); bodies.len()];
    for (row, &k) in active.iter().enumerate() {
        touching[links[k].a].push((row, -1.0));
        touching[links[k].b].push((row, 1.0));
    }
    let mut delassus = DMatrix::<Real>::zeros(n, n);
    for (body, sides) in bodies.iter().zip(&touching) {
        for &(r, sr) in sides {
            for &(c, sc) in sides {
                delassus[(r, c)] += sr * sc * body.inverse_mass(links[active[r]].normal, links[active[c]].normal);
            }
        }
    }
    let svd = delassus.svd(true, true);
    let cutoff = 1e3 * Real::EPSILON * svd.singular_values.max();
    for _ in 0..REFINEMENTS {
        if active_within(bodies, links, impulses, &active, tolerance) {
            return Direct::Solved;
        }
        let speeds = DVector::from_iterator(n, active.iter().map(|&k| -target_speed(bodies, &links[k], tolerance)));
        let Ok(step) = svd.solve(&speeds, cutoff) else { return Direct::Stuck };
        // The longest step along Δλ that keeps every impulse ≥ 0.
        let (mut fraction, mut blocking) = (1.0, None);
        for (row, &k) in active.iter().enumerate() {
            if step[row] < 0.0 && impulses[k] + step[row] < 0.0 {
                let reach = impulses[k] / -step[row];
                if reach < fraction {
                    (fraction, blocking) = (reach, Some(row));
                }
            }
        }
        for (row, &k) in active.iter().enumerate() {
            let change = if Some(row) == blocking { -impulses[k] } else { (fraction * step[row]).max(-impulses[k]) };
            impulses[k] += change;
            bodies[links[k].b].receive(links[k].normal * change);
            bodies[links[k].a].receive(-links[k].normal * change);
        }
        if blocking.is_some() {
            return Direct::Blocked;
        }
    }
    if active_within(bodies, links, impulses, &active, tolerance) { Direct::Solved } else { Direct::Stuck }
}

/// The normal speed of `link` that the impulses work on: none where it closes but does not
/// approach to working precision (see [`approaching`]).
fn target_speed(bodies: &[Body], link: &Link, tolerance: Tolerance) -> Real {
    let u = normal_speed(bodies, link);
    if u < 0.0 && !approaching(bodies, link, u, tolerance) { 0.0 } else { u }
}

/// Whether `link` with `impulse` is settled: not approaching, and separating no faster than
/// the tolerance where it carries an impulse.
fn link_within(bodies: &[Body], link: &Link, impulse: Real, tolerance: Tolerance) -> bool {
    let u = normal_speed(bodies, link);
    !approaching(bodies, link, u, tolerance) && (impulse == 0.0 || u <= tolerance.speed)
}

/// Whether every active link (each carries an impulse) is settled.
fn active_within(bodies: &[Body], links: &[Link], impulses: &[Real], active: &[usize], tolerance: Tolerance) -> bool {
    active.iter().all(|&k| link_within(bodies, &links[k], impulses[k], tolerance))
}

/// Makes each contact with a fixed body at rest (a side wall) along an axis that still
/// approaches by round-off exactly non-approaching, by giving the other body that velocity
/// component (its impulse grows to match): the wall then sees exactly no approach, and the
/// contact is not found again at this instant. Not for a moving surface: one accelerating into
/// a disk at exactly its velocity would be found touching, not approaching, at once, forever.
fn align_with_surfaces(bodies: &mut [Body], links: &[Link], impulses: &mut [Real]) {
    for (link, impulse) in links.iter().zip(impulses.iter_mut()) {
        let Body::Fixed { velocity: wall } = bodies[link.a] else { continue };
        if wall != Vec2::zeros() {
            continue;
        }
        let axis = if link.normal.y == 0.0 {
            0
        } else if link.normal.x == 0.0 {
            1
        } else {
            continue;
        };
        if normal_speed(bodies, link) >= 0.0 {
            continue;
        }
        match &mut bodies[link.b] {
            Body::Free { mass, velocity } => {
                *impulse += *mass * (wall[axis] - velocity[axis]).abs();
                velocity[axis] = wall[axis];
            }
            Body::Slider { mass, velocity } if axis == 0 => {
                *impulse += *mass * (wall.x - velocity.x).abs();
                velocity.x = wall.x;
            }
            _ => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn free(vx: Real, vy: Real) -> Body {
        Body::Free { mass: 1.0, velocity: Vec2::new(vx, vy) }
    }

    /// A tolerance on speeds alone (no overlap counted as none).
    fn speeds(speed: Real) -> Tolerance {
        Tolerance { speed, depth: 0.0, sigma: 1.0 }
    }

    /// The unit vector along x.
    fn x() -> Vec2 {
        Vec2::new(1.0, 0.0)
    }

    #[test]
    fn a_row_of_touching_disks_struck_at_one_end_moves_on_as_one_body() {
        // A striker at 1 m/s and nine disks at rest, in a line: momentum shared by all ten.
        let mut bodies: Vec<Body> = std::iter::once(free(1.0, 0.0)).chain((0..9).map(|_| free(0.0, 0.0))).collect();
        let links: Vec<Link> = (0..9).map(|k| Link { a: k, b: k + 1, normal: x() }).collect();
        let settled = settle(&mut bodies, &links, speeds(1e-15));
        assert!(settled.converged, "{settled:?}");
        for body in &bodies {
            assert_relative_eq!(body.velocity().x, 0.1, max_relative = 1e-13);
        }
        // The impulse across link k carries the momentum of the disks behind it.
        for (k, impulse) in settled.impulses.iter().enumerate() {
            assert_relative_eq!(*impulse, 0.1 * (9 - k) as Real, max_relative = 1e-12);
        }
    }

    #[test]
    fn heavy_sliders_and_light_disks_in_a_row_settle_in_few_sweeps_to_the_closed_form() {
        // Sliders of 50 disk masses and single free disks alternate in a row of 40 against a
        // wall, all moving into it at 1 m/s: every body stops, and the wall takes all momentum.
        // Gauss–Seidel alone passes the impulse along the row one link per sweep, damped by
        // the mass ratio, and takes thousands of sweeps for it.
        let wall = Body::Fixed { velocity: Vec2::zeros() };
        let mut bodies = vec![wall];
        for k in 0..40 {
            let mass = if k % 2 == 0 { 50.0 } else { 1.0 };
            let velocity = Vec2::new(-1.0, 0.0);
            bodies.push(if k % 2 == 0 { Body::Slider { mass, velocity } } else { Body::Free { mass, velocity } });
        }
        let links: Vec<Link> = (0..40).map(|k| Link { a: k, b: k + 1, normal: x() }).collect();
        let settled = settle(&mut bodies, &links, speeds(1e-15));
        assert!(
            settled.converged && settled.sweeps <= 2 * SWEEPS_PER_SOLVE,
            "{:?}",
            (settled.sweeps, settled.converged)
        );
        for body in &bodies {
            assert!(body.velocity().x.abs() <= 1e-15, "{body:?}");
        }
        let total: Real = (0..40).map(|k| if k % 2 == 0 { 50.0 } else { 1.0 }).sum();
        assert_relative_eq!(settled.impulses[0], total, max_relative = 1e-13);
    }

    #[test]
    fn a_disk_wedged_between_two_walls_stops_and_one_leaving_is_untouched() {
        let wall = Body::Fixed { velocity: Vec2::zeros() };
        let mut bodies = vec![wall, free(0.3, -0.2), wall, free(0.0, 1.0), wall];
        let links = [
            Link { a: 0, b: 1, normal: x() },
            Link { a: 1, b: 2, normal: x() },
            // Disk 3 on the bottom (body 4, below it), moving up: it separates.
            Link { a: 4, b: 3, normal: Vec2::new(0.0, 1.0) },
        ];
        let settled = settle(&mut bodies, &links, speeds(1e-15));
        assert!(settled.converged);
        assert_eq!(bodies[1].velocity(), Vec2::new(0.0, -0.2), "the normal motion stops; the tangential stays");
        assert_eq!(settled.impulses[2], 0.0);
        assert_eq!(bodies[3].velocity(), Vec2::new(0.0, 1.0));
    }

    #[test]
    fn a_slider_takes_only_horizontal_impulses_and_the_bottom_carries_the_rest() {
        // A free disk falls at 45° onto a resting disk (sliding at 0.1, carried up at 0.5).
        let n = Vec2::new(1.0, -1.0).normalize();
        let mut bodies = vec![free(0.0, -1.0), Body::Slider { mass: 1.0, velocity: Vec2::new(0.1, 0.5) }];
        let links = [Link { a: 0, b: 1, normal: n }];
        let settled = settle(&mut bodies, &links, speeds(1e-15));
        assert!(settled.converged);
        assert!(normal_speed(&bodies, &links[0]).abs() < 1e-15);
        assert_eq!(bodies[1].velocity().y, 0.5);
        // Approach (1.5 − 0.1)/√2 along the normal; effective mass 1/(1 + 1/2): impulse 2/3 of it.
        let approach = (1.5 - 0.1) / Real::sqrt(2.0);
        assert_relative_eq!(settled.impulses[0], approach * 2.0 / 3.0, max_relative = 1e-14);
    }

    #[test]
    fn a_hexagonal_cluster_struck_from_two_sides_ends_with_no_contact_approaching() {
        // Seven disks of a hexagon (a centre and six around it), two of them thrown inwards.
        let mut bodies = vec![free(0.0, 0.0)];
        let mut links = Vec::new();
        let directions: Vec<Vec2> = (0..6)
            .map(|k| {
                let angle = std::f64::consts::PI / 3.0 * Real::from(k);
                Vec2::new(angle.cos(), angle.sin())
            })
            .collect();
        for (k, &u) in directions.iter().enumerate() {
            let speed = if k == 0 || k == 2 { -1.0 } else { 0.0 };
            bodies.push(free(speed * u.x, speed * u.y));
            links.push(Link { a: 0, b: k + 1, normal: u });
            let next = directions[(k + 1) % 6];
            links.push(Link { a: k + 1, b: (k + 1) % 6 + 1, normal: (next - u).normalize() });
        }
        let momentum: Vec2 = bodies.iter().map(Body::velocity).sum();
        let energy = |bodies: &[Body]| bodies.iter().map(|b| 0.5 * b.velocity().norm_squared()).sum::<Real>();
        let before = energy(&bodies);
        let settled = settle(&mut bodies, &links, speeds(1e-14));
        assert!(settled.converged, "{settled:?}");
        for link in &links {
            assert!(normal_speed(&bodies, link) >= -1e-14);
        }
        let after: Vec2 = bodies.iter().map(Body::velocity).sum();
        assert!((after - momentum).norm() < 1e-14, "free bodies only: momentum is kept");
        assert!(energy(&bodies) < before, "plastic impulses dissipate");
    }

    #[test]
    fn a_row_filling_a_slot_and_sliding_past_itself_is_not_held_by_huge_impulses() {
        // Wall, three disks, wall, touching: the middle disk slides up at 1e-3 m/s past its
        // neighbours, its contacts tilted by 1e-7, so the row closes at 1e-10 m/s against the
        // walls. Left alone the disks would overlap by 1.5e-18 m before the contacts turn away
        // (σ (u/v)²/2): below the round-off of positions, not an approach. Counted as one, the
        // plastic impact would need impulses of 1e4 times the disks' momentum.
        let sigma = 3e-4;
        let tilted = |y: Real| Vec2::new(1.0, y).normalize();
        let bodies = vec![Body::Fixed { velocity: Vec2::zeros() }, free(0.0, 0.0), free(0.0, 1e-3), free(0.0, 0.0)];
        let bodies = [bodies, vec![Body::Fixed { velocity: Vec2::zeros() }]].concat();
        let links = vec![
            Link { a: 0, b: 1, normal: x() },
            Link { a: 1, b: 2, normal: tilted(-1e-7) },
            Link { a: 2, b: 3, normal: tilted(1e-7) },
            Link { a: 3, b: 4, normal: x() },
        ];
        let depth = grazing_depth(1e-10, Vec2::new(0.0, 1e-3), sigma);
        assert_relative_eq!(depth, 0.5 * sigma * 1e-14, max_relative = 1e-9);
        let tolerance = Tolerance { speed: 16.0 * Real::EPSILON * 1e-3, depth: 1e-16, sigma };
        let mut settled_bodies = bodies.clone();
        let settled = settle(&mut settled_bodies, &links, tolerance);
        assert!(settled.converged, "{settled:?}");
        assert!(settled.impulses.iter().all(|&p| p <= 1e-9), "{:?}", settled.impulses);
        // Without the overlap allowance the row cannot be settled in double precision.
        let mut held = bodies.clone();
        let strict = settle(&mut held, &links, Tolerance { depth: 0.0, ..tolerance });
        assert!(!strict.converged, "{strict:?}");
    }
}
