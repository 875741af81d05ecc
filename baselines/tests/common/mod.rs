//! Episode measurements shared by the integration tests.
#![allow(dead_code)]

use colregs_baselines::BaselineFactory;
use colregs_env::frame::{bearing, wrap_pi, Vec2};
use colregs_env::pilot::PilotFactory;
use colregs_env::scenario::Scenario;
use colregs_env::sim::{simulate, Episode};

/// Runs `scenario` with the pilot called `method` on the own ship.
pub fn run(scenario: &Scenario, method: &str) -> Episode {
    let f = BaselineFactory;
    let mut pilot = f.make(method, &serde_json::Value::Null).unwrap();
    simulate(scenario, pilot.as_mut(), &f).unwrap()
}

fn pos(s: &[f64; 6]) -> Vec2 {
    Vec2::new(s[0], s[1])
}

/// `(minimum centre distance [m], sample index)` between the own ship and target `k`.
pub fn closest(ep: &Episode, k: usize) -> (f64, usize) {
    ep.targets[k]
        .iter()
        .zip(&ep.own)
        .enumerate()
        .map(|(i, (t, o))| ((pos(t) - pos(o)).norm(), i))
        .fold((f64::INFINITY, 0), |a, b| if b.0 < a.0 { b } else { a })
}

/// The smallest distance to any target `[m]`.
pub fn min_distance(ep: &Episode) -> f64 {
    (0..ep.targets.len())
        .map(|k| closest(ep, k).0)
        .fold(f64::INFINITY, f64::min)
}

/// Relative bearing of target `k` from the own ship at sample `i` `[deg]`: negative on the port side.
pub fn beta_deg(ep: &Episode, k: usize, i: usize) -> f64 {
    let o = &ep.own[i];
    wrap_pi(bearing(pos(o), pos(&ep.targets[k][i])) - o[2]).to_degrees()
}

/// The scoring reference's `t_maneuver` from the start: the first sample with a heading change of at
/// least 3° or a speed change of at least 1 m/s.
pub fn first_manoeuvre(ep: &Episode) -> Option<f64> {
    let (psi0, u0) = (ep.own[0][2], ep.own[0][3].hypot(ep.own[0][4]));
    ep.own
        .iter()
        .position(|s| {
            wrap_pi(s[2] - psi0).abs() >= 3f64.to_radians() || (s[3].hypot(s[4]) - u0).abs() >= 1.0
        })
        .map(|i| ep.t[i])
}

/// The largest alteration to port of the initial heading before sample `end` `[deg]` (≥ 0).
pub fn max_port_alteration_deg(ep: &Episode, end: usize) -> f64 {
    let psi0 = ep.own[0][2];
    ep.own[..end]
        .iter()
        .map(|s| -wrap_pi(s[2] - psi0).to_degrees())
        .fold(0.0, f64::max)
}

/// Where the own ship first crosses the straight track of target `k` (a constant-velocity target):
/// `Some(true)` if the target had already passed that point (the own ship crossed astern),
/// `Some(false)` if it crossed ahead, `None` if it never crossed.
pub fn crossed_astern(ep: &Episode, k: usize) -> Option<bool> {
    let t0 = &ep.targets[k][0];
    let t1 = &ep.targets[k][1];
    let dir = (pos(t1) - pos(t0)).normalize();
    let side = |i: usize| colregs_env::frame::cross(dir, pos(&ep.own[i]) - pos(t0)).signum();
    let s0 = side(0);
    let i = (1..ep.own.len()).find(|&i| side(i) != s0)?;
    // Along the target's course, is the own ship behind the target?
    Some((pos(&ep.own[i]) - pos(&ep.targets[k][i])).dot(&dir) < 0.0)
}
