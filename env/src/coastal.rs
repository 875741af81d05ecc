//! Coastal scenarios: encounters among land ([`crate::obstacle`]), and seeded islands for the random
//! encounter generator.
//!
//! | name | land | own ship | target |
//! |---|---|---|---|
//! | `strait` | a strait 500 m wide (banks at east ±250 m), opening to the north-west beyond 700 m north | northbound at 5 m/s, 40 m east of the centre line, path 1500 m | a ferry crossing from the starboard bank (course 315°, 2.5 m/s), both reaching the crossing point 500 m north after 100 s: the own ship gives way (Rule 15) |
//! | `harbour` | two breakwaters 700-740 m north with a 120 m entrance, the harbour basin behind (quay 1080 m north); a 0.5 m/s current setting east across the approach, integral LOS (`los.compensation`) on | northbound at 6 m/s through the entrance to a goal 1000 m north | a slower vessel (3 m/s over ground, a constant target) 150 m ahead, 2 m to port of the track: the own ship overtakes (Rule 13) before the entrance |
//! | `channel` | a narrow channel 160 m wide (banks at east ±80 m), 1400 m long | northbound at 5 m/s on the starboard side (20 m east of the centre line, Rule 9) | a vessel meeting head-on (course 180°, 4 m/s) 2 m off the own track: the two meet after 111 s, 555 m north |
//!
//! Without avoidance the own ship collides in each (tested); every target's straight track stays in
//! water for the scenario's duration.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::disturbance::CurrentConfig;
use crate::error::{check, EnvError, Result};
use crate::frame::{unit, Vec2};
use crate::guidance::Compensation;
use crate::obstacle::Obstacle;
use crate::scenario::{Behaviour, OwnShip, Scenario, Target};
use crate::sensing::{AisClass, SensorsConfig};

/// Names of the coastal presets.
pub const COASTAL_NAMES: [&str; 3] = ["strait", "harbour", "channel"];

fn polygon(v: &[[f64; 2]]) -> Obstacle {
    Obstacle::Polygon {
        vertices_m: v.to_vec(),
    }
}

fn target(pos: [f64; 2], course_deg: f64, speed: f64, label: &str) -> Target {
    Target {
        position_m: pos,
        heading_deg: course_deg,
        speed_mps: speed,
        behaviour: Behaviour::Constant,
        label: Some(label.into()),
        ais: AisClass::A,
        vessel: None,
        status: Default::default(),
    }
}

/// The coastal preset `name` (see the module doc).
pub fn coastal(name: &str) -> Result<Scenario> {
    let (own, targets, obstacles, duration, description) = match name {
        "strait" => {
            // Crossing point C = (500, 40) after 100 s at 5 m/s; the target covers 250 m on 315°.
            let c = Vec2::new(500.0, 40.0);
            let start = c - unit(315.0_f64.to_radians()) * 250.0;
            (
                ([0.0, 40.0], 5.0, vec![[0.0, 40.0], [1500.0, 40.0]]),
                vec![target([start.x, start.y], 315.0, 2.5, "CR-GW")],
                vec![
                    polygon(&[[-200.0, 250.0], [1600.0, 250.0], [1600.0, 900.0], [-200.0, 900.0]]),
                    polygon(&[
                        [-200.0, -250.0],
                        [700.0, -250.0],
                        [1100.0, -850.0],
                        [-200.0, -850.0],
                    ]),
                ],
                360.0,
                "A strait 500 m wide: a ferry crosses from the starboard bank; the own ship gives way.",
            )
        }
        "harbour" => (
            ([0.0, 0.0], 6.0, vec![[0.0, 0.0], [1000.0, 0.0]]),
            vec![target([150.0, -2.0], 0.0, 3.0, "OT-GW")],
            vec![
                polygon(&[[700.0, -500.0], [700.0, -60.0], [740.0, -60.0], [740.0, -500.0]]),
                polygon(&[[700.0, 60.0], [740.0, 60.0], [740.0, 500.0], [700.0, 500.0]]),
                polygon(&[
                    [740.0, -500.0],
                    [1150.0, -500.0],
                    [1150.0, 500.0],
                    [740.0, 500.0],
                    [740.0, 350.0],
                    [1080.0, 350.0],
                    [1080.0, -350.0],
                    [740.0, -350.0],
                ]),
            ],
            300.0,
            "A harbour approach between breakwaters: the own ship overtakes a slower vessel before \
             the entrance.",
        ),
        "channel" => (
            ([0.0, 20.0], 5.0, vec![[0.0, 20.0], [1200.0, 20.0]]),
            vec![target([1000.0, 18.0], 180.0, 4.0, "HO")],
            vec![
                polygon(&[[-100.0, 80.0], [1300.0, 80.0], [1300.0, 300.0], [-100.0, 300.0]]),
                polygon(&[[-100.0, -80.0], [-100.0, -300.0], [1300.0, -300.0], [1300.0, -80.0]]),
            ],
            300.0,
            "A narrow channel 160 m wide: a vessel meets the own ship head-on, 2 m off its track.",
        ),
        _ => {
            return Err(EnvError::Unknown {
                kind: "coastal scenario".into(),
                name: name.into(),
                known: COASTAL_NAMES.join(", "),
            })
        }
    };
    let (pos, speed, waypoints) = own;
    let mut s = Scenario {
        name: format!("coastal/{name}"),
        description: description.into(),
        dt_s: 0.1,
        duration_s: duration,
        stop_at_goal: true,
        own_ship: OwnShip {
            position_m: pos,
            heading_deg: 0.0,
            speed_mps: speed,
            waypoints_m: waypoints,
            cruise_speed_mps: speed,
            vessel: None,
        },
        targets,
        vessel: Default::default(),
        controller: Default::default(),
        los: Default::default(),
        integrator: Default::default(),
        environment: Default::default(),
        obstacles,
        sensors: SensorsConfig::default(),
        sensors_seed: 0,
        target_sensors: SensorsConfig::default(),
    };
    if name == "harbour" {
        // A cross-set at the entrance: 0.5 m/s flowing east; integral LOS holds the track in it.
        s.environment.current = Some(CurrentConfig {
            speed_mps: 0.5,
            direction_deg: 90.0,
            variation: None,
        });
        s.los.compensation = Compensation::Integral;
    }
    Ok(s)
}

