//! Scratch: one method with overrides over thesis and Imazu scenarios; summary.
use colregs_baselines::BaselineFactory;
use colregs_env::pilot::PilotFactory;
use colregs_env::presets;
use colregs_env::sim::{simulate, Outcome};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let method = &args[1];
    let params: serde_json::Value =
        serde_json::from_str(args.get(2).map(|s| s.as_str()).unwrap_or("null")).unwrap();
    let f = BaselineFactory;
    let mut scen = vec![];
    for n in presets::THESIS_NAMES {
        scen.push(presets::thesis(n).unwrap());
    }
    for c in 1..=22 {
        scen.push(presets::imazu(c, 8.0, 150.0).unwrap());
    }
    let mut cols = 0;
    let mut line = String::new();
    let mut worst = f64::INFINITY;
    for s in &scen {
        let mut p = f.make(method, &params).unwrap();
        let ep = simulate(s, p.as_mut(), &f).unwrap();
        let mut dmin = f64::INFINITY;
        for tr in &ep.targets {
            for (i, st) in tr.iter().enumerate() {
                let d = ((st[0] - ep.own[i][0]).powi(2) + (st[1] - ep.own[i][1]).powi(2)).sqrt();
                dmin = dmin.min(d);
            }
        }
        if ep.outcome == Outcome::Collision {
            cols += 1;
        }
        worst = worst.min(dmin);
        let tag = match ep.outcome {
            Outcome::Collision => "X",
            Outcome::Goal => "",
            Outcome::TimeLimit => "T",
        };
        line += &format!(
            "{}:{:.0}{} ",
            s.name.replace("thesis/", "").replace("imazu/", "i"),
            dmin,
            tag
        );
    }
    println!("{method} {params} collisions {cols} worst {worst:.1}\n  {line}");
}
