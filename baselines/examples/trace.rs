//! Scratch: trace one scenario with one method.
use colregs_baselines::BaselineFactory;
use colregs_env::pilot::PilotFactory;
use colregs_env::presets;
use colregs_env::world::World;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let scen = &args[1];
    let method = &args[2];
    let every: usize = args.get(3).map(|s| s.parse().unwrap()).unwrap_or(10);
    let params: serde_json::Value = args
        .get(4)
        .map(|s| serde_json::from_str(s).unwrap())
        .unwrap_or(serde_json::Value::Null);
    let s = if let Some(c) = scen.strip_prefix("imazu") {
        presets::imazu(c.parse().unwrap(), 8.0, 150.0).unwrap()
    } else {
        presets::thesis(scen).unwrap()
    };
    let f = BaselineFactory;
    let mut p = f.make(method, &params).unwrap();
    let mut w = World::from_scenario(&s, &f).unwrap();
    p.reset();
    let mut obs = Vec::new();
    for k in 0..s.n_steps() {
        w.fill_target_observations(&mut obs);
        let sp = p.decide(&w.own_input(&obs));
        if k % every == 0 {
            let o = &w.own.state;
            let mut line = format!(
                "t {:6.1} own ({:7.1},{:7.1}) psi {:6.1} u {:5.2} r {:5.2} sp ({:5.2},{:6.1})",
                w.t,
                o.x,
                o.y,
                o.psi.to_degrees(),
                o.u,
                o.r.to_degrees(),
                sp.u_d,
                sp.psi_d.to_degrees()
            );
            for t in &w.targets {
                let d = ((t.ship.state.x - o.x).powi(2) + (t.ship.state.y - o.y).powi(2)).sqrt();
                line += &format!(
                    " | T ({:7.1},{:7.1}) d {:6.1}",
                    t.ship.state.x, t.ship.state.y, d
                );
            }
            println!("{line}");
            if args.len() > 5 {
                println!("   {}", p.debug_state());
            }
        }
        if w.contact.is_some() {
            println!("CONTACT at {}", w.t);
            break;
        }
        if w.goal_reached() {
            println!("GOAL at {}", w.t);
            break;
        }
        w.step(sp);
    }
}