/// Settings of the random generator's islands (`presets::RandomConfig`'s `islands`,
/// `island_radius_m`, `island_clearance_m`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IslandSpec {
    /// Number of islands, 0..=8.
    pub count: usize,
    /// Range of the islands' outer radius `[m]`.
    pub radius_m: [f64; 2],
    /// Least distance from an island's outer circle to the own path and to every target's
    /// straight track over the scenario `[m]`.
    pub clearance_m: f64,
}

impl IslandSpec {
    pub fn validate(&self) -> Result<()> {
        if self.count > 8 {
            return Err(EnvError::invalid("islands", self.count, "0..=8"));
        }
        check::positive("island_radius_m[0]", self.radius_m[0])?;
        check::in_range(
            "island_radius_m[1]",
            self.radius_m[1],
            self.radius_m[0],
            2000.0,
        )?;
        check::non_negative("island_clearance_m", self.clearance_m)?;
        Ok(())
    }
}

/// Distance from `p` to segment `a → b` `[m]`.
fn segment_distance(p: Vec2, a: Vec2, b: Vec2) -> f64 {
    (crate::obstacle::nearest_on_segment(p, a, b) - p).norm()
}

/// Adds up to `spec.count` islands to `s` (a random encounter): each a star-shaped polygon of 9
/// vertices at radii `U(0.7, 1) R` around a centre, `R` drawn from `radius_m`, the centre drawn
/// beside the own path (along it between 15 % and 85 % of its length, off it by
/// `R + clearance_m` to `R + clearance_m + 300 m` on either side). A draw is kept when the outer
/// circle clears the own path, every target's straight track over the scenario (from its start
/// at its initial velocity) and the other islands by `clearance_m`; an island that finds no place
/// in 100 draws is left out. The draws come from their own stream of `seed` (stream 2; the
/// random current uses stream 1), so the targets are those of the same seed without islands.
pub fn add_islands(s: &mut Scenario, seed: u64, spec: &IslandSpec) -> Result<()> {
    spec.validate()?;
    if spec.count == 0 {
        return Ok(());
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(2);
    let wp = &s.own_ship.waypoints_m;
    let (a, b) = (
        Vec2::new(wp[0][0], wp[0][1]),
        Vec2::new(wp[wp.len() - 1][0], wp[wp.len() - 1][1]),
    );
    let along = b - a;
    let len = along.norm().max(1.0);
    let dir = along / len;
    let normal = Vec2::new(-dir.y, dir.x);
    let tracks: Vec<(Vec2, Vec2)> = s
        .targets
        .iter()
        .map(|t| {
            let p = Vec2::new(t.position_m[0], t.position_m[1]);
            let end = match &t.behaviour {
                Behaviour::Waypoints { waypoints_m, .. } => {
                    let w = waypoints_m[waypoints_m.len() - 1];
                    Vec2::new(w[0], w[1])
                }
                _ => p + unit(t.heading_deg.to_radians()) * t.speed_mps * s.duration_s,
            };
            (p, end)
        })
        .collect();
    let mut placed: Vec<(Vec2, f64)> = Vec::new();
    for _ in 0..spec.count {
        for _ in 0..100 {
            let r = if spec.radius_m[1] > spec.radius_m[0] {
                rng.gen_range(spec.radius_m[0]..spec.radius_m[1])
            } else {
                spec.radius_m[0]
            };
            let s_along = rng.gen_range(0.15..0.85) * len;
            let off = r + spec.clearance_m + rng.gen_range(0.0..300.0);
            let side = if rng.gen_bool(0.5) { 1.0 } else { -1.0 };
            let c = a + dir * s_along + normal * (side * off);
            let clear = |d: f64| d >= r + spec.clearance_m;
            let ok = clear(segment_distance(c, a, b))
                && tracks
                    .iter()
                    .all(|(p, q)| clear(segment_distance(c, *p, *q)))
                && placed
                    .iter()
                    .all(|(c2, r2)| (c - c2).norm() >= r + r2 + spec.clearance_m);
            // The shape is drawn whether or not the place is kept, so each try uses as many draws.
            let vertices: Vec<[f64; 2]> = (0..9)
                .map(|k| {
                    let ang = (k as f64 + rng.gen_range(-0.3..0.3)) * std::f64::consts::TAU / 9.0;
                    let p = c + unit(ang) * (r * rng.gen_range(0.7..1.0));
                    [p.x, p.y]
                })
                .collect();
            if ok {
                placed.push((c, r));
                s.obstacles.push(Obstacle::Polygon {
                    vertices_m: vertices,
                });
                break;
            }
        }
    }
    crate::obstacle::polygons(&s.obstacles)?;
    Ok(())
}
