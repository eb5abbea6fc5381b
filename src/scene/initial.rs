//! The initial state of a scene's disks: positions, velocities and spins at t = 0.
//!
//! Lab frame, SI units: x = 0 at the left wall, z = 0 at the plate surface (the plate's mean
//! height; at t = 0 the plate is there), the lid at z = `height_d`·d. Everything random comes
//! from one `Pcg64` seeded with `scene.seed`: positions first (for `Random`), then velocities.

use super::model::{Bottom, InitialVelocities, Placement, Scene};
use crate::math::{Real, Vec2};
use crate::predict::profile::{Profile, SquareWave};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

/// One disk at t = 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InitialDisk {
    /// Centre in metres (lab frame, see the module doc).
    pub position: Vec2,
    /// Velocity in m/s.
    pub velocity: Vec2,
    /// Angular velocity in rad/s, counter-clockwise.
    pub spin: Real,
}

/// Clearance, in d, between the hexagonal lattice and the bottom-left walls.
pub const LATTICE_GAP_D: Real = 1e-3;

/// Largest area fraction N π d²/4 / (W H) that `Placement::Random` accepts: random sequential
/// addition jams near 0.547 in 2D and slows down long before.
pub const RANDOM_MAX_AREA_FRACTION: Real = 0.5;

/// Close packing of disks, π/(2√3) rounded as in the scene format.
pub const CLOSE_PACKING: Real = 0.9069;

/// Failed random trials in a row after which random sequential addition gives up.
const MAX_TRIALS_PER_DISK: u64 = 2_000_000;

/// The structured bottom of `scene` in diameters (None for a flat or periodic bottom).
pub fn profile_d(scene: &Scene) -> Option<Profile> {
    match scene.bottom {
        Bottom::Structured { period_d, bump_d, height_d, offset_d, .. } => Some(Profile::new(
            SquareWave { period: period_d, bump: bump_d, height: height_d, offset: offset_d },
            scene.container.width_d,
        )),
        Bottom::Flat | Bottom::Periodic => None,
    }
}

/// Whether a disk centred at (x, z) (in d, at t = 0) overlaps the scene's structured bottom.
pub(crate) fn blocked_by(profile: &Option<Profile>) -> impl Fn(Real, Real) -> bool + '_ {
    move |x, z| profile.as_ref().is_some_and(|p| p.overlap(x, z, 0.5) > 0.0)
}

/// Why a scene's disks could not all be placed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unplaced {
    /// Random sequential addition gave up after placing this many disks.
    Random(usize),
    /// The hexagonal lattice holds only this many disks in the container.
    Hexagonal(usize),
}

/// The disks of a validated scene at t = 0 (deterministic for a given seed).
///
/// Panics only if the scene did not pass validation (validation places them with [`place`]).
pub fn initial_disks(scene: &Scene) -> Vec<InitialDisk> {
    place(scene).unwrap_or_else(|unplaced| panic!("{unplaced:?}: the scene was not validated"))
}

/// The disks of a scene at t = 0, or why they do not fit: validation's check that the disks fit
/// runs this once and keeps the result for the run plan.
pub fn place(scene: &Scene) -> Result<Vec<InitialDisk>, Unplaced> {
    let d = scene.disks.diameter_m;
    let (w, h) = (scene.container.width_d, scene.container.height_d);
    let mut rng = Pcg64::seed_from_u64(scene.seed);
    let velocities = scene.disks.velocities;
    let profile = profile_d(scene);
    let blocked = blocked_by(&profile);
    let generated = |sites: Vec<(Real, Real)>, rng: &mut Pcg64| -> Vec<InitialDisk> {
        let mut disks: Vec<InitialDisk> = sites
            .into_iter()
            .map(|(x, z)| InitialDisk { position: Vec2::new(x * d, z * d), velocity: Vec2::zeros(), spin: 0.0 })
            .collect();
        if let InitialVelocities::RandomDirection(speed) = velocities {
            for disk in &mut disks {
                let angle = rng.random::<Real>() * std::f64::consts::TAU;
                disk.velocity = Vec2::new(speed * angle.cos(), speed * angle.sin());
            }
        }
        disks
    };
    match &scene.disks.placement {
        Placement::Random => {
            let mut sites = random_sites(w, h, scene.disks.count, &blocked, &mut rng).map_err(Unplaced::Random)?;
            // Number the disks row by row (rows one diameter high), so that neighbours in space
            // are near in memory: the engine's partner scans then hit the cache.
            sites.sort_by(|a, b| a.1.floor().total_cmp(&b.1.floor()).then(a.0.total_cmp(&b.0)));
            Ok(generated(sites, &mut rng))
        }
        Placement::Hexagonal(phi) => {
            let sites = hexagonal_sites(w, h, *phi, scene.disks.count, &blocked);
            if sites.len() < scene.disks.count {
                return Err(Unplaced::Hexagonal(sites.len()));
            }
            Ok(generated(sites, &mut rng))
        }
        Placement::List(list) => Ok(list
            .iter()
            .map(|s| InitialDisk {
                position: Vec2::new(s.x_d * d, s.z_d * d),
                velocity: Vec2::new(s.vx_m_s, s.vz_m_s),
                spin: s.spin_rad_s,
            })
            .collect()),
    }
}

