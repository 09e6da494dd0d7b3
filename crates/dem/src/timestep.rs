//! Time-step limits.
//!
//! - Rayleigh time (Li, Xu & Thornton 2005, Powder Technol. 160:219; Thornton 2015,
//!   *Granular Dynamics, Contact Mechanics and Particle System Simulations*, eq. 2.1):
//!   T_R = π R √(ρ/G) / (0.1631 ν + 0.8766) (s), G = E/(2(1 + ν)), the time a Rayleigh
//!   wave takes to cross a hemisphere of the smallest particle.
//! - Hertz contact time at the largest expected impact speed v (Johnson 1985, eq. 11.24;
//!   Timoshenko & Goodier): t_c = 2.868265 (m*²/(R* E*² v))^{1/5} (s), and maximum overlap
//!   δ_max = (15 m* v² / (16 E* √R*))^{2/5} (m). For the linear spring t_c = π √(m*/k).
//!
//! The stable step is `min(rayleigh_fraction · T_R, contact_fraction · t_c)`; the defaults
//! 0.2 and 1/25 are the usual "10–40 % of T_R" (Thornton 2015) and about 25 steps a
//! contact, which keeps the Hertz contact time and peak overlap within about 1 %.

/// Hertz constant 2.868265… of the contact time, ∫₀¹ dx/√(1 − x^{5/2}) · 2 (5/4)^{2/5}.
pub const HERTZ_TIME_CONSTANT: f64 = 2.868265;

/// Rayleigh time (s) of a sphere of `radius` (m), density ρ (kg/m³), Young's modulus E
/// (Pa) and Poisson ratio ν.
pub fn rayleigh_time(radius: f64, density: f64, youngs_modulus: f64, poisson_ratio: f64) -> f64 {
    let g = youngs_modulus / (2.0 * (1.0 + poisson_ratio));
    std::f64::consts::PI * radius * (density / g).sqrt() / (0.1631 * poisson_ratio + 0.8766)
}

/// Hertz contact time (s) of an elastic impact at relative speed `v` (m/s).
pub fn hertz_contact_time(m_star: f64, r_star: f64, e_star: f64, v: f64) -> f64 {
    HERTZ_TIME_CONSTANT * (m_star * m_star / (r_star * e_star * e_star * v)).powf(0.2)
}

/// Hertz maximum overlap (m) of an elastic impact at relative speed `v` (m/s).
pub fn hertz_max_overlap(m_star: f64, r_star: f64, e_star: f64, v: f64) -> f64 {
    (15.0 * m_star * v * v / (16.0 * e_star * r_star.sqrt())).powf(0.4)
}

/// How the stable step is chosen from the limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeStepPolicy {
    /// Fraction of the Rayleigh time (default 0.2).
    pub rayleigh_fraction: f64,
    /// Fraction of the contact time (default 1/25).
    pub contact_fraction: f64,
    /// Largest expected impact speed (m/s) for the Hertz contact time (default 1 m/s).
    /// The stable step resolves a contact at this speed with 1/`contact_fraction` steps;
    /// faster impacts get fewer (t_c ∝ v^(−1/5)): set it to the fastest relative speed a
    /// scene can make (a jet, a drop height √(2 g h)).
    pub max_impact_speed: f64,
}

impl Default for TimeStepPolicy {
    fn default() -> Self {
        TimeStepPolicy {
            rayleigh_fraction: 0.2,
            contact_fraction: 0.04,
            max_impact_speed: 1.0,
        }
    }
}

/// The limits found for a world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepLimits {
    /// Smallest Rayleigh time over the particles (s).
    pub rayleigh: f64,
    /// Smallest contact time over material and size pairs at the policy speed (s).
    pub contact: f64,
    /// The stable step (s).
    pub stable: f64,
}

/// Whether a requested step larger than the stable one may be split into sub-steps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SubCycling {
    /// Refuse a step above the stable step with [`crate::DemError::TimeStepTooLarge`].
    Refuse,
    /// Split the step into the fewest equal sub-steps that are stable.
    Allow,
}
