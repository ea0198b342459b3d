//! The valid ranges of the run config's numeric fields, checked with the field's path before
//! anything is built.
//!
//! Physical properties must be positive; the upper and lower bounds below are ours: about a
//! hundred times past any built submarine or test model, and set so that every product the
//! finite elements and the eigen-solve form stays far from f64 overflow and underflow.
//!
//! | field | range |
//! |---|---|
//! | `hull.uniform.length_m` | 1e-2 … 1e4 m |
//! | `hull.uniform.elements` | 1 … 100 000 (and the size limit of [`super::SizeLimit`]) |
//! | `hull.stations[i].x_m` | −1e4 … 1e4 m |
//! | `youngs_modulus_pa`, `shear_modulus_pa` | 1e3 … 1e13 Pa |
//! | `area_m2`, `shear_area_y_m2`, `shear_area_z_m2` | 1e-8 … 1e4 m² |
//! | `second_moment_y_m4`, `second_moment_z_m4`, `torsion_constant_m4` | 1e-16 … 1e8 m⁴ |
//! | `mass_per_length_kg_per_m` | 1e-6 … 1e8 kg/m |
//! | `polar_inertia_per_length_kg_m` | 1e-12 … 1e10 kg·m²/m |
//! | `outer_diameter_m` | 1e-3 … 1e3 m |
//! | `solver.dt_s` | 1e-9 s … `solver.duration_s` |
//! | `solver.duration_s` | up to 1e5 s and 5e7 steps |
//! | `solver.gamma` | ½ … 1 (γ < ½ lets energy grow) |
//! | `solver.beta` | 1e-6 … 1 (2β < γ: conditionally stable, see [`super::check_newmark`]) |
//! | `initial.displacement_m` | −1e3 … 1e3 m |
//! | `initial.velocity_m_per_s` | −1e4 … 1e4 m/s |
//! | `solver.newton.max_iterations` | 1 … 1000 |
//! | `solver.newton.max_backtracks` | 0 … 60 |
//! | `impulse` | at most 1000 impulses |
//! | `impulse[i].peak_force_n` | −1e12 … 1e12 N (N·m on rotations) |
//! | `impulse[i].duration_s` | 1e-9 … 1e5 s |
//! | `impulse[i].start_s` | 0 … 1e5 s |
//! | `environment.hull_axis_depth_m` | 1e-3 … 1e4 m |

use crate::config::RunConfig;
use crate::error::{require_finite, require_in_range, require_positive, InvalidField};
use crate::hull::Station;

/// Most elements of a uniform hull before the size estimate (which refuses far fewer).
pub const MAX_ELEMENTS: usize = 100_000;
/// Largest |force| of an impulse, N.
pub const MAX_IMPULSE_FORCE_N: f64 = 1e12;
/// Most Newton solves per step (`solver.newton.max_iterations`).
pub const MAX_NEWTON_ITERATIONS: usize = 1000;
/// Most halvings of one Newton step (`solver.newton.max_backtracks`).
pub const MAX_BACKTRACKS: usize = 60;
/// Most `[[impulse]]` loads (each is a force model of its own: 200 000 of them took 7.7 GB).
pub const MAX_IMPULSES: usize = 1000;
/// Longest simulated time or pulse, s.
pub const MAX_TIME_S: f64 = 1e5;

/// Checks the hull's numbers (uniform or stations).
pub fn check_hull(config: &RunConfig) -> Result<(), InvalidField> {
    let hull = &config.hull;
    if let Some(u) = &hull.uniform {
        require_positive("hull.uniform.length_m", u.length_m)?;
        require_in_range("hull.uniform.length_m", u.length_m, 1e-2, 1e4, "m")?;
        if u.elements > MAX_ELEMENTS {
            return Err(InvalidField::new(
                "hull.uniform.elements",
                u.elements,
                format!("at most {MAX_ELEMENTS} elements"),
            ));
        }
        let station = Station {
            x_m: 0.0,
            youngs_modulus_pa: u.youngs_modulus_pa,
            shear_modulus_pa: u.shear_modulus_pa,
            area_m2: u.area_m2,
            second_moment_y_m4: u.second_moment_y_m4,
            second_moment_z_m4: u.second_moment_z_m4,
            torsion_constant_m4: u.torsion_constant_m4,
            shear_area_y_m2: u.shear_area_y_m2,
            shear_area_z_m2: u.shear_area_z_m2,
            mass_per_length_kg_per_m: u.mass_per_length_kg_per_m,
            polar_inertia_per_length_kg_m: u.polar_inertia_per_length_kg_m,
            outer_diameter_m: u.outer_diameter_m,
            rotary_inertia_y_per_length_kg_m: u.rotary_inertia_y_per_length_kg_m,
            rotary_inertia_z_per_length_kg_m: u.rotary_inertia_z_per_length_kg_m,
        };
        check_station("hull.uniform", &station)?;
    }
    if let Some(stations) = &hull.stations {
        for (i, s) in stations.iter().enumerate() {
            let path = format!("hull.stations[{i}]");
            require_in_range(&format!("{path}.x_m"), s.x_m, -1e4, 1e4, "m")?;
            check_station(&path, s)?;
        }
    }
    Ok(())
}

