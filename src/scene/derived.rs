//! Quantities that follow from a scene: plate amplitude and speed, v0, layer depth, takeoff
//! phase, times and frame count. Shown by `vibrobed check` and copied into outputs.

use super::model::{Drive, Placement, Scene};
use std::f64::consts::PI;

/// Derived quantities of a scene (SI unless the name says `_d`, in disk diameters).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Derived {
    /// Number of disks (the list's length for `List`).
    pub disk_count: usize,
    /// Angular frequency ω = 2π f in rad/s (0 for a fixed container).
    pub omega_rad_s: f64,
    /// Plate amplitude A = Γ g / ω² in metres (0 for a fixed container).
    pub amplitude_m: f64,
    /// Plate amplitude in d.
    pub amplitude_d: f64,
    /// Peak plate speed A ω in m/s.
    pub peak_plate_speed_m_s: f64,
    /// v0 = sqrt(g d) in m/s, where the restitution law of eq. 2 changes form (MODEL.md).
    pub v0_m_s: f64,
    /// Layer depth H = N d / W, in d: the number of rows of disks side by side (square rows,
    /// one per d of height) that N disks would fill across the container's width.
    pub layer_depth_d: f64,
    /// Area fraction of the disks in the container, N π d²/4 / (W H).
    pub area_fraction: f64,
    /// Phase ω t at which the layer leaves the plate, arcsin(1/Γ) in rad; None when Γ ≤ 1
    /// (the plate never accelerates down faster than g) or for a fixed container.
    pub takeoff_phase_rad: Option<f64>,
    /// The takeoff phase as a multiple of π.
    pub takeoff_phase_pi: Option<f64>,
    /// One drive cycle, 1/f (or `period_s` of a fixed drive), in seconds.
    pub period_s: f64,
    /// One sampling period, `period_cycles` drive cycles, in seconds.
    pub sampling_period_s: f64,
    /// Simulated time before sampling starts, in seconds.
    pub transient_s: f64,
    /// Total simulated time, transient plus sampled cycles, in seconds.
    pub total_time_s: f64,
    /// Time between frames: one sampling period over `frames_per_period`, in seconds.
    pub frame_spacing_s: f64,
    /// Frames taken: `frames_per_period` per sampling period over the sampled cycles,
    /// floor(cycles · frames_per_period / period_cycles).
    pub frames: u64,
}

impl Derived {
    /// Computes the derived quantities of a (validated) scene.
    pub fn of(scene: &Scene) -> Derived {
        let d = scene.disks.diameter_m;
        let g = scene.gravity_m_s2;
        let n = match &scene.disks.placement {
            Placement::List(list) => list.len(),
            _ => scene.disks.count,
        };
        let (w, h) = (scene.container.width_d, scene.container.height_d);
        let (period_s, omega, amplitude, takeoff) = match scene.drive {
            Drive::Sine { frequency_hz, gamma } => {
                let omega = 2.0 * PI * frequency_hz;
                let takeoff = (gamma > 1.0).then(|| (1.0 / gamma).asin());
                (1.0 / frequency_hz, omega, gamma * g / (omega * omega), takeoff)
            }
            Drive::Fixed { period_s } => (period_s, 0.0, 0.0, None),
        };
        let sampling = &scene.sampling;
        let frames =
            (scene.run.cycles * f64::from(sampling.frames_per_period) / f64::from(sampling.period_cycles)).floor();
        Derived {
            disk_count: n,
            omega_rad_s: omega,
            amplitude_m: amplitude,
            amplitude_d: amplitude / d,
            peak_plate_speed_m_s: amplitude * omega,
            v0_m_s: (g * d).sqrt(),
            layer_depth_d: n as f64 / w,
            area_fraction: n as f64 * PI / 4.0 / (w * h),
            takeoff_phase_rad: takeoff,
            takeoff_phase_pi: takeoff.map(|p| p / PI),
            period_s,
            sampling_period_s: period_s * f64::from(sampling.period_cycles),
            transient_s: scene.run.transient_cycles * period_s,
            total_time_s: (scene.run.transient_cycles + scene.run.cycles) * period_s,
            frame_spacing_s: period_s * f64::from(sampling.period_cycles) / f64::from(sampling.frames_per_period),
            frames: if frames.is_finite() && frames > 0.0 { frames as u64 } else { 0 },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::load::PAPER_SCENE;
    use crate::scene::source::ron_options;

    #[test]
    fn paper_values() {
        let s: Scene = ron_options().from_str(PAPER_SCENE).unwrap();
        let x = Derived::of(&s);
        // MODEL.md: f = 20 Hz, Γ = 4: A = 8.28 d, A ω = 0.312 m/s, v0 = 0.0542 m/s.
        assert!((x.amplitude_d - 8.28).abs() < 0.005, "{}", x.amplitude_d);
        assert!((x.peak_plate_speed_m_s - 0.312).abs() < 0.0005);
        assert!((x.v0_m_s - 0.0542).abs() < 0.0001);
        assert_eq!(x.layer_depth_d, 12.5);
        assert!((x.takeoff_phase_pi.unwrap() - (0.25f64).asin() / PI).abs() < 1e-15);
        assert_eq!(x.period_s, 0.05);
        assert!((x.total_time_s - 11.0).abs() < 1e-12);
        assert_eq!(x.frames, 5000);
        let mut fixed = s.clone();
        fixed.drive = Drive::Fixed { period_s: 0.1 };
        let y = Derived::of(&fixed);
        assert_eq!((y.amplitude_m, y.peak_plate_speed_m_s, y.takeoff_phase_rad), (0.0, 0.0, None));
    }
}