/// Up to `count` sites (in d) of a triangular lattice with spacing a = sqrt(0.9069/φ) d (times
/// 1 + 1e-9, so that close-packed neighbours do not touch), filled row by row from the bottom
/// left, the first row at z = r + gap and x = r + gap, odd rows shifted by a/2; sites where
/// `blocked` (a structured bottom) are skipped.
pub(crate) fn hexagonal_sites(
    width_d: Real,
    height_d: Real,
    phi: Real,
    count: usize,
    blocked: &dyn Fn(Real, Real) -> bool,
) -> Vec<(Real, Real)> {
    let a = (CLOSE_PACKING / phi).sqrt() * (1.0 + 1e-9);
    let row = a * 3f64.sqrt() / 2.0;
    let low = 0.5 + LATTICE_GAP_D;
    let (x_max, z_max) = (width_d - 0.5, height_d - 0.5);
    let mut sites = Vec::with_capacity(count.min(1 << 20));
    let mut k = 0usize;
    while sites.len() < count {
        let z = low + k as Real * row;
        if z > z_max {
            break;
        }
        let mut x = low + if k % 2 == 1 { a / 2.0 } else { 0.0 };
        while x <= x_max && sites.len() < count {
            if !blocked(x, z) {
                sites.push((x, z));
            }
            x += a;
        }
        k += 1;
    }
    sites
}

