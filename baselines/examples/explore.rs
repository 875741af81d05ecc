//! Scratch: run scenarios with every method and print outcomes.
use colregs_baselines::BaselineFactory;
use colregs_env::frame::{bearing, wrap_pi, Vec2};
use colregs_env::pilot::PilotFactory;
use colregs_env::presets;
use colregs_env::sim::simulate;

fn main() {
    let f = BaselineFactory;
    let methods = [
        "los",
        "vo:thesis",
        "vo:improved",
        "sbg:thesis",
        "sbg:improved",
    ];
    let args: Vec<String> = std::env::args().collect();
    let which = args.get(1).map(|s| s.as_str()).unwrap_or("thesis");
    let mut scen = vec![];
    if which == "thesis" {
        for n in presets::THESIS_NAMES {
            scen.push(presets::thesis(n).unwrap());
        }
    } else {
        for c in 1..=22 {
            scen.push(presets::imazu(c, 8.0, 150.0).unwrap());
        }
    }
    for s in &scen {
        for m in methods {
            let mut p = f.make(m, &serde_json::Value::Null).unwrap();
            let ep = simulate(s, p.as_mut(), &f).unwrap();
            let mut dmin = f64::INFINITY;
            let mut at = (0, 0);
            for (k, tr) in ep.targets.iter().enumerate() {
                for (i, st) in tr.iter().enumerate() {
                    let d =
                        ((st[0] - ep.own[i][0]).powi(2) + (st[1] - ep.own[i][1]).powi(2)).sqrt();
                    if d < dmin {
                        dmin = d;
                        at = (k, i);
                    }
                }
            }
            let o = ep.own[at.1];
            let t = ep.targets[at.0][at.1];
            let beta =
                wrap_pi(bearing(Vec2::new(o[0], o[1]), Vec2::new(t[0], t[1])) - o[2]).to_degrees();
            // first manoeuvre: heading change >= 3 deg or speed change >= 1
            let psi0 = ep.own[0][2];
            let u0 = ep.own[0][3];
            let tm = ep
                .own
                .iter()
                .position(|s| {
                    wrap_pi(s[2] - psi0).abs() >= 3f64.to_radians() || (s[3] - u0).abs() >= 1.0
                })
                .map(|i| ep.t[i]);
            let maxdev = ep.cross_track.iter().fold(0.0f64, |a, b| a.max(b.abs()));
            println!(
                "{:12} {:14} {:?} dmin {:6.1} (tgt {} t {:5.1} beta {:6.1}) t_man {:?} maxdev {:5.1} tend {:5.1}",
                s.name, m, ep.outcome, dmin, at.0, ep.t[at.1], beta, tm, maxdev, ep.t.last().unwrap()
            );
        }
    }
}
