//! Time until a disk touches a horizontal surface oscillating sinusoidally (the plate from
//! above, the lid from below), by a root finder that cannot skip the earliest root.

use crate::math::Real;

/// A horizontal surface at height `level + amplitude · sin(omega · τ + phase)`, τ from now.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OscillatingSurface {
    /// Mean height in metres.
    pub level: Real,
    /// Amplitude A in metres (≥ 0).
    pub amplitude: Real,
    /// Angular frequency ω in rad/s.
    pub omega: Real,
    /// Phase ω t_now (reduced modulo 2π by the caller), in rad.
    pub phase: Real,
}

/// A disk's vertical motion from now: centre height z(τ) = z + vz τ − ½ g τ².
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VerticalMotion {
    /// Height of the centre in metres.
    pub z: Real,
    /// Vertical velocity in m/s.
    pub vz: Real,
    /// Gravity g ≥ 0 in m/s².
    pub g: Real,
}

/// Earliest τ in [0, horizon] at which the disk (radius `radius`, above the surface) touches
/// it while approaching, or None. Placeholder: see the issue; replaced by the guaranteed finder.
pub fn time_to_surface_from_above(
    _surface: &OscillatingSurface,
    _disk: &VerticalMotion,
    _radius: Real,
    _horizon: Real,
) -> Option<Real> {
    None
}

/// Earliest τ in [0, horizon] at which the disk (below the surface, e.g. under the lid)
/// touches it while approaching, or None.
pub fn time_to_surface_from_below(
    _surface: &OscillatingSurface,
    _disk: &VerticalMotion,
    _radius: Real,
    _horizon: Real,
) -> Option<Real> {
    None
}