/// `count` non-overlapping sites (in d) drawn uniformly in the container by random sequential
/// addition, using a grid of 1 d cells for the overlap test. `Err(placed)` if a disk could not
/// be placed after [`MAX_TRIALS_PER_DISK`] trials. Sites where `blocked` (a structured bottom)
/// are drawn again.
pub(crate) fn random_sites(
    width_d: Real,
    height_d: Real,
    count: usize,
    blocked: &dyn Fn(Real, Real) -> bool,
    rng: &mut Pcg64,
) -> Result<Vec<(Real, Real)>, usize> {
    let (span_x, span_z) = ((width_d - 1.0).max(0.0), (height_d - 1.0).max(0.0));
    let nx = (width_d.ceil() as usize).max(1);
    let nz = (height_d.ceil() as usize).max(1);
    const NONE: u32 = u32::MAX;
    let mut head = vec![NONE; nx * nz];
    let mut next: Vec<u32> = Vec::with_capacity(count);
    let mut sites: Vec<(Real, Real)> = Vec::with_capacity(count);
    let cell = |x: Real, z: Real| ((x as usize).min(nx - 1), (z as usize).min(nz - 1));
    for _ in 0..count {
        let mut trials = 0u64;
        let site = loop {
            if trials == MAX_TRIALS_PER_DISK {
                return Err(sites.len());
            }
            trials += 1;
            let x = 0.5 + rng.random::<Real>() * span_x;
            let z = 0.5 + rng.random::<Real>() * span_z;
            if blocked(x, z) {
                continue;
            }
            let (cx, cz) = cell(x, z);
            let free = (cz.saturating_sub(1)..=(cz + 1).min(nz - 1)).all(|jz| {
                (cx.saturating_sub(1)..=(cx + 1).min(nx - 1)).all(|jx| {
                    let mut k = head[jz * nx + jx];
                    while k != NONE {
                        let (ox, oz) = sites[k as usize];
                        if (ox - x).powi(2) + (oz - z).powi(2) < 1.0 {
                            return false;
                        }
                        k = next[k as usize];
                    }
                    true
                })
            });
            if free {
                break (x, z);
            }
        };
        let (cx, cz) = cell(site.0, site.1);
        next.push(head[cz * nx + cx]);
        head[cz * nx + cx] = sites.len() as u32;
        sites.push(site);
    }
    Ok(sites)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::load::PAPER_SCENE;
    use crate::scene::source::ron_options;

    fn scene(count: usize, w: Real, h: Real, placement: Placement) -> Scene {
        let mut s: Scene = ron_options().from_str(PAPER_SCENE).unwrap();
        s.disks.count = count;
        s.container.width_d = w;
        s.container.height_d = h;
        s.disks.placement = placement;
        s
    }

    fn check_valid(s: &Scene, disks: &[InitialDisk]) {
        let d = s.disks.diameter_m;
        let r = d / 2.0;
        let (w, h) = (s.container.width_d * d, s.container.height_d * d);
        for p in disks.iter().map(|k| k.position) {
            assert!(p.x >= r - 1e-15 && p.x <= w - r + 1e-15, "x {p:?}");
            assert!(p.y >= r - 1e-15 && p.y <= h - r + 1e-15, "z {p:?}");
        }
        // Overlaps through a coarse sort: disks within d in x are compared.
        let mut order: Vec<usize> = (0..disks.len()).collect();
        order.sort_by(|&a, &b| disks[a].position.x.total_cmp(&disks[b].position.x));
        for (i, &a) in order.iter().enumerate() {
            for &b in &order[i + 1..] {
                let (pa, pb) = (disks[a].position, disks[b].position);
                if pb.x - pa.x >= d {
                    break;
                }
                assert!((pa - pb).norm() >= d * (1.0 - 1e-12), "overlap {pa:?} {pb:?}");
            }
        }
    }

    #[test]
    fn paper_scene_random() {
        let s: Scene = ron_options().from_str(PAPER_SCENE).unwrap();
        let disks = initial_disks(&s);
        assert_eq!(disks.len(), 2500);
        check_valid(&s, &disks);
        assert!(disks.iter().all(|k| k.velocity == Vec2::zeros() && k.spin == 0.0));
        assert_eq!(disks, initial_disks(&s), "deterministic");
        let mut other = s.clone();
        other.seed = 2;
        assert_ne!(disks, initial_disks(&other), "the seed matters");
    }

    #[test]
    fn dense_random_is_fast_and_valid() {
        // 10^4 disks at the area-fraction limit 0.5.
        let n = 10_000;
        let side = (n as Real * std::f64::consts::PI / 4.0 / RANDOM_MAX_AREA_FRACTION).sqrt();
        let s = scene(n, side, side, Placement::Random);
        let start = std::time::Instant::now();
        let disks = initial_disks(&s);
        let elapsed = start.elapsed();
        assert_eq!(disks.len(), n);
        check_valid(&s, &disks);
        assert!(elapsed.as_secs_f64() < 5.0, "RSA took {elapsed:?}");
        eprintln!("RSA of {n} disks at 0.5: {elapsed:?}");
    }

    #[test]
    fn hexagonal_fills_rows_from_the_bottom() {
        let s = scene(100, 20.0, 20.0, Placement::Hexagonal(0.6));
        let disks = initial_disks(&s);
        assert_eq!(disks.len(), 100);
        check_valid(&s, &disks);
        let d = s.disks.diameter_m;
        let a = (CLOSE_PACKING / 0.6).sqrt() * d;
        assert!((disks[0].position - Vec2::new(0.5 + LATTICE_GAP_D, 0.5 + LATTICE_GAP_D) * d).norm() < 1e-15);
        assert!(((disks[1].position - disks[0].position).norm() - a).abs() < 1e-8 * d);
        let close = scene(50, 10.0, 10.0, Placement::Hexagonal(CLOSE_PACKING));
        check_valid(&close, &initial_disks(&close));
    }

    #[test]
    fn random_directions_have_the_speed() {
        let mut s = scene(200, 40.0, 40.0, Placement::Random);
        s.disks.velocities = InitialVelocities::RandomDirection(0.3);
        let disks = initial_disks(&s);
        assert!(disks.iter().all(|k| (k.velocity.norm() - 0.3).abs() < 1e-12));
        let mean: Vec2 = disks.iter().map(|k| k.velocity).sum::<Vec2>() / 200.0;
        assert!(mean.norm() < 0.1);
    }

    #[test]
    fn thin_boxes() {
        // One column of disks: centres on the line x = r.
        let s = scene(31, 1.0, 50.0, Placement::Random);
        let disks = initial_disks(&s);
        assert_eq!(disks.len(), 31);
        check_valid(&s, &disks);
        // Two disks cannot be placed at random in 2 d × 2 d (they only fit in opposite corners).
        let mut rng = Pcg64::seed_from_u64(3);
        assert_eq!(random_sites(2.0, 2.0, 2, &|_, _| false, &mut rng), Err(1));
    }
}