fn check_station(path: &str, s: &Station) -> Result<(), InvalidField> {
    let field = |name: &str| format!("{path}.{name}");
    let ranges: [(&str, f64, f64, f64, &str); 9] = [
        ("youngs_modulus_pa", s.youngs_modulus_pa, 1e3, 1e13, "Pa"),
        ("shear_modulus_pa", s.shear_modulus_pa, 1e3, 1e13, "Pa"),
        ("area_m2", s.area_m2, 1e-8, 1e4, "m²"),
        ("second_moment_y_m4", s.second_moment_y_m4, 1e-16, 1e8, "m⁴"),
        ("second_moment_z_m4", s.second_moment_z_m4, 1e-16, 1e8, "m⁴"),
        (
            "torsion_constant_m4",
            s.torsion_constant_m4,
            1e-16,
            1e8,
            "m⁴",
        ),
        (
            "mass_per_length_kg_per_m",
            s.mass_per_length_kg_per_m,
            1e-6,
            1e8,
            "kg/m",
        ),
        (
            "polar_inertia_per_length_kg_m",
            s.polar_inertia_per_length_kg_m,
            1e-12,
            1e10,
            "kg·m²/m",
        ),
        ("outer_diameter_m", s.outer_diameter_m, 1e-3, 1e3, "m"),
    ];
    for (name, value, min, max, unit) in ranges {
        // non-positive values keep the hull's own message ("must be greater than zero")
        if value.is_finite() && value > 0.0 {
            require_in_range(&field(name), value, min, max, unit)?;
        }
    }
    for (name, value) in [
        ("shear_area_y_m2", s.shear_area_y_m2),
        ("shear_area_z_m2", s.shear_area_z_m2),
    ] {
        if let Some(a) = value.filter(|a| a.is_finite() && *a > 0.0) {
            require_in_range(&field(name), a, 1e-8, 1e4, "m²")?;
        }
    }
    Ok(())
}

/// Checks the initial condition, the impulses and the environment.
pub fn check_loads(config: &RunConfig) -> Result<(), InvalidField> {
    if let Some(init) = &config.initial {
        require_in_range(
            "initial.displacement_m",
            init.displacement_m,
            -1e3,
            1e3,
            "m",
        )?;
        require_in_range(
            "initial.velocity_m_per_s",
            init.velocity_m_per_s,
            -1e4,
            1e4,
            "m/s",
        )?;
    }
    if config.impulse.len() > MAX_IMPULSES {
        return Err(InvalidField::new(
            "impulse",
            format!("{} impulses", config.impulse.len()),
            format!(
                "at most {MAX_IMPULSES}: each is a force model of its own (for a distributed \
                 load, use fewer, larger ones)"
            ),
        ));
    }
    for (i, p) in config.impulse.iter().enumerate() {
        let path = |f: &str| format!("impulse[{i}].{f}");
        require_finite(&path("peak_force_n"), p.peak_force_n)?;
        require_in_range(
            &path("peak_force_n"),
            p.peak_force_n,
            -MAX_IMPULSE_FORCE_N,
            MAX_IMPULSE_FORCE_N,
            "N",
        )?;
        if p.duration_s > 0.0 {
            require_in_range(&path("duration_s"), p.duration_s, 1e-9, MAX_TIME_S, "s")?;
        }
        if p.start_s >= 0.0 {
            require_in_range(&path("start_s"), p.start_s, 0.0, MAX_TIME_S, "s")?;
        }
    }
    if let Some(env) = &config.environment {
        if env.hull_axis_depth_m > 0.0 {
            require_in_range(
                "environment.hull_axis_depth_m",
                env.hull_axis_depth_m,
                1e-3,
                1e4,
                "m",
            )?;
        }
    }
    Ok(())
}
